// The renderer at 1 sample per pixel against a bare Embree packet loop over the same world, in
// the same run: 752 x 480 primary rays (EuRoC's radtan cam0) down the built-in 100 m corridor,
// as 8 triangles (argument 0: one quad per face) and as 800 (argument 1: 1 m strips).
//
//   bazel run //render:render_benchmark
//
// BM_BareIntersect16 only sets up 16 rays from precomputed world-frame directions and calls
// rtcIntersect16; BM_Render adds the pose, per-ray rotation, texture sampling with mip-mapping
// and the sensor pass. Both on one thread. The bar is BM_Render <= 1.3 x BM_BareIntersect16 CPU.

#include <cmath>
#include <memory>
#include <vector>

#include "base/status_macros.h"
#include "benchmark/benchmark.h"
#include "plugins/registry.h"
#include "render/camera_rays.h"
#include "render/embree_scene.h"
#include "render/test/render_test_util.h"

namespace visim {
namespace {

struct Setup {
  std::unique_ptr<World> world[2];
  std::unique_ptr<CameraModel> lens;
  std::unique_ptr<testing::LinearTrajectory> trajectory;
};

// Camera at the corridor's start, 1.5 m up, looking down its axis (+x).
const Setup& TheSetup() {
  static const Setup* setup = [] {
    auto* s = new Setup();
    for (int i = 0; i < 2; ++i) {
      auto world = Registry<World>::Get().Create(
          nlohmann::json{{"type", "corridor"}, {"segment_m", i == 0 ? 0.0 : 1.0}});
      VISIM_CHECK(world.ok()) << world.status().message();
      s->world[i] = std::move(world).value();
    }
    s->lens = testing::MakeLens(R"({"type": "pinhole_radtan", "width": 752, "height": 480,
        "fx": 458.654, "fy": 457.296, "cx": 367.215, "cy": 248.375,
        "distortion": [-0.28340811, 0.07395907, 0.00019359, 1.76187114e-05]})");
    Eigen::Matrix3d R_GC;
    R_GC.col(0) << 0, -1, 0;
    R_GC.col(1) << 0, 0, -1;
    R_GC.col(2) << 1, 0, 0;
    s->trajectory = std::make_unique<testing::LinearTrajectory>(
        R_GC, Eigen::Vector3d(-49.0, 0.2, 1.5), Eigen::Vector3d(0.5, 0, 0));
    return s;
  }();
  return *setup;
}

void BM_BareIntersect16(benchmark::State& state) {
  const Setup& s = TheSetup();
  const World& world = *s.world[state.range(0)];
  auto scene = EmbreeScene::Create(world, 1);
  VISIM_CHECK(scene.ok());
  const CameraRays rays(*s.lens, 1);
  Kinematics k;
  s.trajectory->Evaluate(0, Derivatives::kPose, &k);
  const Eigen::Matrix3f R = k.R_GI.cast<float>();
  const Eigen::Vector3f p = k.p_GI.cast<float>();
  const int n = rays.samples_per_row() * rays.height();
  std::vector<float> dirs(3 * static_cast<size_t>(n));
  for (int r = 0; r < rays.height(); ++r) {
    for (int c = 0; c < rays.samples_per_row(); ++c) {
      const Eigen::Vector3f d = R * Eigen::Map<const Eigen::Vector3f>(rays.bearing(r, c));
      for (int i = 0; i < 3; ++i)
        dirs[3 * (static_cast<size_t>(r) * rays.samples_per_row() + c) + i] = d[i];
    }
  }
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  alignas(64) RTCRayHit16 packet;
  alignas(64) int valid[16];
  for (int i = 0; i < 16; ++i) valid[i] = -1;
  double hits = 0;
  for (auto _ : state) {
    for (int k0 = 0; k0 < n; k0 += 16) {
      for (int i = 0; i < 16; ++i) {
        const float* d = &dirs[3 * static_cast<size_t>(k0 + i)];
        packet.ray.org_x[i] = p.x();
        packet.ray.org_y[i] = p.y();
        packet.ray.org_z[i] = p.z();
        packet.ray.dir_x[i] = d[0];
        packet.ray.dir_y[i] = d[1];
        packet.ray.dir_z[i] = d[2];
        packet.ray.tnear[i] = 0.0f;
        packet.ray.tfar[i] = INFINITY;
        packet.ray.time[i] = 0.0f;
        packet.ray.mask[i] = 0xffffffffu;
        packet.ray.id[i] = 0;
        packet.ray.flags[i] = 0;
        packet.hit.geomID[i] = RTC_INVALID_GEOMETRY_ID;
      }
      rtcIntersect16(valid, (*scene)->scene(), &context, &packet);
      for (int i = 0; i < 16; ++i) hits += packet.ray.tfar[i];
    }
    benchmark::DoNotOptimize(hits);
  }
  state.counters["rays"] = n;
  state.counters["triangles"] = static_cast<double>(world.num_triangles());
  state.SetItemsProcessed(state.iterations() * n);
}

void BM_Render(benchmark::State& state) {
  const Setup& s = TheSetup();
  const World& world = *s.world[state.range(0)];
  const int supersampling = static_cast<int>(state.range(1));
  const bool embree = state.range(2) != 0;
  auto renderer = testing::MakeRenderer(
      absl::StrCat(R"({"threads": 1, "supersampling": )", supersampling, R"(, "intersection": ")",
                   embree ? "embree" : "auto", R"("})"),
      world, *s.trajectory, *s.lens);
  RenderedImage image;
  TimeNs t = 0;
  for (auto _ : state) {
    VISIM_CHECK(renderer->Render(0, t, &image));
    t += 1000000;  // a new pose every frame (1 ms, 0.5 mm)
    benchmark::DoNotOptimize(image.pixels.data());
  }
  const int64_t rays = static_cast<int64_t>(752) * 480 * supersampling * supersampling;
  state.counters["rays"] = static_cast<double>(rays);
  state.counters["triangles"] = static_cast<double>(world.num_triangles());
  state.SetItemsProcessed(state.iterations() * rays);
}

BENCHMARK(BM_BareIntersect16)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
// Arguments: world (0: 8 triangles, 1: 800), supersampling, intersection (0: auto, which casts
// the box's rectangles analytically; 1: Embree, as for a mesh).
BENCHMARK(BM_Render)
    ->Args({0, 1, 0})
    ->Args({1, 1, 0})
    ->Args({1, 2, 0})
    ->Args({0, 1, 1})
    ->Args({1, 1, 1})
    ->Args({1, 2, 1})
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace visim
