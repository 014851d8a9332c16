#ifndef VISIM_EVAL_CHI_SQUARE_H_
#define VISIM_EVAL_CHI_SQUARE_H_

namespace visim::eval {

// Regularized lower incomplete gamma function P(a, x) = gamma(a, x) / Gamma(a), for a > 0 and
// x >= 0 (a series for x < a + 1, a continued fraction otherwise; both to ~1e-15).
double RegularizedGammaP(double a, double x);
// Q(a, x) = 1 - P(a, x), accurate when small (the upper tail).
double RegularizedGammaQ(double a, double x);

// The standard normal quantile: z with Phi(z) = p, for 0 < p < 1 (full double precision).
double NormalQuantile(double p);

// CDF of the chi-square distribution with `dof` degrees of freedom at x.
double ChiSquareCdf(double x, double dof);

// Inverse chi-square CDF: x with ChiSquareCdf(x, dof) = p, for 0 < p < 1 and dof > 0. Starts
// from the Wilson-Hilferty approximation and refines by safeguarded Newton steps on P(dof/2, x/2)
// until the relative step is below 1e-14.
double ChiSquareQuantile(double p, double dof);

// Two-sided confidence bounds of an average NEES: when `samples` independent NEES values of a
// `dim`-dimensional consistent estimator are averaged, samples * average ~ chi-square with
// dim * samples degrees of freedom, so the average lies in [lower, upper] with probability
// `confidence`.
struct NeesBounds {
  double lower = 0.0;
  double upper = 0.0;
  bool Contains(double average_nees) const {
    return average_nees >= lower && average_nees <= upper;
  }
};
NeesBounds AverageNeesBounds(int dim, int samples, double confidence);

}  // namespace visim::eval

#endif  // VISIM_EVAL_CHI_SQUARE_H_
