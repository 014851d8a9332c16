#ifndef VISIM_SIM_CAMERA_FRAME_H_
#define VISIM_SIM_CAMERA_FRAME_H_

#include <vector>

#include "rig/camera_rig.h"
#include "trajectory/time.h"

namespace visim {

// One camera frame as the event stream delivers it.
struct CameraFrame {
  int camera_id = 0;
  TimeNs t_cam = 0;  // stamp on the camera clock (what a dataset records)
  TimeNs t_imu = 0;  // when it was taken, IMU clock: t_imu = t_cam + time_offset_s
  const std::vector<CameraObservation>* observations = nullptr;
};

}  // namespace visim

#endif  // VISIM_SIM_CAMERA_FRAME_H_
