#include "noise/seed_set.h"

namespace visim {

uint64_t SeedSet::Base(SeedKind kind) const {
  switch (kind) {
    case SeedKind::kStateInit:
      return state_init;
    case SeedKind::kPerturb:
      return perturb;
    case SeedKind::kMeasurements:
      return measurements;
  }
  return measurements;  // unreachable: every enumerator is handled above
}

uint64_t SeedSet::Seed(SeedKind kind) const { return RunSeed(Base(kind), run_index); }

RandomStream MakeStream(const SeedSet& seeds, SeedKind kind, absl::string_view stream_name) {
  return RandomStream(seeds.Seed(kind), stream_name);
}

}  // namespace visim
