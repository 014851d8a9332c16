#ifndef VISIM_IMU_IMU_H_
#define VISIM_IMU_IMU_H_

// The IMU: samples a trajectory's kinematics at a fixed rate on exact integer-nanosecond times,
// applies OpenVINS's intrinsics model and the per-channel noise chains.
//
// Per sample k at t_k = first_sample_time + round(k * 1e9 / rate_hz) ns:
//   w_I   = trajectory angular velocity (in I),  f_I = R_GI^T (a_G + [0, 0, g])
//   w_GYRO = Tw R_IMUtoGYRO w_I + Tg f_I,          a_ACC = Ta R_IMUtoACC f_I
//   wm, am = the gyro / accel noise chains applied to w_GYRO / a_ACC
// as in OpenVINS's Simulator::get_next_imu (Tw = Dw^-1, Ta = Da^-1, where OpenVINS keeps only
// the lower (kalibr) or upper (rpng) triangle of Dw and Da). Both chains draw from one
// measurement stream in OpenVINS's order (see noise/noise_process.h).

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "Eigen/Core"
#include "absl/status/statusor.h"
#include "absl/types/span.h"
#include "nlohmann/json.hpp"
#include "noise/noise_process.h"
#include "noise/random_stream.h"
#include "plugins/params.h"
#include "plugins/registry.h"
#include "trajectory/sample_clock.h"
#include "trajectory/time.h"
#include "trajectory/trajectory.h"

namespace visim {

// OpenVINS's IMU intrinsics, with the keys of its kalibr_imu_chain.yaml. Identity by default.
struct ImuIntrinsics {
  // "kalibr" (= "calibrated"): Tw and Ta lower triangular; "rpng": upper triangular.
  std::string model = "kalibr";
  Eigen::Matrix3d Tw = Eigen::Matrix3d::Identity();           // gyro scale / misalignment
  Eigen::Matrix3d Ta = Eigen::Matrix3d::Identity();           // accel scale / misalignment
  Eigen::Matrix3d R_IMUtoGYRO = Eigen::Matrix3d::Identity();  // v_GYRO = R_IMUtoGYRO v_I
  Eigen::Matrix3d R_IMUtoACC = Eigen::Matrix3d::Identity();   // v_ACC = R_IMUtoACC v_I
  Eigen::Matrix3d Tg = Eigen::Matrix3d::Zero();  // gyro g-sensitivity [rad/s / (m/s^2)]

  template <typename V>
  void Fields(V& v) {
    v("model", model,
      Field()
          .OneOf({"kalibr", "calibrated", "rpng"})
          .Doc("which triangle of Tw / Ta is used: kalibr lower, rpng upper"));
    v("Tw", Tw, Field().Doc("gyro intrinsics (Kalibr gyroscopes M), Dw = Tw^-1"));
    v("Ta", Ta, Field().Doc("accel intrinsics (Kalibr accelerometers M), Da = Ta^-1"));
    v("R_IMUtoGYRO", R_IMUtoGYRO, Field().Doc("rotation IMU to gyro frame (Kalibr C_gyro_i)"));
    v("R_IMUtoACC", R_IMUtoACC, Field().Doc("rotation IMU to accel frame"));
    v("Tg", Tg, Field().Doc("gravity sensitivity of the gyro (Kalibr gyroscopes A)"));
  }
  void Validate(const std::string& path, ConfigErrors* errors) const;
  bool IsIdentity() const;
};

// Upper bound of rate_hz: beyond any real IMU (the fastest sample at tens of kHz), low enough
// that a typo (1e9) is an error instead of gigabytes of samples.
inline constexpr double kMaxImuRateHz = 1e5;

struct ImuParams {
  double rate_hz = 400.0;  // a whole number of Hz
  double gravity = 9.81;   // [m/s^2], along +z of G
  ImuIntrinsics intrinsics;
  std::vector<PluginSpec<NoiseProcess>> gyro_noise = DefaultGyroNoise();
  std::vector<PluginSpec<NoiseProcess>> accel_noise = DefaultAccelNoise();

  template <typename V>
  void Fields(V& v) {
    v("rate_hz", rate_hz,
      Field().Positive().Max(kMaxImuRateHz).Doc("sample rate, a whole number [Hz]"));
    v("gravity", gravity, Field().NonNegative().Doc("gravity magnitude [m/s^2]"));
    v("intrinsics", intrinsics);
    v("gyro_noise", gyro_noise, Field().Doc("noise chain of the gyro, applied in order"));
    v("accel_noise", accel_noise, Field().Doc("noise chain of the accelerometer"));
  }
  void Validate(const std::string& path, ConfigErrors* errors) const;

  // OpenVINS rpng_sim / kalibr_imu_chain.yaml values.
  static std::vector<PluginSpec<NoiseProcess>> DefaultGyroNoise();
  static std::vector<PluginSpec<NoiseProcess>> DefaultAccelNoise();
};

// One IMU sample with its ground truth.
struct ImuSample {
  TimeNs t = 0;
  Eigen::Vector3d wm = Eigen::Vector3d::Zero();          // measured angular rate [rad/s]
  Eigen::Vector3d am = Eigen::Vector3d::Zero();          // measured specific force [m/s^2]
  Eigen::Vector3d w_true = Eigen::Vector3d::Zero();      // true w_I [rad/s]
  Eigen::Vector3d f_true = Eigen::Vector3d::Zero();      // true f_I = R_GI^T (a_G + g) [m/s^2]
  Eigen::Vector3d bias_gyro = Eigen::Vector3d::Zero();   // true gyro bias in this sample
  Eigen::Vector3d bias_accel = Eigen::Vector3d::Zero();  // true accel bias in this sample
  // The true pose and velocity at t, from the kinematics the measurements came from: what a
  // ground-truth output writes, without evaluating the trajectory a second time.
  Eigen::Matrix3d R_GI = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p_GI = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_G = Eigen::Vector3d::Zero();
};

class Imu {
 public:
  // `stream` is the IMU's measurement stream (e.g. MakeStream(seeds, kMeasurements, "imu0"));
  // the first sample is at `first_sample_time`. Fails if a noise process cannot be built.
  static absl::StatusOr<std::unique_ptr<Imu>> Create(const ImuParams& params, RandomStream stream,
                                                     TimeNs first_sample_time);

  // Writes the next samples into `out` (caller-owned, reused between calls), up to out.size()
  // of them, stopping at the end of the trajectory's valid range. Returns how many were written
  // (fewer than out.size() only at the end); OutOfRange if the next sample lies before the
  // trajectory's start. Allocates nothing.
  absl::StatusOr<size_t> Generate(const Trajectory& trajectory, absl::Span<ImuSample> out);
  // Hands the kinematics Generate() evaluates to `observer` as well (null: to nobody), so that
  // another user of the same times does not evaluate them again. It must outlive its use.
  void set_kinematics_observer(KinematicsObserver* observer) { observer_ = observer; }

  // Time of sample k (k = 0 is the first sample).
  TimeNs SampleTime(int64_t k) const;
  int64_t next_index() const { return next_index_; }
  TimeNs next_time() const { return SampleTime(next_index_); }
  // How many of the next samples have a time <= t (to interleave with other sensors).
  int64_t SamplesThrough(TimeNs t) const;

  double dt() const { return dt_; }
  const ImuParams& params() const { return params_; }
  // Per-chain reports of the noise processes (e.g. clipped samples of a saturation).
  nlohmann::json Report() const;

 private:
  static constexpr size_t kChunk = 64;  // kinematics evaluated per EvaluateSorted call

  Imu(const ImuParams& params, RandomStream stream, TimeNs first_sample_time, NoiseChain gyro,
      NoiseChain accel);

  ImuParams params_;
  KinematicsObserver* observer_ = nullptr;
  RandomStream stream_;
  SampleClock clock_;  // from the first sample
  double dt_;
  bool identity_intrinsics_;
  Eigen::Matrix3d gyro_matrix_;   // Tw R_IMUtoGYRO
  Eigen::Matrix3d accel_matrix_;  // Ta R_IMUtoACC
  Eigen::Matrix3d tg_;
  NoiseChain gyro_chain_;
  NoiseChain accel_chain_;
  int64_t next_index_ = 0;
  std::vector<TimeNs> times_;           // scratch, kChunk
  std::vector<Kinematics> kinematics_;  // scratch, kChunk
};

}  // namespace visim

#endif  // VISIM_IMU_IMU_H_
