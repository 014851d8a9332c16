#ifndef VISIM_SIM_START_RULE_H_
#define VISIM_SIM_START_RULE_H_

#include "absl/status/statusor.h"
#include "trajectory/time.h"
#include "trajectory/trajectory.h"

namespace visim {

// OpenVINS's start rule (`sim_distance_threshold`): from the trajectory's first valid time, step
// by `step` (the camera period) and sum the distance between consecutive positions; the
// simulation starts at the first step where the sum exceeds `start_distance_m`. 0 starts at the
// first valid time. FailedPrecondition if the trajectory ends before it has moved that far.
absl::StatusOr<TimeNs> FindStartTime(const Trajectory& trajectory, double start_distance_m,
                                     TimeNs step);

}  // namespace visim

#endif  // VISIM_SIM_START_RULE_H_
