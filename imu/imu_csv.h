#ifndef VISIM_IMU_IMU_CSV_H_
#define VISIM_IMU_IMU_CSV_H_

// Reading IMU logs in the EuRoC `imu0/data.csv` layout:
//   #timestamp [ns],w_RS_S_x [rad s^-1],w_RS_S_y,w_RS_S_z,a_RS_S_x [m s^-2],a_RS_S_y,a_RS_S_z
// Lines starting with '#' are comments; timestamps are integer nanoseconds and must increase. The
// file may be gzip-compressed, and `path` missing with `path`.gz present reads that (a folder
// written with "compression": "gzip").

#include <string>
#include <vector>

#include "Eigen/Core"
#include "absl/status/statusor.h"
#include "trajectory/time.h"

namespace visim {

struct ImuLog {
  std::vector<TimeNs> t;
  std::vector<Eigen::Vector3d> w;  // [rad/s]
  std::vector<Eigen::Vector3d> a;  // [m/s^2]
};

// Errors (NotFound, InvalidArgument) name the file and line.
absl::StatusOr<ImuLog> ReadEurocImuCsv(const std::string& path);

}  // namespace visim

#endif  // VISIM_IMU_IMU_CSV_H_
