#ifndef VISIM_NOISE_ALLAN_H_
#define VISIM_NOISE_ALLAN_H_

// Overlapping Allan deviation of a rate signal (gyro [rad/s] or accelerometer [m/s^2]) and the
// usual readings of it: white-noise density, random walk and bias instability.
//
// For N samples y_i at interval dt, theta_k = dt * sum_{i<k} y_i (k = 0..N), and a cluster of m
// samples (tau = m dt):
//   AVAR(tau) = sum_{k=0}^{N-2m} (theta_{k+2m} - 2 theta_{k+m} + theta_k)^2 / (2 tau^2 (N+1-2m)).

#include <cstdint>
#include <vector>

#include "absl/types/span.h"

namespace visim {

struct AllanPoint {
  int64_t m = 0;      // cluster size [samples]
  double tau = 0.0;   // m * dt [s]
  double adev = 0.0;  // Allan deviation [unit of the signal]
  double edf = 0.0;   // approximate equivalent degrees of freedom, ~ N / m
};

// About `per_decade` cluster sizes per decade, log-spaced and distinct, from 1 to (n - 1) / 2.
std::vector<int64_t> LogSpacedClusterSizes(int64_t n, int per_decade = 10);

// Overlapping Allan deviation at each cluster size (sizes above (n - 1) / 2 are skipped).
std::vector<AllanPoint> OverlappingAllanDeviation(absl::Span<const double> samples, double dt,
                                                  absl::Span<const int64_t> cluster_sizes);

// The noise terms read off an Allan curve.
struct AllanNoiseFit {
  // N: the slope -1/2 line at tau = 1 s [unit/sqrt(Hz)] (angle / velocity random walk).
  double white_density = 0.0;
  // K: the slope +1/2 line at tau = 3 s [unit/s/sqrt(Hz)] (rate random walk).
  double random_walk = 0.0;
  // B: the flat minimum divided by sqrt(2 ln 2 / pi) = 0.664 [unit], and where it lies; the
  // minimum of the points with 10 or more degrees of freedom (of all, if none has).
  double bias_instability = 0.0;
  double bias_instability_tau = 0.0;
  // Whether the curve shows each term: its part of the fitted model is the largest at one point
  // with 10 or more degrees of freedom at least (N at short taus, K at long ones), and the
  // minimum has such points on both sides (the curve turns there; a curve still falling at its
  // last well-known point has no minimum to read B from). A short record fits some K > 0 from
  // noise alone: that K is not resolved.
  bool white_resolved = false;
  bool walk_resolved = false;
  bool minimum_resolved = false;
};

// N and K come from one weighted least-squares fit of AVAR(tau) = N^2 / tau + C + K^2 tau / 3
// (C >= 0 a flat floor) to the whole curve, weighted by each point's degrees of freedom, so each
// term is read where it dominates without hand-picked regions; B is read at the minimum.
AllanNoiseFit FitAllanNoise(absl::Span<const AllanPoint> curve);

// A first-order Gauss-Markov process of steady-state std sigma and correlation time tau has
//   AVAR(t) = 2 sigma^2 tau^2 / t^2 (t / tau - 3/2 + 2 e^{-t/tau} - e^{-2 t/tau} / 2).
double GaussMarkovAllanVariance(double sigma, double tau, double t);

// The same for the process sampled every dt (b[k+1] = phi b[k] + ..., phi = exp(-dt / tau)) and
// averaged over clusters of m samples, which is what a simulated or logged IMU gives; it differs
// from the continuous-time curve at small m (at m = 1 it is sigma^2 (1 - phi), not
// 2 sigma^2 dt / (3 tau)). With R(k) = sigma^2 phi^|k|:
//   AVAR = sigma^2 / m^2 (m + 2 S - phi (1 - phi^m)^2 / (1 - phi)^2),
//   S = phi (m (1 - phi) - 1 + phi^m) / (1 - phi)^2.
double SampledGaussMarkovAllanVariance(double sigma, double tau, double dt, int64_t m);

struct GaussMarkovFit {
  double sigma = 0.0;
  double tau = 0.0;
};
// Weighted least-squares fit of the sampled curve (log-spaced search over tau, sigma^2 in closed
// form).
GaussMarkovFit FitGaussMarkov(absl::Span<const AllanPoint> curve);

}  // namespace visim

#endif  // VISIM_NOISE_ALLAN_H_
