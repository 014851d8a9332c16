#ifndef VISIM_NOISE_SEED_SET_H_
#define VISIM_NOISE_SEED_SET_H_

// The seeds of a simulation, as OpenVINS names them, plus the Monte Carlo run index.
//
// OpenVINS draws its initial state from `sim_seed_state_init`, perturbs the calibration from
// `sim_seed_preturb` and draws measurement noise from `sim_seed_measurements`; visim keeps the
// same split so one can be varied while the others stay fixed.
//
// Per-run seed (documented so any tool can reproduce a run):
//   RunSeed(base, run_index) = base + run_index * 0x9e3779b97f4a7c15   (mod 2^64)
// Run 0 is the base seed itself, so a single simulation equals Monte Carlo run 0. For a fixed base
// the map is a bijection of run_index (the golden gamma is odd), so two runs never share a seed.
// The stream constructor mixes the result again (see random_stream.h), so neighbouring runs get
// unrelated streams.

#include <cstdint>
#include <string>

#include "absl/strings/string_view.h"
#include "noise/random_stream.h"
#include "plugins/params.h"

namespace visim {

enum class SeedKind { kStateInit, kPerturb, kMeasurements };

struct SeedSet {
  // visim's own default since its first scenes (OpenVINS's sim_seed_state_init defaults to 0; the
  // map streams are visim's own, so equal seeds give different maps anyway).
  uint64_t state_init = 10;
  uint64_t perturb = 0;       // OpenVINS's default sim_seed_preturb
  uint64_t measurements = 0;  // OpenVINS's default sim_seed_measurements
  uint64_t run_index = 0;     // Monte Carlo run; 0 for a single simulation

  template <typename V>
  void Fields(V& v) {
    v("state_init", state_init,
      Field().Doc("seed of the initial state (OpenVINS sim_seed_state_init)"));
    v("perturb", perturb, Field().Doc("seed of the calibration perturbation (sim_seed_preturb)"));
    v("measurements", measurements,
      Field().Doc("seed of the measurement noise (sim_seed_measurements)"));
    v("run_index", run_index, Field().Doc("Monte Carlo run index; 0 is a single run"));
  }

  // The base seed of `kind` (before the run index is applied).
  uint64_t Base(SeedKind kind) const;
  // The seed of `kind` for this run: RunSeed(Base(kind), run_index).
  uint64_t Seed(SeedKind kind) const;
};

inline constexpr uint64_t kRunSeedGamma = 0x9e3779b97f4a7c15ULL;

inline constexpr uint64_t RunSeed(uint64_t base, uint64_t run_index) {
  return base + run_index * kRunSeedGamma;
}

// The stream `stream_name` of the seed `kind` of this run, e.g.
//   MakeStream(seeds, SeedKind::kMeasurements, "imu0")
RandomStream MakeStream(const SeedSet& seeds, SeedKind kind, absl::string_view stream_name);

}  // namespace visim

#endif  // VISIM_NOISE_SEED_SET_H_
