// feature_map.extent = "simulated": the map is generated for the simulated span only (random_rays
// stops stepping once no later point can be seen from the span). The short run's map is the full
// run's first points, exactly, and every frame of the short run observes what the full run
// observes at the same time (same feature ids, true and noisy pixels, points) wherever the full
// run sees no point drawn after the short map's end, i.e. where the path does not come back to
// the span's area later. The scene is tum_corridor mono's sensors on a 300 m circle driven for a
// sixth of a loop, which never comes back (the corridor itself revisits its span all the time). The
// rig observes every visible point here (num_pts far above what a frame sees), so "sees" is
// "observes": with a selection, a visible later point would change the choice among the others. The
// default extent ("trajectory") gives today's outputs.

#include <cstdio>
#include <limits>
#include <memory>
#include <vector>

#include "gtest/gtest.h"
#include "sim/simulator.h"
#include "tests/e2e_util.h"

namespace visim::e2e {
namespace {

struct Frame {
  TimeNs t_cam;
  std::vector<CameraObservation> observations;
};

struct SimulatedRun {
  std::vector<Frame> frames;
  std::vector<Eigen::Vector3d> map;
};

// Every frame up to `until` (IMU clock) of the scene with `patch`, and the map.
SimulatedRun Simulate(nlohmann::json patch, TimeNs until) {
  SimulatedRun run;
  patch["outputs"] = nlohmann::json::array();
  patch["cameras"]["num_pts"] = 100000;
  patch["trajectory"] = {{"type", "circle"},
                         {"file", nullptr},
                         {"radius_m", 300.0},
                         {"period_s", 1200.0},
                         {"duration_s", 200.0}};
  absl::StatusOr<SceneParams> scene = ExampleScene("tum_corridor_mono", patch);
  EXPECT_TRUE(scene.ok()) << scene.status();
  if (!scene.ok()) return run;
  absl::StatusOr<std::unique_ptr<Simulator>> sim = Simulator::Create(*scene);
  EXPECT_TRUE(sim.ok()) << sim.status();
  if (!sim.ok()) return run;
  Simulator::Event event;
  while ((*sim)->Next(&event)) {
    if (event.frame == nullptr) continue;
    if (event.frame->t_imu > until) break;
    run.frames.push_back({event.frame->t_cam, *event.frame->observations});
  }
  EXPECT_TRUE((*sim)->status().ok()) << (*sim)->status();
  const FeatureMap& map = *(*sim)->output_context().map;
  for (size_t i = 0; i < map.size(); ++i) {
    EXPECT_EQ(map.id(i), i);
    run.map.push_back(map.position(i));
  }
  return run;
}

TEST(SpanMapTest, ShortRunObservesWhatTheFullRunObservesAtTheSameTimes) {
  const nlohmann::json short_patch = {{"duration_s", 20.0},
                                      {"feature_map", {{"extent", "simulated"}}}};
  const SimulatedRun short_run = Simulate(short_patch, std::numeric_limits<TimeNs>::max());
  ASSERT_EQ(short_run.frames.size(), 200u);
  const SimulatedRun full_run = Simulate(nlohmann::json::object(), short_run.frames.back().t_cam);
  ASSERT_EQ(full_run.frames.size(), short_run.frames.size());
  const size_t n = short_run.map.size();
  std::printf("map points: span %zu, full %zu\n", n, full_run.map.size());
  ASSERT_LT(n, full_run.map.size() / 4);
  for (size_t i = 0; i < n; ++i) ASSERT_EQ(short_run.map[i], full_run.map[i]) << "point " << i;
  size_t clean = 0;
  for (size_t f = 0; f < short_run.frames.size(); ++f) {
    const Frame& a = short_run.frames[f];
    const Frame& b = full_run.frames[f];
    ASSERT_EQ(a.t_cam, b.t_cam);
    bool later = false;
    for (const CameraObservation& o : b.observations) later = later || o.feature_id >= n;
    if (later) continue;
    ++clean;
    ASSERT_EQ(a.observations.size(), b.observations.size()) << "frame " << f;
    for (size_t i = 0; i < a.observations.size(); ++i) {
      const CameraObservation& x = a.observations[i];
      const CameraObservation& y = b.observations[i];
      ASSERT_EQ(x.feature_id, y.feature_id) << "frame " << f;
      ASSERT_EQ(x.uv_true, y.uv_true) << "frame " << f;
      ASSERT_EQ(x.uv_noisy, y.uv_noisy) << "frame " << f;
    }
  }
  EXPECT_EQ(clean, short_run.frames.size());
}

}  // namespace
}  // namespace visim::e2e
