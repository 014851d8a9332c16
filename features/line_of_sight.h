#ifndef VISIM_FEATURES_LINE_OF_SIGHT_H_
#define VISIM_FEATURES_LINE_OF_SIGHT_H_

// Whether a camera centre sees points unobstructed by the scene's geometry: the occlusion part
// of visibility, for scenes whose world can hide map points behind its surfaces (a renderer
// provides it; visibility.h applies it when given one).

#include <cstdint>
#include <vector>

#include "Eigen/Core"
#include "absl/types/span.h"

namespace visim {

class LineOfSight {
 public:
  virtual ~LineOfSight() = default;
  // clear[i] = 1 where no surface lies between from[i] and points[i], else 0; `from` holds one
  // point per point, or one for them all. A point on a surface does not hide itself: the segment
  // ends a small fraction of its length short of the point. Called from several threads at once.
  virtual void Test(absl::Span<const Eigen::Vector3d> from,
                    absl::Span<const Eigen::Vector3d> points,
                    std::vector<uint8_t>* clear) const = 0;
};

}  // namespace visim

#endif  // VISIM_FEATURES_LINE_OF_SIGHT_H_
