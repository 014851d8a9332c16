#include "imu/imu.h"

#include <cmath>
#include <utility>

#include "Eigen/Geometry"
#include "absl/strings/str_cat.h"
#include "base/status_macros.h"
#include "plugins/config_errors.h"

namespace visim {
namespace {

// Largest |entry| of the triangle that the model does not use: kalibr keeps the lower triangle
// (so the strict upper must be zero), rpng the upper.
double UnusedTriangle(const Eigen::Matrix3d& m, bool lower) {
  double worst = 0.0;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) {
      if ((lower && c > r) || (!lower && c < r)) worst = std::max(worst, std::fabs(m(r, c)));
    }
  }
  return worst;
}

void CheckRotation(const Eigen::Matrix3d& r, const std::string& path, ConfigErrors* errors) {
  // Config files print rotations with ~8 digits; anything worse than 1e-6 is not a rotation.
  const double orthogonality =
      (r.transpose() * r - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (!(orthogonality <= 1e-6) || r.determinant() <= 0.0) {
    errors->Add(path, absl::StrCat("not a rotation matrix (|R^T R - I| = ", orthogonality,
                                   ", det = ", r.determinant(), ")"));
  }
}

// The nearest rotation, so that R^T R = I to rounding (OpenVINS also goes through a quaternion).
Eigen::Matrix3d Orthonormalised(const Eigen::Matrix3d& r) {
  if (r == Eigen::Matrix3d::Identity()) return r;
  return Eigen::Quaterniond(r).normalized().toRotationMatrix();
}

// Kalibr keys that belong to the other channel (a copy-paste slip that would silently use gyro
// values for the accelerometer).
void CheckChannelKeys(const std::vector<PluginSpec<NoiseProcess>>& chain, const std::string& path,
                      std::initializer_list<const char*> foreign, ConfigErrors* errors) {
  for (size_t i = 0; i < chain.size(); ++i) {
    for (const char* key : foreign) {
      if (chain[i].config.is_object() && chain[i].config.contains(key)) {
        errors->Add(JoinPath(IndexPath(path, i), key), "belongs to the other IMU channel");
      }
    }
  }
}

}  // namespace

void ImuIntrinsics::Validate(const std::string& path, ConfigErrors* errors) const {
  const bool lower = model != "rpng";
  for (const auto& [key, m] : {std::pair<const char*, const Eigen::Matrix3d*>{"Tw", &Tw},
                               std::pair<const char*, const Eigen::Matrix3d*>{"Ta", &Ta}}) {
    const double det = m->determinant();
    if (!(std::fabs(det) > 1e-9)) {
      errors->Add(JoinPath(path, key), absl::StrCat("is singular (det = ", det, ")"));
    } else if (UnusedTriangle(*m, lower) != 0.0) {
      // OpenVINS keeps only that triangle of the inverse, D = T^-1, and silently drops the
      // other: its T is then inv(tri(inv(T))), not the one given. Here that is an error.
      const char* triangle = lower ? "lower" : "upper";
      const std::string inverse = absl::StrCat("D", key + 1);  // Tw -> Dw, Ta -> Da
      errors->Add(
          JoinPath(path, key),
          absl::StrCat("must be ", triangle, " triangular for model \"", model,
                       "\" (OpenVINS keeps only the ", triangle, " triangle of its inverse ",
                       inverse, " = ", key, "^-1, so it would simulate a different ", key, ")"));
    }
  }
  CheckRotation(R_IMUtoGYRO, JoinPath(path, "R_IMUtoGYRO"), errors);
  CheckRotation(R_IMUtoACC, JoinPath(path, "R_IMUtoACC"), errors);
}

bool ImuIntrinsics::IsIdentity() const {
  const Eigen::Matrix3d eye = Eigen::Matrix3d::Identity();
  return Tw == eye && Ta == eye && R_IMUtoGYRO == eye && R_IMUtoACC == eye &&
         Tg == Eigen::Matrix3d::Zero();
}

void ImuParams::Validate(const std::string& path, ConfigErrors* errors) const {
  if (std::trunc(rate_hz) != rate_hz) {
    errors->Add(JoinPath(path, "rate_hz"),
                absl::StrCat(rate_hz, " is not a whole number of Hz (sample times are exact ns)"));
  }
  CheckChannelKeys(gyro_noise, JoinPath(path, "gyro_noise"),
                   {"accelerometer_noise_density", "accelerometer_random_walk",
                    "velocity_random_walk_m_per_s_per_sqrt_h"},
                   errors);
  CheckChannelKeys(
      accel_noise, JoinPath(path, "accel_noise"),
      {"gyroscope_noise_density", "gyroscope_random_walk", "angle_random_walk_deg_per_sqrt_h",
       "rate_random_walk_deg_per_h_per_sqrt_h", "bias_instability_deg_per_h"},
      errors);
}

std::vector<PluginSpec<NoiseProcess>> ImuParams::DefaultGyroNoise() {
  return {PluginSpec<NoiseProcess>(
      {{"type", "openvins"}, {"noise_density", 1.6968e-04}, {"random_walk", 1.9393e-05}})};
}

std::vector<PluginSpec<NoiseProcess>> ImuParams::DefaultAccelNoise() {
  return {PluginSpec<NoiseProcess>(
      {{"type", "openvins"}, {"noise_density", 2.0e-3}, {"random_walk", 3.0e-3}})};
}

absl::StatusOr<std::unique_ptr<Imu>> Imu::Create(const ImuParams& params, RandomStream stream,
                                                 TimeNs first_sample_time) {
  ConfigErrors errors;
  ImuParams checked = params;
  checked.Validate("", &errors);
  checked.intrinsics.Validate("intrinsics", &errors);
  if (!errors.empty()) return errors.ToStatus("imu");
  // The paths of a scene's, whose `imu` these params are.
  VISIM_ASSIGN_OR_RETURN(NoiseChain gyro, NoiseChain::Create(params.gyro_noise, "imu.gyro_noise"));
  VISIM_ASSIGN_OR_RETURN(NoiseChain accel,
                         NoiseChain::Create(params.accel_noise, "imu.accel_noise"));
  return std::unique_ptr<Imu>(
      new Imu(params, std::move(stream), first_sample_time, std::move(gyro), std::move(accel)));
}

Imu::Imu(const ImuParams& params, RandomStream stream, TimeNs first_sample_time, NoiseChain gyro,
         NoiseChain accel)
    : params_(params),
      stream_(std::move(stream)),
      clock_(first_sample_time, params.rate_hz),
      dt_(1.0 / params.rate_hz),  // OpenVINS's dt
      identity_intrinsics_(params.intrinsics.IsIdentity()),
      gyro_matrix_(params.intrinsics.Tw * Orthonormalised(params.intrinsics.R_IMUtoGYRO)),
      accel_matrix_(params.intrinsics.Ta * Orthonormalised(params.intrinsics.R_IMUtoACC)),
      tg_(params.intrinsics.Tg),
      gyro_chain_(std::move(gyro)),
      accel_chain_(std::move(accel)),
      times_(kChunk),
      kinematics_(kChunk) {
  // Gyro chain first, then accel: the order in which their initial states draw.
  gyro_chain_.Start(dt_, &stream_);
  accel_chain_.Start(dt_, &stream_);
}

TimeNs Imu::SampleTime(int64_t k) const { return clock_.At(k); }

int64_t Imu::SamplesThrough(TimeNs t) const {
  if (t < next_time()) return 0;
  return clock_.FirstAfter(t) - next_index_;
}

absl::StatusOr<size_t> Imu::Generate(const Trajectory& trajectory, absl::Span<ImuSample> out) {
  const TimeRange range = trajectory.valid_range();
  if (!out.empty() && next_time() < range.begin) {
    return absl::OutOfRangeError(absl::StrCat("IMU sample time ", next_time(),
                                              " ns is before the trajectory's start ", range.begin,
                                              " ns"));
  }
  const Eigen::Vector3d gravity(0.0, 0.0, params_.gravity);
  size_t written = 0;
  while (written < out.size()) {
    // The next chunk of times, cut at the end of the valid range.
    size_t n = 0;
    const size_t want = std::min(kChunk, out.size() - written);
    for (; n < want; ++n) {
      const TimeNs t = SampleTime(next_index_ + static_cast<int64_t>(n));
      if (t > range.end) break;
      times_[n] = t;
    }
    if (n == 0) break;
    const bool ok = trajectory.EvaluateSorted(absl::MakeConstSpan(times_.data(), n),
                                              Derivatives::kAcceleration, kinematics_.data());
    if (!ok) {
      // A plugin's failure, not visim's: report it rather than abort.
      return absl::InternalError(
          absl::StrCat("the trajectory rejected times inside its own valid range [", range.begin,
                       ", ", range.end, "] ns (EvaluateSorted returned false for ", times_[0], "..",
                       times_[n - 1], " ns)"));
    }
    if (observer_ != nullptr)
      observer_->Observe(absl::MakeConstSpan(times_.data(), n), kinematics_.data());
    for (size_t i = 0; i < n; ++i) {
      const Kinematics& kin = kinematics_[i];
      ImuSample& s = out[written + i];
      s.t = times_[i];
      s.R_GI = kin.R_GI;
      s.p_GI = kin.p_GI;
      s.v_G = kin.v_G;
      s.w_true = kin.w_I;
      s.f_true = kin.R_GI.transpose() * (kin.a_G + gravity);
      if (identity_intrinsics_) {
        s.wm = s.w_true;
        s.am = s.f_true;
      } else {
        s.wm = gyro_matrix_ * s.w_true + tg_ * s.f_true;
        s.am = accel_matrix_ * s.f_true;
      }
      s.bias_gyro.setZero();
      s.bias_accel.setZero();
      gyro_chain_.AddToSample(&stream_, &s.wm, &s.bias_gyro);
      accel_chain_.AddToSample(&stream_, &s.am, &s.bias_accel);
      gyro_chain_.Propagate(&stream_);
      accel_chain_.Propagate(&stream_);
    }
    written += n;
    next_index_ += static_cast<int64_t>(n);
    if (n < want) break;  // reached the end of the trajectory
  }
  return written;
}

nlohmann::json Imu::Report() const {
  return {{"gyro_noise", gyro_chain_.Report(params_.gyro_noise)},
          {"accel_noise", accel_chain_.Report(params_.accel_noise)},
          {"samples", next_index_}};
}

}  // namespace visim
