#include "eval/association.h"

#include <cstdlib>

#include "base/status_macros.h"

namespace visim::eval {

std::vector<StampPair> AssociateByTime(absl::Span<const TimeNs> est, absl::Span<const TimeNs> gt,
                                       TimeNs max_difference) {
  VISIM_CHECK(max_difference >= 0) << "max_difference " << max_difference;
  std::vector<StampPair> pairs;
  if (gt.empty()) return pairs;
  pairs.reserve(est.size());
  TimeNs last_difference = 0;
  size_t j = 0;
  for (size_t i = 0; i < est.size(); ++i) {
    if (i > 0) {
      VISIM_CHECK(est[i] > est[i - 1]) << "estimate stamps must increase";
    }
    // Nearest ground truth: advance while the next one is at least as close. Stamps increase, so
    // the nearest index never moves backwards.
    while (j + 1 < gt.size() && std::llabs(gt[j + 1] - est[i]) <= std::llabs(gt[j] - est[i])) {
      VISIM_CHECK(gt[j + 1] > gt[j]) << "ground-truth stamps must increase";
      ++j;
    }
    const TimeNs difference = std::llabs(gt[j] - est[i]);
    if (difference > max_difference) continue;
    if (!pairs.empty() && pairs.back().gt_index == j) {
      if (difference < last_difference) {
        pairs.back().est_index = i;
        last_difference = difference;
      }
      continue;
    }
    pairs.push_back({i, j});
    last_difference = difference;
  }
  return pairs;
}

}  // namespace visim::eval
