#ifndef VISIM_NOISE_UNITS_H_
#define VISIM_NOISE_UNITS_H_

// Conversions from datasheet units to the SI continuous-time units used inside visim, and the
// rule for noise parameters that can be given under several keys (one unit each).

#include <cmath>
#include <initializer_list>
#include <optional>
#include <string>

#include "plugins/config_errors.h"
#include "plugins/params.h"

namespace visim {

inline constexpr double kRadPerDeg = M_PI / 180.0;
inline constexpr double kSecondsPerHour = 3600.0;
inline constexpr double kSqrtSecondsPerHour = 60.0;  // sqrt(3600 s)

// Angle random walk: deg/sqrt(h) -> rad/s/sqrt(Hz) (= rad/sqrt(s)).
inline constexpr double kAngleRandomWalkDegPerSqrtHourToSi = kRadPerDeg / kSqrtSecondsPerHour;
// Velocity random walk: m/s/sqrt(h) -> m/s^2/sqrt(Hz) (= m/s/sqrt(s)).
inline constexpr double kVelocityRandomWalkMPerSPerSqrtHourToSi = 1.0 / kSqrtSecondsPerHour;
// Bias (instability): deg/h -> rad/s.
inline constexpr double kDegPerHourToRadPerSecond = kRadPerDeg / kSecondsPerHour;
// Rate random walk: deg/h/sqrt(h) -> rad/s^2/sqrt(Hz) (= rad/s/sqrt(s)).
inline constexpr double kRateRandomWalkDegPerHourPerSqrtHourToSi =
    kDegPerHourToRadPerSecond / kSqrtSecondsPerHour;

// One alternative key of a parameter: its value (if given) and the factor to SI.
struct AlternativeUnit {
  const char* key;
  const std::optional<double>* value;
  double to_si;
};

// The SI value of a parameter given either as `plain_key` (optional, so that the resolved config
// holds only the key a user gave; a 0 there counts as not given, as the resolved configs of
// earlier versions wrote it beside the key given) or as exactly one alternative key. Giving it
// under two keys is an error at `path`.
double ResolveAlternatives(const std::string& path, const char* plain_key,
                           const std::optional<double>& plain_value,
                           std::initializer_list<AlternativeUnit> alternatives,
                           ConfigErrors* errors);

// The keys under which a white-noise density may be given (channel-neutral SI key, the Kalibr /
// OpenVINS keys, and datasheet units). Call `Fields` from a plugin's own Fields.
struct WhiteDensityKeys {
  std::optional<double> noise_density;                     // [rad/s/sqrt(Hz)] or [m/s^2/sqrt(Hz)]
  std::optional<double> gyroscope_noise_density;           // Kalibr [rad/s/sqrt(Hz)]
  std::optional<double> accelerometer_noise_density;       // Kalibr [m/s^2/sqrt(Hz)]
  std::optional<double> angle_random_walk_deg_per_sqrt_h;  // datasheet ARW
  std::optional<double> velocity_random_walk_m_per_s_per_sqrt_h;  // datasheet VRW

  template <typename V>
  void Fields(V& v) {
    v("noise_density", noise_density,
      Field().NonNegative().Doc("white-noise density [rad/s/sqrt(Hz)] or [m/s^2/sqrt(Hz)]"));
    // The other keys say the same in other words: one of them, or noise_density, not two.
    v("gyroscope_noise_density", gyroscope_noise_density,
      Field().NonNegative().Doc("or as Kalibr/OpenVINS name it for a gyro [rad/s/sqrt(Hz)]"));
    v("accelerometer_noise_density", accelerometer_noise_density,
      Field().NonNegative().Doc("or as Kalibr/OpenVINS name it for an accel [m/s^2/sqrt(Hz)]"));
    v("angle_random_walk_deg_per_sqrt_h", angle_random_walk_deg_per_sqrt_h,
      Field().NonNegative().Doc("or a datasheet's angle random walk [deg/sqrt(h)]"));
    v("velocity_random_walk_m_per_s_per_sqrt_h", velocity_random_walk_m_per_s_per_sqrt_h,
      Field().NonNegative().Doc("or a datasheet's velocity random walk [m/s/sqrt(h)]"));
  }
  // Whether any of the keys is given (a process without one adds nothing: NoiseProcess::Report's
  // "warning").
  bool any_given() const {
    return noise_density || gyroscope_noise_density || accelerometer_noise_density ||
           angle_random_walk_deg_per_sqrt_h || velocity_random_walk_m_per_s_per_sqrt_h;
  }
  // The density in SI units; several keys given is an error (when `errors` is set).
  double Si(const std::string& path, ConfigErrors* errors) const {
    return ResolveAlternatives(
        path, "noise_density", noise_density,
        {{"gyroscope_noise_density", &gyroscope_noise_density, 1.0},
         {"accelerometer_noise_density", &accelerometer_noise_density, 1.0},
         {"angle_random_walk_deg_per_sqrt_h", &angle_random_walk_deg_per_sqrt_h,
          kAngleRandomWalkDegPerSqrtHourToSi},
         {"velocity_random_walk_m_per_s_per_sqrt_h", &velocity_random_walk_m_per_s_per_sqrt_h,
          kVelocityRandomWalkMPerSPerSqrtHourToSi}},
        errors);
  }
};

// What a warning about a process given no density adds: how to get OpenVINS's noise, or none.
inline constexpr char kNoDensityAdvice[] =
    "leave the chain out for OpenVINS's rpng_sim densities, or give 0 to mean none";

// The keys under which a bias random-walk (diffusion) density may be given.
struct RandomWalkKeys {
  std::optional<double> random_walk;                // [rad/s^2/sqrt(Hz)] or [m/s^3/sqrt(Hz)]
  std::optional<double> gyroscope_random_walk;      // Kalibr [rad/s^2/sqrt(Hz)]
  std::optional<double> accelerometer_random_walk;  // Kalibr [m/s^3/sqrt(Hz)]
  std::optional<double> rate_random_walk_deg_per_h_per_sqrt_h;  // datasheet RRW

  template <typename V>
  void Fields(V& v) {
    v("random_walk", random_walk,
      Field().NonNegative().Doc("bias diffusion density [rad/s^2/sqrt(Hz)] or [m/s^3/sqrt(Hz)]"));
    v("gyroscope_random_walk", gyroscope_random_walk,
      Field().NonNegative().Doc("or as Kalibr/OpenVINS name it for a gyro [rad/s^2/sqrt(Hz)]"));
    v("accelerometer_random_walk", accelerometer_random_walk,
      Field().NonNegative().Doc("or as Kalibr/OpenVINS name it for an accel [m/s^3/sqrt(Hz)]"));
    v("rate_random_walk_deg_per_h_per_sqrt_h", rate_random_walk_deg_per_h_per_sqrt_h,
      Field().NonNegative().Doc("or a datasheet's rate random walk [deg/h/sqrt(h)]"));
  }
  bool any_given() const {
    return random_walk || gyroscope_random_walk || accelerometer_random_walk ||
           rate_random_walk_deg_per_h_per_sqrt_h;
  }
  double Si(const std::string& path, ConfigErrors* errors) const {
    return ResolveAlternatives(
        path, "random_walk", random_walk,
        {{"gyroscope_random_walk", &gyroscope_random_walk, 1.0},
         {"accelerometer_random_walk", &accelerometer_random_walk, 1.0},
         {"rate_random_walk_deg_per_h_per_sqrt_h", &rate_random_walk_deg_per_h_per_sqrt_h,
          kRateRandomWalkDegPerHourPerSqrtHourToSi}},
        errors);
  }
};

}  // namespace visim

#endif  // VISIM_NOISE_UNITS_H_
