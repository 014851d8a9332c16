// OpenCV's own front end on a rendered sequence: Shi-Tomasi corners (goodFeaturesToTrack) in the
// first frame, tracked frame to frame by pyramidal Lucas-Kanade (calcOpticalFlowPyrLK) over 120
// frames. Each corner is back-projected to the world surface with the first frame's true pose;
// its projection with each later frame's true pose must agree with where the tracker found it.
// Bar: median error <= 0.2 px over every (track, frame) pair, no noise or blur.

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "Eigen/Geometry"
#include "gtest/gtest.h"
#include "opencv2/imgproc.hpp"
#include "opencv2/video/tracking.hpp"
#include "plugins/registry.h"
#include "render/test/render_test_util.h"

namespace visim {
namespace testing {
namespace {

// The nearest hit of the ray o + t d (t > 0) with the world's triangles (Moller-Trumbore).
bool CastRay(const World& world, const Eigen::Vector3d& o, const Eigen::Vector3d& d,
             Eigen::Vector3d* hit) {
  double best = std::numeric_limits<double>::infinity();
  for (const Surface& s : world.surfaces()) {
    for (const auto& tri : s.triangles) {
      const Eigen::Vector3d a = s.vertices[tri[0]].cast<double>();
      const Eigen::Vector3d e1 = s.vertices[tri[1]].cast<double>() - a;
      const Eigen::Vector3d e2 = s.vertices[tri[2]].cast<double>() - a;
      const Eigen::Vector3d p = d.cross(e2);
      const double det = e1.dot(p);
      if (std::abs(det) < 1e-12) continue;
      const Eigen::Vector3d q = o - a;
      const double u = q.dot(p) / det;
      const Eigen::Vector3d r = q.cross(e1);
      const double v = d.dot(r) / det;
      const double t = e2.dot(r) / det;
      if (u >= 0 && v >= 0 && u + v <= 1 && t > 1e-9 && t < best) best = t;
    }
  }
  if (!std::isfinite(best)) return false;
  *hit = o + best * d;
  return true;
}

cv::Mat AsMat(RenderedImage& image) {
  return cv::Mat(image.height, image.width, CV_8UC1, image.pixels.data()).clone();
}

TEST(RenderedSequence, OpenCvKltTracksAgreeWithTheTrueGeometry) {
  auto world = Registry<World>::Get().Create(nlohmann::json{{"type", "room"}});
  ASSERT_TRUE(world.ok()) << world.status().message();
  // Looking along +x (the far wall 5 m ahead at the start), turned 10 degrees left, sliding.
  Eigen::Matrix3d R_GC;
  R_GC.col(0) << 0, -1, 0;
  R_GC.col(1) << 0, 0, -1;
  R_GC.col(2) << 1, 0, 0;
  R_GC = Eigen::AngleAxisd(0.17, Eigen::Vector3d::UnitZ()).toRotationMatrix() * R_GC;
  LinearTrajectory trajectory(R_GC, Eigen::Vector3d(-2.0, -1.5, 1.4),
                              Eigen::Vector3d(0.25, 0.35, 0.03));
  const int w = 320, h = 240;
  const double f = 250.0;
  auto lens = MakePinhole(w, h, f);
  auto renderer = MakeRenderer(R"({"supersampling": 3})", **world, trajectory, *lens);
  const int frames = 120;
  const TimeNs dt = 50000000;  // 20 Hz

  RenderedImage image;
  ASSERT_TRUE(renderer->Render(0, 0, &image));
  cv::Mat previous = AsMat(image);
  std::vector<cv::Point2f> points;
  cv::goodFeaturesToTrack(previous, points, 150, 0.01, 10);
  cv::cornerSubPix(previous, points, cv::Size(5, 5), cv::Size(-1, -1),
                   cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 40, 0.001));
  ASSERT_GE(points.size(), 100u);
  Kinematics k0;
  ASSERT_TRUE(trajectory.Evaluate(0, Derivatives::kPose, &k0));
  std::vector<Eigen::Vector3d> landmarks;
  for (const cv::Point2f& p : points) {
    Eigen::Vector3d bearing, hit;
    ASSERT_TRUE(lens->Unproject(Eigen::Vector2d(p.x, p.y), &bearing));
    ASSERT_TRUE(CastRay(**world, k0.p_GI, k0.R_GI * bearing, &hit));
    landmarks.push_back(hit);
  }
  std::vector<bool> alive(points.size(), true);
  std::vector<double> errors;
  for (int k = 1; k < frames; ++k) {
    ASSERT_TRUE(renderer->Render(0, k * dt, &image));
    cv::Mat current = AsMat(image);
    std::vector<cv::Point2f> next;
    std::vector<uint8_t> status;
    std::vector<float> err;
    cv::calcOpticalFlowPyrLK(
        previous, current, points, next, status, err, cv::Size(21, 21), 3,
        cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 50, 0.001));
    Kinematics kin;
    ASSERT_TRUE(trajectory.Evaluate(k * dt, Derivatives::kPose, &kin));
    for (size_t i = 0; i < points.size(); ++i) {
      if (!alive[i] || !status[i]) {
        alive[i] = false;
        continue;
      }
      Eigen::Vector2d uv;
      const Eigen::Vector3d p_C = kin.R_GI.transpose() * (landmarks[i] - kin.p_GI);
      if (!lens->Project(p_C, &uv) || uv.x() < 12 || uv.y() < 12 || uv.x() > w - 12 ||
          uv.y() > h - 12) {
        alive[i] = false;  // leaving the image
        continue;
      }
      errors.push_back((uv - Eigen::Vector2d(next[i].x, next[i].y)).norm());
    }
    points = next;
    previous = current;
  }
  const int surviving = static_cast<int>(std::count(alive.begin(), alive.end(), true));
  ASSERT_GE(surviving, 30) << "tracks alive after " << frames << " frames";
  ASSERT_GE(errors.size(), 5000u);
  std::nth_element(errors.begin(), errors.begin() + errors.size() / 2, errors.end());
  const double median = errors[errors.size() / 2];
  std::nth_element(errors.begin(), errors.begin() + errors.size() * 9 / 10, errors.end());
  const double p90 = errors[errors.size() * 9 / 10];
  RecordProperty("median_px", std::to_string(median));
  EXPECT_LE(median, 0.2) << "median reprojection error [px]; 90th percentile " << p90;
  std::printf(
      "KLT over %d frames: %zu (track, frame) pairs, %d tracks alive, median %.3f px, "
      "90th percentile %.3f px\n",
      frames, errors.size(), surviving, median, p90);
}

}  // namespace
}  // namespace testing
}  // namespace visim
