#ifndef VISIM_EVAL_TRAJECTORY_IO_H_
#define VISIM_EVAL_TRAJECTORY_IO_H_

// Reading estimated and ground-truth trajectories for evaluation: TUM and EuRoC files (through
// trajectory/pose_file.h) and the text files OpenVINS writes, with their covariances.

#include <string>
#include <vector>

#include "Eigen/Core"
#include "absl/status/statusor.h"
#include "trajectory/pose_file.h"

namespace visim::eval {

// A trajectory with optional per-pose covariances.
//
// Error conventions (those of OpenVINS): the orientation error is the body-frame rotation vector
// dtheta with R_GI_true = R_GI_est * Exp(dtheta) [rad]; the position error is
// p_GI_true - p_GI_est, in G [m].
struct EvalTrajectory {
  std::vector<StampedPose> poses;
  // Either empty or one entry per pose.
  std::vector<Eigen::Matrix3d> cov_orientation;  // [rad^2]
  std::vector<Eigen::Matrix3d> cov_position;     // [m^2]
  // What the reader normalised: quaternions off unit by more than the silent 1e-3 (accepted
  // under a raised tolerance), and the worst with its line.
  PoseFileNotes notes;

  bool has_covariance() const { return !cov_position.empty(); }
};

enum class TrajectoryFormat {
  kAuto,
  // `t x y z qx qy qz qw` (seconds), space separated. Also OpenVINS's path_gt/path_est files
  // without covariance.
  kTum,
  // `timestamp[ns],p_x,p_y,p_z,q_w,q_x,q_y,q_z,...` (EuRoC ground-truth CSV).
  kEuroc,
  // OpenVINS's ov_eval trajectory file (pose_to_file / path_est.txt): 8 columns as TUM, or 20 with
  // the upper triangles of the orientation then the position covariance:
  // `t tx ty tz qx qy qz qw Pr11 Pr12 Pr13 Pr22 Pr23 Pr33 Pt11 Pt12 Pt13 Pt22 Pt23 Pt33`.
  kOpenVinsPath,
  // OpenVINS's simulation state files (state_est.txt / state_gt.txt): `t qx qy qz qw px py pz ...`
  // (the JPL q_GtoI written there has the numbers of the Hamilton q_GI), with the standard
  // deviations in a companion state_std.txt: `t sigma_ori(3) sigma_pos(3) ...`.
  kOpenVinsState,
};

// "auto", "tum", "euroc", "ov_path", "ov_state"; InvalidArgument otherwise.
absl::StatusOr<TrajectoryFormat> ParseTrajectoryFormat(const std::string& name);
const char* TrajectoryFormatName(TrajectoryFormat format);

// Looks at the first data line: a comma means EuRoC; 8 space-separated columns TUM; 20 the
// OpenVINS path file with covariance; 19 or more (other than 20) an OpenVINS state file.
// InvalidArgument naming the file and line when none fits.
absl::StatusOr<TrajectoryFormat> DetectTrajectoryFormat(const std::string& path);

// Reads an OpenVINS path file (see kOpenVinsPath). Every line must have the same number of
// columns (8 or 20). Errors name the file and line: a value that does not parse or is not finite,
// a time that does not increase, a quaternion whose norm is off by more than
// options.quaternion_norm_tolerance (1e-3 by default; smaller defects are normalised), a covariance
// that is not positive definite, fewer than options.min_poses.
absl::StatusOr<EvalTrajectory> ReadOpenVinsPathFile(const std::string& path,
                                                    const PoseFileOptions& options = {});

// Reads an OpenVINS state file and, if `std_path` is not empty, its standard-deviation file,
// which must have the same times line by line (diagonal covariances). Same checks as above.
absl::StatusOr<EvalTrajectory> ReadOpenVinsStateFile(const std::string& path,
                                                     const std::string& std_path,
                                                     const PoseFileOptions& options = {});

// Reads `path` in `format` (kAuto detects it). `std_path` is only allowed with kOpenVinsState.
// `options` bound the pose count and the quaternions' norm defect, in every format.
absl::StatusOr<EvalTrajectory> ReadTrajectory(const std::string& path, TrajectoryFormat format,
                                              const std::string& std_path = "",
                                              const PoseFileOptions& options = {});

// Parses a decimal number of seconds ("1403636579.763555584", "-0.5", "12") exactly to
// nanoseconds; digits beyond the ninth decimal are rounded. Exponent notation goes through a
// double. False if `text` is not a number.
bool ParseSecondsExactly(const std::string& text, TimeNs* out);

}  // namespace visim::eval

#endif  // VISIM_EVAL_TRAJECTORY_IO_H_
