// The renderer against OpenCV and against its own definitions: a textured plane matches
// warpPerspective under the true homography; motion blur is the mean of its sub-frames; a
// rolling shutter leans a vertical edge by the predicted amount; images are byte-identical for
// 1 and 2 threads, from run to run and with every instruction set; a fisheye lens beyond 180
// degrees renders.

#include <cmath>
#include <cstring>
#include <memory>
#include <vector>

#include "Eigen/Geometry"
#include "gtest/gtest.h"
#include "opencv2/imgproc.hpp"
#include "plugins/registry.h"
#include "render/test/render_test_util.h"
#include "simd/isa.h"

namespace visim {
namespace testing {
namespace {

// Camera frame C (x right, y down, z forward) looking along +x_G, y_C = -z_G.
Eigen::Matrix3d LookAlongX() {
  Eigen::Matrix3d R;
  R.col(0) << 0, -1, 0;
  R.col(1) << 0, 0, -1;
  R.col(2) << 1, 0, 0;
  return R;
}

TEST(EmbreeRenderer, TexturedPlaneMatchesWarpPerspective) {
  // A 4 m x 4 m floor of 256 x 256 texels (64 texels/m) under a pinhole 2 m above it, tilted by
  // 20 degrees: a pixel spans about 0.45 texel, so level 0 is sampled (as warpPerspective does).
  const int tw = 256, th = 256;
  std::vector<uint8_t> texels = SmoothTexels(tw, th, 7);
  const Eigen::Vector3f corner(-2, -2, 0), U(4, 0, 0), V(0, 4, 0);
  QuadWorld world(corner, U, V, tw, th, texels);
  Eigen::Matrix3d R_GC;
  R_GC.col(0) << 1, 0, 0;
  R_GC.col(1) << 0, -1, 0;
  R_GC.col(2) << 0, 0, -1;
  R_GC = R_GC * Eigen::AngleAxisd(20.0 * M_PI / 180.0, Eigen::Vector3d::UnitX()).toRotationMatrix();
  const Eigen::Vector3d p_GC(0.1, -0.2, 2.0);
  LinearTrajectory trajectory(R_GC, p_GC, Eigen::Vector3d::Zero());
  const int w = 320, h = 240;
  const double f = 300.0;
  auto lens = MakePinhole(w, h, f);
  auto renderer = MakeRenderer(R"({"threads": 2})", world, trajectory, *lens);
  RenderedImage image;
  ASSERT_TRUE(renderer->Render(0, 1000, &image));

  // Texel (x, y) (OpenCV: centre at integers) is the floor point corner + (x+0.5)/tw U + ...
  Eigen::Matrix3d K;
  K << f, 0, 0.5 * (w - 1), 0, f, 0.5 * (h - 1), 0, 0, 1;
  const Eigen::Matrix3d R_CG = R_GC.transpose();
  Eigen::Matrix3d M;
  M.col(0) = R_CG * U.cast<double>() / tw;
  M.col(1) = R_CG * V.cast<double>() / th;
  M.col(2) = R_CG * (corner.cast<double>() + 0.5 * U.cast<double>() / tw +
                     0.5 * V.cast<double>() / th - p_GC);
  const Eigen::Matrix3d H = K * M;
  cv::Mat H_cv(3, 3, CV_64F);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) H_cv.at<double>(r, c) = H(r, c);
  const cv::Mat texture(th, tw, CV_8UC1, texels.data());
  cv::Mat expected, inside;
  cv::warpPerspective(texture, expected, H_cv, cv::Size(w, h), cv::INTER_LINEAR,
                      cv::BORDER_CONSTANT, 0);
  // Only pixels whose source is at least one texel inside the texture.
  cv::warpPerspective(cv::Mat(th - 2, tw - 2, CV_8UC1, 255), inside,
                      H_cv * (cv::Mat_<double>(3, 3) << 1, 0, 1, 0, 1, 1, 0, 0, 1), cv::Size(w, h),
                      cv::INTER_NEAREST, cv::BORDER_CONSTANT, 0);
  double sum = 0.0;
  int n = 0, big = 0;
  for (int r = 0; r < h; ++r) {
    for (int c = 0; c < w; ++c) {
      if (inside.at<uint8_t>(r, c) != 255) continue;
      const double d =
          std::abs(static_cast<double>(image.pixels[r * w + c]) - expected.at<uint8_t>(r, c));
      sum += d;
      big += d > 2.0;
      ++n;
    }
  }
  ASSERT_GT(n, w * h / 2);
  // warpPerspective interpolates at 1/32 texel and rounds; both round to 8 bit.
  EXPECT_LT(sum / n, 0.6) << "mean absolute error [grey levels] over " << n << " pixels";
  EXPECT_LT(big, n / 1000) << "pixels off by more than 2 grey levels";
}

TEST(EmbreeRenderer, DepthAndFlowFollowTheGeometryAndHonourOcclusion) {
  // The tilted camera above the floor of the first test, moving 6 cm sideways per frame, with a
  // 0.3 m square card 1 m above the floor that hides parts of the floor in the next frame. The
  // expected depth and flow come from intersecting each pixel's pinhole ray with the two planes
  // here, in double precision, and the occlusion from where the next camera's line of sight to
  // the floor point crosses the card's plane.
  const Eigen::Vector3f corner(-2, -2, 0), U(4, 0, 0), V(0, 4, 0);
  QuadWorld world(corner, U, V, 64, 64, SmoothTexels(64, 64, 3));
  const Eigen::Vector3d card_corner(0.0, -0.1, 1.0), card_u(0.3, 0, 0), card_v(0, 0.3, 0);
  world.AddQuad(card_corner.cast<float>(), card_u.cast<float>(), card_v.cast<float>());
  Eigen::Matrix3d R_GC;
  R_GC.col(0) << 1, 0, 0;
  R_GC.col(1) << 0, -1, 0;
  R_GC.col(2) << 0, 0, -1;
  R_GC = R_GC * Eigen::AngleAxisd(20.0 * M_PI / 180.0, Eigen::Vector3d::UnitX()).toRotationMatrix();
  const Eigen::Vector3d p_GC(0.1, -0.2, 2.0), velocity(0.6, 0.3, 0.0);
  const TimeNs period = 100000000;  // 0.1 s
  LinearTrajectory trajectory(R_GC, p_GC, velocity);
  const int w = 320, h = 240;
  const double f = 300.0, cx = 0.5 * (w - 1), cy = 0.5 * (h - 1);
  auto lens = MakePinhole(w, h, f);
  // Supersampling: the geometry still comes from the pixel centres.
  auto renderer = MakeRenderer(R"({"threads": 2, "supersampling": 2, "depth": true, "flow": true})",
                               world, trajectory, *lens, 0, period);
  RenderedImage image;
  ASSERT_TRUE(renderer->Render(0, 0, &image));
  ASSERT_EQ(image.depth_m.size(), static_cast<size_t>(w * h));
  ASSERT_EQ(image.flow_px.size(), static_cast<size_t>(2 * w * h));

  const Eigen::Vector3d p_now = p_GC, p_next = p_now + velocity * 0.1;
  // Where the ray from `origin` along `dir` meets the plane z_G = height, and whether that point
  // lies on the card (with `margin` [m] kept away from its edges; negative margin: grown).
  auto on_plane = [](const Eigen::Vector3d& origin, const Eigen::Vector3d& dir, double height) {
    return (height - origin.z()) / dir.z();
  };
  auto on_card = [&](const Eigen::Vector3d& q, double margin) {
    const Eigen::Vector3d d = q - card_corner;
    return d.x() > margin && d.x() < card_u.x() - margin && d.y() > margin &&
           d.y() < card_v.y() - margin;
  };
  int floor_pixels = 0, card_pixels = 0, hidden = 0, flowed = 0;
  double worst_depth = 0.0, worst_flow = 0.0;
  for (int r = 0; r < h; ++r) {
    for (int c = 0; c < w; ++c) {
      const Eigen::Vector3d b((c - cx) / f, (r - cy) / f, 1.0);  // z_C = 1
      const Eigen::Vector3d dir = R_GC * b;
      const double s_floor = on_plane(p_now, dir, 0.0), s_card = on_plane(p_now, dir, 1.0);
      const Eigen::Vector3d q_card = p_now + s_card * dir;
      // Pixels whose ray passes within 1 mm of the card's edge are ambiguous: skipped.
      if (on_card(q_card, -1e-3) && !on_card(q_card, 1e-3)) continue;
      const bool card = on_card(q_card, 0.0);
      const double s = card ? s_card : s_floor;
      const Eigen::Vector3d p_G = p_now + s * dir;
      if (!card && (std::abs(p_G.x()) > 1.99 || std::abs(p_G.y()) > 1.99)) continue;
      (card ? card_pixels : floor_pixels) += 1;
      const double depth = image.depth_m[r * w + c];
      worst_depth = std::max(worst_depth, std::abs(depth - s));  // z_C = s as b.z = 1
      const float u = image.flow_px[2 * (r * w + c)], v = image.flow_px[2 * (r * w + c) + 1];
      // Hidden next frame: the line of sight from the next camera crosses the card first.
      const Eigen::Vector3d sight = p_G - p_next;
      const double lambda = (1.0 - p_next.z()) / sight.z();
      const Eigen::Vector3d crossing = p_next + lambda * sight;
      const bool behind_card = !card && lambda > 0.0 && lambda < 1.0;
      if (behind_card && on_card(crossing, -1e-3) && !on_card(crossing, 1e-3)) continue;
      if (behind_card && on_card(crossing, 0.0)) {
        ++hidden;
        EXPECT_TRUE(std::isnan(u) && std::isnan(v)) << "hidden pixel " << c << ", " << r;
        continue;
      }
      const Eigen::Vector3d p_C = R_GC.transpose() * sight;
      const Eigen::Vector2d expected(f * p_C.x() / p_C.z() + cx - c,
                                     f * p_C.y() / p_C.z() + cy - r);
      ASSERT_TRUE(std::isfinite(u) && std::isfinite(v)) << "visible pixel " << c << ", " << r;
      worst_flow = std::max(worst_flow, (Eigen::Vector2d(u, v) - expected).norm());
      ++flowed;
    }
  }
  EXPECT_GT(floor_pixels, w * h / 2);
  EXPECT_GT(card_pixels, 500);
  EXPECT_GT(hidden, 500);
  EXPECT_GT(flowed, w * h / 2);
  // Float rays and hit points: about 1e-6 relative to 2-4 m.
  EXPECT_LT(worst_depth, 1e-4) << "m";
  EXPECT_LT(worst_flow, 5e-3) << "px";
}

TEST(EmbreeRenderer, WithoutDepthOrFlowThereIsNone) {
  const Eigen::Vector3f corner(-2, -2, 0), U(4, 0, 0), V(0, 4, 0);
  QuadWorld world(corner, U, V, 64, 64, SmoothTexels(64, 64, 3));
  LinearTrajectory trajectory(LookAlongX(), Eigen::Vector3d(0, 0, 1), Eigen::Vector3d::Zero());
  auto lens = MakePinhole(64, 48, 50.0);
  auto renderer = MakeRenderer(R"({"threads": 1})", world, trajectory, *lens);
  RenderedImage image;
  ASSERT_TRUE(renderer->Render(0, 1000, &image));
  EXPECT_TRUE(image.depth_m.empty());
  EXPECT_TRUE(image.flow_px.empty());
}

TEST(EmbreeRenderer, MotionBlurIsTheMeanOfItsSubframes) {
  const int tw = 512, th = 512;
  QuadWorld world(Eigen::Vector3f(3, -4, -4), Eigen::Vector3f(0, 8, 0), Eigen::Vector3f(0, 0, 8),
                  tw, th, SmoothTexels(tw, th, 3));
  LinearTrajectory trajectory(LookAlongX(), Eigen::Vector3d::Zero(),
                              Eigen::Vector3d(0.3, 1.5, 0.2));
  auto lens = MakePinhole(160, 120, 140.0);
  const double exposure = 0.06;
  const int subframes = 5;
  auto blurred =
      MakeRenderer(R"({"effects": {"exposure_s": 0.06, "subframes": 5}, "supersampling": 2})",
                   world, trajectory, *lens);
  auto sharp = MakeRenderer(R"({"supersampling": 2})", world, trajectory, *lens);
  const TimeNs t = 500000000;
  RenderedImage image;
  ASSERT_TRUE(blurred->Render(0, t, &image));
  std::vector<double> mean(image.linear.size(), 0.0);
  for (int k = 0; k < subframes; ++k) {
    const TimeNs tk = t + std::llround(exposure * ((k + 0.5) / subframes - 0.5) * 1e9);
    RenderedImage sub;
    ASSERT_TRUE(sharp->Render(0, tk, &sub));
    for (size_t i = 0; i < mean.size(); ++i) mean[i] += sub.linear[i] / subframes;
  }
  double max_error = 0.0, mean_motion = 0.0;
  RenderedImage centre;
  ASSERT_TRUE(sharp->Render(0, t, &centre));
  for (size_t i = 0; i < mean.size(); ++i) {
    max_error = std::max(max_error, std::abs(mean[i] - image.linear[i]));
    mean_motion += std::abs(centre.linear[i] - image.linear[i]) / mean.size();
  }
  EXPECT_LT(max_error, 1e-5);
  // And the blur is real: it differs from the sharp centre frame.
  EXPECT_GT(mean_motion, 5e-3);
}

TEST(EmbreeRenderer, RollingShutterLeansAVerticalEdgeAsPredicted) {
  // A wall at x = 3 m, bright for y_G > 0 and dark below; the camera slides along +y_G at 2 m/s.
  const int tw = 1000, th = 1000;
  std::vector<uint8_t> texels(tw * th);
  for (int y = 0; y < th; ++y)
    for (int x = 0; x < tw; ++x) texels[y * tw + x] = x < tw / 2 ? 51 : 204;  // 0.2, 0.8
  QuadWorld world(Eigen::Vector3f(3, -5, -5), Eigen::Vector3f(0, 10, 0), Eigen::Vector3f(0, 0, 10),
                  tw, th, texels);
  const double speed = 2.0, line_delay = 30e-6, f = 300.0;
  LinearTrajectory trajectory(LookAlongX(), Eigen::Vector3d::Zero(), Eigen::Vector3d(0, speed, 0));
  const int w = 200, h = 480;
  auto lens = MakePinhole(w, h, f);
  auto renderer = MakeRenderer(
      R"({"supersampling": 4, "effects": {"line_delay_s": 30e-6, "stamp_row": "first"}})", world,
      trajectory, *lens);
  const TimeNs t0 = 100000000;
  RenderedImage image;
  ASSERT_TRUE(renderer->Render(0, t0, &image));
  const double dark = 51 / 255.0, bright = 204 / 255.0;
  for (int r = 0; r < h; ++r) {
    // Bright is on the left (u grows towards -y_G): the bright area of the row is u_edge + 0.5.
    double bright_px = 0.0;
    for (int c = 0; c < w; ++c) bright_px += (image.linear[r * w + c] - dark) / (bright - dark);
    const double measured = bright_px - 0.5;
    // Row r is exposed at t0 + r * line_delay, when the camera is at y = speed * t: the edge
    // (y_G = 0) sits at x_C = speed * t, z_C = 3.
    const double t = 1e-9 * t0 + r * line_delay;
    const double predicted = f * speed * t / 3.0 + 0.5 * (w - 1);
    ASSERT_NEAR(measured, predicted, 0.05) << "row " << r;
  }
}

std::vector<uint8_t> RenderRoomFisheye(int threads, int frames) {
  auto world = Registry<World>::Get().Create(
      nlohmann::json{{"type", "room"}, {"texture", {{"texels_per_m", 50}}}});
  EXPECT_TRUE(world.ok()) << world.status().message();
  LinearTrajectory trajectory(LookAlongX(), Eigen::Vector3d(0, 0, 1.5),
                              Eigen::Vector3d(0.5, 0.2, 0));
  // Equidistant fisheye: 200 degrees across the image circle of radius 150 px.
  auto lens = MakeLens(R"({"type": "equidistant", "width": 320, "height": 320, "fx": 86,
                           "fy": 86, "cx": 159.5, "cy": 159.5, "distortion": [0, 0, 0, 0]})");
  auto renderer =
      MakeRenderer(absl::StrCat(R"({"supersampling": 2, "threads": )", threads,
                                R"(, "effects": {"shot_noise": true, "read_noise_electrons": 5,
                   "exposure_s": 0.01, "subframes": 2, "line_delay_s": 2e-5, "vignetting": 0.3,
                   "gamma": 2.2}})"),
                   **world, trajectory, *lens, 11);
  std::vector<uint8_t> all;
  RenderedImage image;
  for (int k = 0; k < frames; ++k) {
    EXPECT_TRUE(renderer->Render(0, 100000000 + k * 50000000, &image));
    all.insert(all.end(), image.pixels.begin(), image.pixels.end());
  }
  return all;
}

TEST(EmbreeRenderer, ByteIdenticalForAnyThreadCountAndRun) {
  const std::vector<uint8_t> one = RenderRoomFisheye(1, 3);
  const std::vector<uint8_t> two = RenderRoomFisheye(2, 3);
  const std::vector<uint8_t> again = RenderRoomFisheye(2, 3);
  ASSERT_EQ(one.size(), 3u * 320 * 320);
  EXPECT_TRUE(one == two);
  EXPECT_TRUE(two == again);
  // Frames differ (noise and motion), and the fisheye sees the room beyond 90 degrees: pixels at
  // 95 degrees off axis (radius 86 * 1.66 = 143 px) are lit.
  EXPECT_FALSE(std::equal(one.begin(), one.begin() + 320 * 320, one.begin() + 320 * 320));
  int lit = 0, total = 0;
  for (int a = 0; a < 360; a += 10) {
    const int c = static_cast<int>(159.5 + 143 * std::cos(a * M_PI / 180));
    const int r = static_cast<int>(159.5 + 143 * std::sin(a * M_PI / 180));
    lit += one[r * 320 + c] > 5;
    ++total;
  }
  EXPECT_EQ(lit, total);
}

// The 800-triangle corridor through a radtan lens, without effects (the lanes' sensor
// pass) or with `effects`, 8 or 16 bit: the linear radiance and the pixels.
std::pair<std::vector<float>, std::vector<uint8_t>> RenderCorridor(
    const std::string& effects, int supersampling, const std::string& intersection = "auto") {
  auto world = Registry<World>::Get().Create(
      nlohmann::json{{"type", "corridor"}, {"segment_m", 1.0}, {"seed", 4}});
  EXPECT_TRUE(world.ok()) << world.status().message();
  LinearTrajectory trajectory(LookAlongX(), Eigen::Vector3d(-49.0, 0.2, 1.5),
                              Eigen::Vector3d(0.5, 0.1, 0));
  // EuRoC's cam0 at half resolution.
  auto lens = MakeLens(R"({"type": "pinhole_radtan", "width": 376, "height": 240,
      "fx": 229.327, "fy": 228.648, "cx": 183.607, "cy": 124.188,
      "distortion": [-0.28340811, 0.07395907, 0.00019359, 1.76187114e-05]})");
  auto renderer = MakeRenderer(
      absl::StrCat(R"({"threads": 2, "supersampling": )", supersampling, R"(, "intersection": ")",
                   intersection, R"(", "effects": )", effects, "}"),
      **world, trajectory, *lens, 3);
  RenderedImage image;
  std::vector<float> linear;
  std::vector<uint8_t> pixels;
  for (int k = 0; k < 2; ++k) {
    EXPECT_TRUE(renderer->Render(0, 100000000LL + k * 400000000LL, &image));
    linear.insert(linear.end(), image.linear.begin(), image.linear.end());
    pixels.insert(pixels.end(), image.pixels.begin(), image.pixels.end());
  }
  return {linear, pixels};
}

// The AVX2 shading (eight hits of a packet at a time), rectangle casting and sensor pass give
// the portable code's bits: the same pixels and the same linear radiance, with and without
// effects, 8 and 16 bit, for both intersections.
TEST(EmbreeRenderer, ByteIdenticalWithEveryInstructionSet) {
  ASSERT_TRUE(simd::IsaAvailable(simd::Isa::kAvx2)) << "this machine class has AVX2";
  struct Case {
    const char* effects;
    int supersampling;
    const char* intersection;
  };
  const char* const kSensor = R"({"bits": 16, "vignetting": 0.4, "gain": 1.3})";
  const char* const kNoise = R"({"shot_noise": true, "gamma": 2.2, "exposure_s": 0.004})";
  for (const Case& c : {Case{"{}", 1, "auto"}, Case{"{}", 1, "embree"}, Case{kSensor, 2, "auto"},
                        Case{kSensor, 2, "embree"}, Case{kNoise, 1, "auto"}}) {
    SCOPED_TRACE(absl::StrCat(c.effects, " supersampling ", c.supersampling, " ", c.intersection));
    std::pair<std::vector<float>, std::vector<uint8_t>> portable, avx2;
    {
      simd::ScopedIsaCap cap(simd::Isa::kPortable);
      portable = RenderCorridor(c.effects, c.supersampling, c.intersection);
    }
    {
      simd::ScopedIsaCap cap(simd::Isa::kAvx2);
      avx2 = RenderCorridor(c.effects, c.supersampling, c.intersection);
    }
    ASSERT_FALSE(portable.first.empty());
    // Not blank: the texture shows.
    EXPECT_GT(*std::max_element(portable.second.begin(), portable.second.end()), 100);
    ASSERT_EQ(avx2.first.size(), portable.first.size());
    EXPECT_EQ(
        std::memcmp(avx2.first.data(), portable.first.data(), avx2.first.size() * sizeof(float)),
        0);
    EXPECT_TRUE(avx2.second == portable.second);
  }
}

// The analytic intersection of the built-in boxes' rectangles renders what Embree renders from
// their triangles: the hit points differ by float rounding only, so nearly every pixel is equal
// and none is far off (no cracks along the edges where two faces meet).
TEST(EmbreeRenderer, RectanglesRenderAsTheirTriangles) {
  const auto analytic = RenderCorridor("{}", 1, "auto");
  const auto embree = RenderCorridor("{}", 1, "embree");
  ASSERT_EQ(analytic.second.size(), embree.second.size());
  size_t equal = 0, off_by_more_than_2 = 0;
  double sum = 0;
  for (size_t i = 0; i < analytic.second.size(); ++i) {
    const int d = std::abs(analytic.second[i] - embree.second[i]);
    equal += d == 0;
    off_by_more_than_2 += d > 2;
    sum += std::abs(analytic.first[i] - embree.first[i]);
  }
  const double n = static_cast<double>(analytic.second.size());
  EXPECT_GT(equal / n, 0.99);
  EXPECT_LT(off_by_more_than_2 / n, 1e-4);
  EXPECT_LT(sum / n, 1e-3);  // mean absolute linear difference, of a range [0, 1]
}

}  // namespace
}  // namespace testing
}  // namespace visim
