#ifndef VISIM_EVAL_ASSOCIATION_H_
#define VISIM_EVAL_ASSOCIATION_H_

#include <cstddef>
#include <vector>

#include "absl/types/span.h"
#include "trajectory/time.h"

namespace visim::eval {

// One estimate stamp matched to one ground-truth stamp.
struct StampPair {
  size_t est_index = 0;
  size_t gt_index = 0;
};

// Matches stamps by time. Every estimate stamp takes the nearest ground-truth stamp and keeps it
// when they are at most `max_difference` apart (inclusive). A ground-truth stamp serves at most
// one estimate: when several estimates pick the same one, the closest wins (ties: the earlier).
// No interpolation: with ground truth written at a high rate (visim writes it at the IMU rate)
// the nearest pose is within half a sample. Both inputs must be strictly increasing; the pairs
// come out increasing in both indices. O(n + m).
std::vector<StampPair> AssociateByTime(absl::Span<const TimeNs> est, absl::Span<const TimeNs> gt,
                                       TimeNs max_difference);

}  // namespace visim::eval

#endif  // VISIM_EVAL_ASSOCIATION_H_
