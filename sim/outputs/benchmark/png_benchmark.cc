// PNG encoding of one rendered 752 x 480 frame (EuRoC's radtan cam0 in the textured room of
// configs/tum_corridor_images.json, 8-bit): io/png_file's EncodePng, which the euroc_images sink
// uses, against OpenCV's imencode, which it used before, at the same zlib levels. Both produce
// the same bytes (io/test/image_file_test.cc), so the figures compare the two call paths.
//
//   bazel run //sim/outputs:png_benchmark -- --benchmark_repetitions=5
//       --benchmark_report_aggregates_only=true   (one command line)

#include <string>
#include <vector>

#include "base/status_macros.h"
#include "benchmark/benchmark.h"
#include "io/png_file.h"
#include "opencv2/imgcodecs.hpp"
#include "plugins/registry.h"
#include "render/test/render_test_util.h"
#include "world/world.h"

namespace visim {
namespace {

const RenderedImage& Frame() {
  static const RenderedImage* frame = [] {
    auto world = Registry<World>::Get().Create(nlohmann::json::parse(R"({"type": "room",
        "min": [-44.0, -11.0, 0.0], "max": [8.5, 4.5, 3.5], "seed": 0,
        "texture": {"pattern": "mixed", "texels_per_m": 100, "checker_m": 0.5}})"));
    VISIM_CHECK(world.ok()) << world.status().message();
    const auto lens = testing::MakeLens(R"({"type": "pinhole_radtan", "width": 752,
        "height": 480, "fx": 458.654, "fy": 457.296, "cx": 367.215, "cy": 248.375,
        "distortion": [-0.28340811, 0.07395907, 0.00019359, 1.76187114e-05]})");
    Eigen::Matrix3d R_GC;  // looking down the room's long axis (-x), 1.5 m up
    R_GC.col(0) << 0, 1, 0;
    R_GC.col(1) << 0, 0, -1;
    R_GC.col(2) << -1, 0, 0;
    const testing::LinearTrajectory trajectory(R_GC, Eigen::Vector3d(5.0, -3.0, 1.5),
                                               Eigen::Vector3d::Zero());
    auto renderer = testing::MakeRenderer(R"({"threads": 1})", **world, trajectory, *lens);
    auto* image = new RenderedImage();
    VISIM_CHECK(renderer->Render(0, 0, image));
    return image;
  }();
  return *frame;
}

void BM_EncodePng(benchmark::State& state) {
  const RenderedImage& frame = Frame();
  const PngPixels pixels{frame.width, frame.height,        1,
                         frame.bits,  frame.pixels.data(), frame.stride_bytes()};
  std::string png;
  for (auto _ : state) {
    VISIM_CHECK(EncodePng(pixels, static_cast<int>(state.range(0)), &png).ok());
    benchmark::DoNotOptimize(png.data());
  }
  state.counters["bytes"] = static_cast<double>(png.size());
}

void BM_OpenCvImencode(benchmark::State& state) {
  const RenderedImage& frame = Frame();
  const cv::Mat image(frame.height, frame.width, frame.bits == 16 ? CV_16UC1 : CV_8UC1,
                      const_cast<uint8_t*>(frame.pixels.data()), frame.stride_bytes());
  const std::vector<int> params = {cv::IMWRITE_PNG_COMPRESSION, static_cast<int>(state.range(0))};
  std::vector<uint8_t> png;
  for (auto _ : state) {
    VISIM_CHECK(cv::imencode(".png", image, png, params));
    benchmark::DoNotOptimize(png.data());
  }
  state.counters["bytes"] = static_cast<double>(png.size());
}

BENCHMARK(BM_EncodePng)->Arg(1)->Arg(3)->Arg(6)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_OpenCvImencode)->Arg(1)->Arg(3)->Arg(6)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace visim
