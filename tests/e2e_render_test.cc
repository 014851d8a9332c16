// Rendered images end to end: the example image scenes run through the engine write one PNG per
// listed frame (read back by OpenCV's imread), byte-identical for 1 and 2 render threads and run
// to run; the in-process stream hands out the same frames' images; the from_world map lies on
// the world's surfaces; points hidden behind a mesh's surfaces are not observed (the features are
// those the images show, and where and whether a rolling shutter's rows show them); a render block
// without a world, or naming a camera the rig lacks, is a config error.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <string>

#include "Eigen/Core"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "opencv2/imgcodecs.hpp"
#include "opencv2/imgproc.hpp"
#include "opencv2/video/tracking.hpp"
#include "sim/simulator.h"
#include "tests/e2e_util.h"

namespace visim {
namespace {

using e2e::ExampleScene;
using e2e::ReadCsv;
using e2e::ReadFolder;
using e2e::RunInto;

std::string TempDir(const std::string& name) {
  const char* tmp = std::getenv("TEST_TMPDIR");
  return std::string(tmp != nullptr ? tmp : "/tmp") + "/" + name;
}

// The mono image scene, 3 s, with coarser textures so the test builds its world quickly.
nlohmann::json ShortPatch(int threads) {
  return {{"duration_s", 3.0},
          {"world", {{"texture", {{"texels_per_m", 40}}}}},
          {"render", {{"threads", threads}}}};
}

// A textured back wall at y = 6 and an untextured panel at y = `panel_y` spanning x in [-1, 2],
// z in [0, 3], as an OBJ file (the panel carries no corners, so no map points).
std::string WriteWallAndPanel(const std::string& dir, double panel_y) {
  std::filesystem::create_directories(dir);
  cv::Mat texture(500, 1200, CV_8UC1, cv::Scalar(128));
  cv::RNG rng(7);
  for (int i = 0; i < 400; ++i) {
    const cv::Point corner(rng.uniform(0, 1200), rng.uniform(0, 500));
    cv::rectangle(texture, corner, corner + cv::Point(rng.uniform(8, 40), rng.uniform(8, 40)),
                  cv::Scalar(rng.uniform(0, 255)), cv::FILLED);
  }
  cv::imwrite(dir + "/wall.png", texture);
  std::ofstream(dir + "/scene.mtl") << "newmtl wall\nKd 1 1 1\nmap_Kd wall.png\n"
                                    << "newmtl panel\nKd 0.3 0.3 0.3\n";
  std::ofstream obj(dir + "/scene.obj");
  obj << "mtllib scene.mtl\n"
      << "v -6 6 -1\nv 6 6 -1\nv 6 6 4\nv -6 6 4\n"
      << "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n"
      << "usemtl wall\nf 1/1 2/2 3/3 4/4\n"
      << "v -1 " << panel_y << " 0\nv 2 " << panel_y << " 0\nv 2 " << panel_y << " 3\nv -1 "
      << panel_y << " 3\n"
      << "usemtl panel\nf 5 6 7 8\n";
  return dir + "/scene.obj";
}

struct SightRun {
  int observations = 0;
  int behind_panel = 0;     // observations whose line of sight crosses the panel at y = 3
  int depth_disagrees = 0;  // observations whose rendered depth is not the point's depth
};

struct SightScene {
  double panel_y = 3.0;
  bool lookahead = true;
  double period_s = 40.0;     // of the circle
  double line_delay_s = 0.0;  // rolling shutter: row r at the stamp + r * line_delay_s
};

// 2 s on a circle of radius 0.5 m around (0, 0, 1.5), the camera looking along the heading
// (+y at the start, towards the wall), rendering depth.
SightRun RunWallAndPanel(const SightScene& s) {
  const std::string dir = TempDir(
      absl::StrCat("sight_", s.panel_y, "_", s.lookahead, "_", s.period_s, "_", s.line_delay_s));
  nlohmann::json json = {
      {"trajectory",
       {{"type", "circle"}, {"radius_m", 0.5}, {"period_s", s.period_s}, {"duration_s", 2.0}}},
      {"imu", {{"rate_hz", 200}}},
      {"cameras",
       {{"cameras",
         {{{"model",
            {{"type", "pinhole"},
             {"width", 640},
             {"height", 480},
             {"fx", 320},
             {"fy", 320},
             {"cx", 319.5},
             {"cy", 239.5}}},
           {"T_IC", {{0, 0, 1, 0}, {-1, 0, 0, 0}, {0, -1, 0, 0}, {0, 0, 0, 1}}},
           {"pixel_noise_sigma", 0.0}}}},
        {"num_pts", 400},
        {"max_depth", 10.0}}},
      {"camera_rate_hz", 10},
      {"start_distance_m", 0.0},
      {"world", {{"type", "obj_mesh"}, {"file", WriteWallAndPanel(dir, s.panel_y)}}},
      {"feature_map", {{"type", "from_world"}}},
      {"render", {{"type", "embree"}, {"depth", true}}},
      {"outputs", nlohmann::json::array()}};
  if (s.line_delay_s > 0.0) {
    json["render"]["effects"] = {{"line_delay_s", s.line_delay_s}, {"stamp_row", "first"}};
  }
  auto scene = ReadScene(json, "sight test", "");
  EXPECT_TRUE(scene.ok()) << scene.status().message();
  SimulatorOptions options;
  options.camera_lookahead = s.lookahead;
  auto sim = Simulator::Create(*scene, options);
  EXPECT_TRUE(sim.ok()) << sim.status().message();
  SightRun run;
  Simulator::Event event;
  while ((*sim)->Next(&event)) {
    if (event.frame == nullptr) continue;
    EXPECT_NE(event.image, nullptr);
    for (const CameraObservation& o : *event.frame->observations) {
      ++run.observations;
      // The pose of the row the point lands on.
      const double t_row =
          1e-9 * static_cast<double>(event.frame->t_imu) + o.uv_true.y() * s.line_delay_s;
      const double angle = 2 * M_PI * t_row / s.period_s;
      const Eigen::Vector3d centre(0.5 * std::cos(angle), 0.5 * std::sin(angle), 1.5);
      const Eigen::Vector3d forward(-std::sin(angle), std::cos(angle), 0.0);
      // Where the line of sight crosses y = 3, if it does before the point.
      const OutputContext& context = (*sim)->output_context();
      const int64_t point = context.cameras->PointIndex(*context.map, o.feature_id);
      if (point < 0) {
        ADD_FAILURE() << "feature id " << o.feature_id << " is not a map point";
        continue;
      }
      const Eigen::Vector3d to = context.map->position(point) - centre;
      const double f = (3.0 - centre.y()) / to.y();
      const Eigen::Vector3d cross = centre + f * to;
      if (f > 0 && f < 1 && cross.x() > -1 && cross.x() < 2 && cross.z() > 0 && cross.z() < 3) {
        ++run.behind_panel;
      }
      const int c = static_cast<int>(std::lround(o.uv_true.x()));
      const int r = static_cast<int>(std::lround(o.uv_true.y()));
      const double depth = to.dot(forward);
      const double rendered = event.image->depth_m[static_cast<size_t>(r) * 640 + c];
      if (std::abs(rendered - depth) > 0.01 * depth) ++run.depth_disagrees;
    }
  }
  EXPECT_TRUE((*sim)->status().ok()) << (*sim)->status().message();
  return run;
}

TEST(E2eRender, PointsHiddenBehindTheWorldAreNotObserved) {
  // The panel behind the camera: the wall's points in the panel's place are observed.
  const SightRun open = RunWallAndPanel({.panel_y = -3.0});
  EXPECT_GT(open.observations, 1000);
  EXPECT_GT(open.behind_panel, 100);
  // Every observation has the depth the image shows at its pixel, but for a few at an edge (the
  // wall's, the panel's) that round to the neighbouring pixel.
  EXPECT_LE(open.depth_disagrees, open.observations / 200);
  std::printf("panel out of view: %d observations, %d behind the panel's place, %d off depth\n",
              open.observations, open.behind_panel, open.depth_disagrees);
  // The panel in front of the wall: none of them, with and without the camera lookahead.
  for (bool lookahead : {true, false}) {
    SCOPED_TRACE(lookahead ? "lookahead" : "no lookahead");
    const SightRun hidden = RunWallAndPanel({.lookahead = lookahead});
    EXPECT_GT(hidden.observations, 500);
    EXPECT_EQ(hidden.behind_panel, 0);
    EXPECT_LE(hidden.depth_disagrees, hidden.observations / 200);
    std::printf("panel in view: %d observations, %d behind the panel, %d off depth\n",
                hidden.observations, hidden.behind_panel, hidden.depth_disagrees);
  }
}

// With a rolling shutter, a point is hidden or not from where the camera is at the time of its
// row: on a fast turn (a quarter turn a second) the panel's edges sweep over the wall's points
// within a frame, and the points its edge covers at their rows' times are not observed.
TEST(E2eRender, RollingShutterHidesPointsFromTheCameraAtTheirRowTime) {
  for (bool lookahead : {true, false}) {
    SCOPED_TRACE(lookahead ? "lookahead" : "no lookahead");
    const SightRun rolling =
        RunWallAndPanel({.lookahead = lookahead, .period_s = 8.0, .line_delay_s = 2e-4});
    EXPECT_GT(rolling.observations, 500);
    EXPECT_EQ(rolling.behind_panel, 0);
    EXPECT_LE(rolling.depth_disagrees, rolling.observations / 200);
    std::printf("rolling shutter: %d observations, %d behind the panel, %d off depth\n",
                rolling.observations, rolling.behind_panel, rolling.depth_disagrees);
  }
}

TEST(E2eRender, OnePngPerListedFrameReadableByOpenCv) {
  auto scene = ExampleScene("tum_corridor_images", ShortPatch(2));
  ASSERT_TRUE(scene.ok()) << scene.status().message();
  const std::string dir = TempDir("render_mono");
  auto summary = RunInto(*scene, dir);
  ASSERT_TRUE(summary.ok()) << summary.status().message();
  const nlohmann::json& counts = summary->json["counts"];
  EXPECT_TRUE(summary->json["built"]["render"].get<bool>());
  EXPECT_EQ(summary->json["built"]["world"], "room");
  const int64_t frames = counts["camera_frames"].get<int64_t>();
  ASSERT_GE(frames, 25);
  EXPECT_EQ(counts["images"].get<int64_t>(), frames);
  EXPECT_EQ(summary->json["outputs"]["euroc_images"]["cam0"].get<int64_t>(), frames);

  // EuRoC's frame list: `#timestamp [ns],filename`, the file named <stamp>.png.
  std::ifstream list(dir + "/mav0/cam0/data.csv");
  std::string line;
  ASSERT_TRUE(std::getline(list, line));
  EXPECT_EQ(line, "#timestamp [ns],filename");
  std::vector<std::string> stamps;
  while (std::getline(list, line)) {
    const size_t comma = line.find(',');
    ASSERT_NE(comma, std::string::npos) << line;
    EXPECT_EQ(line.substr(comma + 1), line.substr(0, comma) + ".png");
    stamps.push_back(line.substr(0, comma));
  }
  ASSERT_EQ(static_cast<int64_t>(stamps.size()), frames);
  int64_t pngs = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir + "/mav0/cam0/data")) {
    pngs += entry.path().extension() == ".png";
  }
  EXPECT_EQ(pngs, frames);
  for (const std::string& stamp : stamps) {
    const std::string png = absl::StrCat(dir, "/mav0/cam0/data/", stamp, ".png");
    const cv::Mat image = cv::imread(png, cv::IMREAD_UNCHANGED);
    ASSERT_FALSE(image.empty()) << png;
    EXPECT_EQ(image.cols, 752);
    EXPECT_EQ(image.rows, 480);
    EXPECT_EQ(image.type(), CV_8UC1);
    // A textured room fills the view: no black holes, real contrast.
    cv::Scalar mean, stddev;
    cv::meanStdDev(image, mean, stddev);
    EXPECT_GT(stddev[0], 20.0) << png;
    EXPECT_EQ(cv::countNonZero(image == 0), 0) << png;
  }

  // The from_world map lies on the room's faces: one coordinate of each point on a face plane.
  auto points = ReadCsv(dir + "/mav0/pointcloud0/data.csv");
  ASSERT_TRUE(points.ok()) << points.status().message();
  ASSERT_GT(points->rows(), 1000u);
  const double lo[3] = {-44.0, -11.0, 0.0}, hi[3] = {8.5, 4.5, 3.5};
  for (size_t p = 0; p < points->rows(); ++p) {
    bool on_face = false;
    for (int i = 0; i < 3; ++i) {
      const double x = points->values[p][i];
      on_face |= std::abs(x - lo[i]) < 1e-5 || std::abs(x - hi[i]) < 1e-5;
      EXPECT_GE(x, lo[i] - 1e-5);
      EXPECT_LE(x, hi[i] + 1e-5);
    }
    EXPECT_TRUE(on_face) << "point " << points->first[p];
  }
}

// A KITTI flow PNG pixel (OpenCV order B, G, R = valid, v, u), or nullopt where invalid.
std::optional<Eigen::Vector2d> KittiFlow(const cv::Mat& flow, int c, int r) {
  const cv::Vec3w& p = flow.at<cv::Vec3w>(r, c);
  if (p[0] == 0) return std::nullopt;
  return Eigen::Vector2d((p[2] - 32768.0) / 64.0, (p[1] - 32768.0) / 64.0);
}

// Two independent paths to one geometry: the sparse features project map points through the
// lens; the flow casts a ray through each pixel centre and projects its hit into the next frame.
// A feature seen in consecutive frames at uv_true then uv_true' must find, at uv_true, the flow
// (interpolated between the four pixel centres around it) uv_true' - uv_true. With a rolling
// shutter both follow the rows: the next frame sees a point at the time of the row it lands on.
void ExpectFlowAlongTheFeatureTracks(const std::string& name, const nlohmann::json& effects) {
  nlohmann::json patch = ShortPatch(2);
  patch["duration_s"] = 1.5;
  patch["render"]["depth"] = true;
  patch["render"]["flow"] = true;
  patch["render"]["effects"] = effects;
  auto scene = ExampleScene("tum_corridor_images", patch);
  ASSERT_TRUE(scene.ok()) << scene.status().message();
  const std::string dir = TempDir(name);
  auto summary = RunInto(*scene, dir);
  ASSERT_TRUE(summary.ok()) << summary.status().message();
  const int64_t frames = summary->json["counts"]["camera_frames"].get<int64_t>();
  EXPECT_EQ(summary->json["outputs"]["euroc_images"]["depth_images"].get<int64_t>(), frames);
  EXPECT_EQ(summary->json["outputs"]["euroc_images"]["flow_images"].get<int64_t>(), frames);

  auto features = ReadCsv(dir + "/mav0/cam0/features.csv");
  ASSERT_TRUE(features.ok()) << features.status().message();
  // Per frame stamp: feature id -> uv_true.
  std::map<int64_t, std::map<int64_t, Eigen::Vector2d>> tracks;
  for (size_t i = 0; i < features->rows(); ++i) {
    const std::vector<double>& v = features->values[i];
    tracks[features->first[i]][static_cast<int64_t>(v[0])] = Eigen::Vector2d(v[3], v[4]);
  }
  ASSERT_GE(static_cast<int64_t>(tracks.size()), frames - 1);
  std::vector<double> errors;
  for (auto it = tracks.begin(); std::next(it) != tracks.end(); ++it) {
    const auto& next = std::next(it)->second;
    const std::string stamp = absl::StrCat(it->first);
    const cv::Mat depth =
        cv::imread(absl::StrCat(dir, "/mav0/cam0/depth/", stamp, ".png"), cv::IMREAD_UNCHANGED);
    const cv::Mat flow =
        cv::imread(absl::StrCat(dir, "/mav0/cam0/flow/", stamp, ".png"), cv::IMREAD_UNCHANGED);
    ASSERT_EQ(depth.type(), CV_16UC1) << stamp;
    ASSERT_EQ(flow.type(), CV_16UC3) << stamp;
    // The room encloses the camera: a depth for nearly every pixel, within the room's size.
    EXPECT_GT(cv::countNonZero(depth), depth.total() * 95 / 100) << stamp;
    double max_mm = 0.0;
    cv::minMaxLoc(depth, nullptr, &max_mm);
    EXPECT_LT(max_mm, 60000.0) << stamp;
    for (const auto& [id, uv] : it->second) {
      const auto seen = next.find(id);
      if (seen == next.end()) continue;
      const int c0 = static_cast<int>(std::floor(uv.x())),
                r0 = static_cast<int>(std::floor(uv.y()));
      if (c0 < 0 || r0 < 0 || c0 + 1 >= flow.cols || r0 + 1 >= flow.rows) continue;
      const double a = uv.x() - c0, b = uv.y() - r0;
      Eigen::Vector2d interpolated = Eigen::Vector2d::Zero();
      bool all_valid = true;
      for (int dr = 0; dr < 2; ++dr) {
        for (int dc = 0; dc < 2; ++dc) {
          const auto f = KittiFlow(flow, c0 + dc, r0 + dr);
          all_valid &= f.has_value();
          if (f.has_value()) interpolated += (dc ? a : 1 - a) * (dr ? b : 1 - b) * *f;
        }
      }
      if (all_valid) errors.push_back((uv + interpolated - seen->second).norm());
    }
  }
  ASSERT_GT(errors.size(), 500u);
  std::sort(errors.begin(), errors.end());
  const double median = errors[errors.size() / 2], p95 = errors[errors.size() * 95 / 100];
  std::printf("%s: flow against feature tracks: %zu tracks, median %.4f px, p95 %.4f px\n",
              name.c_str(), errors.size(), median, p95);
  // The PNG rounds to 1/64 px (up to 0.011 px per vector); the bilinear interpolation of a
  // smooth flow adds little (measured: median 0.004 px, p95 0.007 px, with either shutter; a
  // rolling shutter's flow to the same row of the next frame was off by a median 0.1 px, p95
  // 1 px).
  EXPECT_LT(median, 0.01);
  EXPECT_LT(p95, 0.02);
}

TEST(E2eRender, DepthAndFlowPngsAgreeWithTheFeatureTracks) {
  ExpectFlowAlongTheFeatureTracks("render_depth_flow", {{"bits", 8}});
}

TEST(E2eRender, RollingShutterFlowAgreesWithTheFeatureTracks) {
  ExpectFlowAlongTheFeatureTracks("render_depth_flow_rolling",
                                  {{"bits", 8}, {"line_delay_s", 3e-5}, {"stamp_row", "middle"}});
}

// With a rolling shutter, row v of an image is exposed (v - stamp_row) * line_delay_s after the
// stamp: a point's true pixel is where the pose at its own row's time projects it, so that the
// features are where the images show them. OpenCV's tracker, started from each point's true
// pixel in the global-shutter image of the same frame, finds it in the rolling-shutter image at
// the rolling-shutter features.csv's true pixel; the global-shutter pixels (what features.csv
// held before) are off by about 2 px, up to 12 px in the last rows.
TEST(E2eRender, RollingShutterFeaturesAreWhereTheImagesShowThem) {
  // Per frame stamp: feature id -> uv_true.
  using Tracks = std::map<int64_t, std::map<int64_t, Eigen::Vector2d>>;
  auto run = [](const std::string& name, double line_delay_s, Tracks* tracks) {
    nlohmann::json patch = ShortPatch(2);
    patch["duration_s"] = 1.0;
    patch["render"]["effects"] = {{"line_delay_s", line_delay_s}, {"stamp_row", "first"}};
    auto scene = ExampleScene("tum_corridor_images", patch);
    ASSERT_TRUE(scene.ok()) << scene.status().message();
    ASSERT_TRUE(RunInto(*scene, TempDir(name)).ok());
    auto features = ReadCsv(TempDir(name) + "/mav0/cam0/features.csv");
    ASSERT_TRUE(features.ok()) << features.status().message();
    for (size_t i = 0; i < features->rows(); ++i) {
      const std::vector<double>& v = features->values[i];
      (*tracks)[features->first[i]][static_cast<int64_t>(v[0])] = Eigen::Vector2d(v[3], v[4]);
    }
  };
  Tracks global, rolling;
  run("shutter_global", 0.0, &global);
  run("shutter_rolling", 6e-5, &rolling);
  ASSERT_EQ(global.size(), rolling.size());
  std::vector<double> to_rolling, to_global;
  for (const auto& [stamp, points] : global) {
    const std::string png = absl::StrCat("/mav0/cam0/data/", stamp, ".png");
    const cv::Mat before = cv::imread(TempDir("shutter_global") + png, cv::IMREAD_GRAYSCALE);
    const cv::Mat after = cv::imread(TempDir("shutter_rolling") + png, cv::IMREAD_GRAYSCALE);
    ASSERT_FALSE(before.empty() || after.empty()) << png;
    std::vector<int64_t> ids;
    std::vector<cv::Point2f> start, found;
    for (const auto& [id, uv] : points) {
      if (rolling.at(stamp).count(id) == 0) continue;  // left the image at its row's time
      ids.push_back(id);
      start.emplace_back(static_cast<float>(uv.x()), static_cast<float>(uv.y()));
    }
    std::vector<uint8_t> status;
    std::vector<float> error;
    cv::calcOpticalFlowPyrLK(
        before, after, start, found, status, error, cv::Size(21, 21), 3,
        cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 50, 1e-3));
    for (size_t i = 0; i < ids.size(); ++i) {
      if (!status[i]) continue;
      const Eigen::Vector2d tracked(found[i].x, found[i].y);
      to_rolling.push_back((tracked - rolling.at(stamp).at(ids[i])).norm());
      to_global.push_back((tracked - points.at(ids[i])).norm());
    }
  }
  ASSERT_GT(to_rolling.size(), 1000u);
  std::sort(to_rolling.begin(), to_rolling.end());
  std::sort(to_global.begin(), to_global.end());
  const auto median = [](const std::vector<double>& v) { return v[v.size() / 2]; };
  std::printf(
      "tracked against rolling-shutter pixels: median %.3f px, p90 %.3f px; against "
      "global-shutter pixels: median %.3f px\n",
      median(to_rolling), to_rolling[to_rolling.size() * 9 / 10], median(to_global));
  // Measured: median 0.04 px, p90 0.12 px; against the global-shutter pixels median 1.8 px.
  EXPECT_LT(median(to_rolling), 0.1);
  EXPECT_LT(to_rolling[to_rolling.size() * 9 / 10], 0.3);
  EXPECT_GT(median(to_global), 1.0);
}

// Settings that render in vain or as no camera can are said: outputs that write no image (a
// hand-made list without euroc_images), and a rolling shutter slower than the frame rate.
TEST(E2eRender, RenderingNothingWritesAndAnImpossibleReadoutAreWarned) {
  nlohmann::json patch = ShortPatch(2);
  patch["duration_s"] = 0.5;
  patch["outputs"] = {"euroc"};
  patch["render"]["effects"] = {{"line_delay_s", 1e-3}};
  auto scene = ExampleScene("tum_corridor_images", patch);
  ASSERT_TRUE(scene.ok()) << scene.status().message();
  auto summary = RunInto(*scene, TempDir("render_warnings"));
  ASSERT_TRUE(summary.ok()) << summary.status().message();
  const std::string warnings = absl::StrJoin(summary->warnings, "\n");
  EXPECT_THAT(warnings, ::testing::HasSubstr("render: no output writes the rendered images"));
  EXPECT_THAT(warnings, ::testing::HasSubstr(
                            "render.effects.line_delay_s: camera \"cam0\" reads its rows out in "
                            "0.479 s, longer than its frame period of 0.1 s"));
  EXPECT_THAT(warnings, ::testing::HasSubstr("at most 0.000209 s a row at 10 Hz"));
  // The default outputs and a readout within the period: neither.
  patch.erase("outputs");
  patch["render"]["effects"] = {{"line_delay_s", 2e-4}};
  auto fine = ExampleScene("tum_corridor_images", patch);
  ASSERT_TRUE(fine.ok()) << fine.status().message();
  auto quiet = RunInto(*fine, TempDir("render_no_warnings"));
  ASSERT_TRUE(quiet.ok()) << quiet.status().message();
  EXPECT_THAT(absl::StrJoin(quiet->warnings, "\n"), ::testing::Not(::testing::HasSubstr("render")));
}

TEST(E2eRender, ByteIdenticalForOneAndTwoThreadsAndAcrossRuns) {
  auto one = ExampleScene("tum_corridor_stereo_fisheye_images",
                          {{"duration_s", 1.0},
                           {"world", {{"texture", {{"texels_per_m", 40}}}}},
                           {"render", {{"threads", 1}}}});
  auto two = ExampleScene("tum_corridor_stereo_fisheye_images",
                          {{"duration_s", 1.0},
                           {"world", {{"texture", {{"texels_per_m", 40}}}}},
                           {"render", {{"threads", 2}}}});
  ASSERT_TRUE(one.ok()) << one.status().message();
  ASSERT_TRUE(two.ok()) << two.status().message();
  ASSERT_TRUE(RunInto(*one, TempDir("render_t1")).ok());
  ASSERT_TRUE(RunInto(*two, TempDir("render_t2")).ok());
  ASSERT_TRUE(RunInto(*two, TempDir("render_t2b")).ok());
  auto a = ReadFolder(TempDir("render_t1")), b = ReadFolder(TempDir("render_t2")),
       c = ReadFolder(TempDir("render_t2b"));
  for (auto* folder : {&a, &b, &c}) {
    folder->erase("timing.json");
    folder->erase("resolved_config.json");  // names the thread count
  }
  int images = 0;
  for (const auto& [path, bytes] : a) images += path.find("/data/") != std::string::npos;
  EXPECT_GE(images, 2 * 9) << "both fisheye cameras write images";
  EXPECT_TRUE(a == b) << "1 vs 2 threads";
  EXPECT_TRUE(b == c) << "run to run";
}

TEST(E2eRender, StreamHandsOutEachRenderedFrame) {
  auto scene =
      ExampleScene("tum_corridor_images", {{"duration_s", 1.0},
                                           {"imu", nullptr},
                                           {"world", {{"texture", {{"texels_per_m", 40}}}}},
                                           {"render", {{"effects", {{"bits", 16}}}}}});
  ASSERT_TRUE(scene.ok()) << scene.status().message();
  auto sim = Simulator::Create(*scene);
  ASSERT_TRUE(sim.ok()) << sim.status().message();
  Simulator::Event event;
  int frames = 0;
  while ((*sim)->Next(&event)) {
    ASSERT_NE(event.frame, nullptr);
    ASSERT_NE(event.image, nullptr);
    EXPECT_EQ(event.image->t_cam, event.frame->t_cam);
    EXPECT_EQ(event.image->camera_id, 0);
    EXPECT_EQ(event.image->bits, 16);
    EXPECT_EQ(event.image->stride_bytes, 752u * 2);
    ++frames;
  }
  EXPECT_GE(frames, 9);
}

// Every PNG the euroc_images sink writes (8- and 16-bit frames, depth, flow) decodes, through
// OpenCV's imread, to exactly the pixels the in-process stream hands out for the same frame.
TEST(E2eRender, PngsDecodeToTheStreamedPixels) {
  for (int bits : {8, 16}) {
    SCOPED_TRACE(testing::Message() << bits << "-bit frames");
    auto scene = ExampleScene(
        "tum_corridor_images",
        {{"duration_s", 0.5},
         {"world", {{"texture", {{"texels_per_m", 40}}}}},
         {"render", {{"depth", true}, {"flow", true}, {"effects", {{"bits", bits}}}}}});
    ASSERT_TRUE(scene.ok()) << scene.status().message();
    const std::string dir = TempDir(absl::StrCat("render_pixels_", bits));
    ASSERT_TRUE(RunInto(*scene, dir).ok());
    auto sim = Simulator::Create(*scene);
    ASSERT_TRUE(sim.ok()) << sim.status().message();
    Simulator::Event event;
    int frames = 0;
    while ((*sim)->Next(&event)) {
      if (event.image == nullptr) continue;
      const CameraImage& image = *event.image;
      const std::string name = absl::StrCat("/", image.t_cam, ".png");
      const std::string cam = absl::StrCat(dir, "/mav0/cam", image.camera_id);
      const cv::Mat png = cv::imread(cam + "/data" + name, cv::IMREAD_UNCHANGED);
      const cv::Mat streamed(image.height, image.width, bits == 16 ? CV_16UC1 : CV_8UC1,
                             const_cast<void*>(image.pixels), image.stride_bytes);
      ASSERT_EQ(png.type(), streamed.type()) << name;
      ASSERT_EQ(png.size(), streamed.size()) << name;
      EXPECT_EQ(cv::norm(png, streamed, cv::NORM_INF), 0.0) << name;

      // Depth in rounded millimetres (0: none or beyond 16 bits); KITTI flow as B, G, R =
      // valid, v * 64 + 2^15, u * 64 + 2^15, rounded and clamped to 16 bits.
      ASSERT_NE(image.depth_m, nullptr);
      ASSERT_NE(image.flow_px, nullptr);
      const cv::Mat depth = cv::imread(cam + "/depth" + name, cv::IMREAD_UNCHANGED);
      const cv::Mat flow = cv::imread(cam + "/flow" + name, cv::IMREAD_UNCHANGED);
      ASSERT_EQ(depth.type(), CV_16UC1);
      ASSERT_EQ(flow.type(), CV_16UC3);
      auto sixteen = [](double x) {
        return static_cast<int>(std::clamp(std::round(x), 0.0, 65535.0));
      };
      int64_t depth_mismatches = 0, flow_mismatches = 0;
      for (int r = 0; r < image.height; ++r) {
        for (int c = 0; c < image.width; ++c) {
          const size_t i = static_cast<size_t>(r) * image.width + c;
          const double mm = std::round(image.depth_m[i] * 1000.0);
          depth_mismatches += depth.at<uint16_t>(r, c) != (mm > 0 && mm <= 65535 ? mm : 0);
          const float u = image.flow_px[2 * i], v = image.flow_px[2 * i + 1];
          const bool valid = std::isfinite(u) && std::isfinite(v);
          const cv::Vec3w expected =
              valid ? cv::Vec3w(1, sixteen(v * 64.0 + 32768.0), sixteen(u * 64.0 + 32768.0))
                    : cv::Vec3w(0, 0, 0);
          flow_mismatches += flow.at<cv::Vec3w>(r, c) != expected;
        }
      }
      EXPECT_EQ(depth_mismatches, 0) << name;
      EXPECT_EQ(flow_mismatches, 0) << name;
      ++frames;
    }
    EXPECT_GE(frames, 4);
  }
}

TEST(E2eRender, RenderWithoutWorldIsAConfigError) {
  auto scene = ExampleScene("tum_corridor_images", {{"world", nullptr}, {"feature_map", nullptr}});
  ASSERT_FALSE(scene.ok());
  EXPECT_NE(std::string(scene.status().message()).find("render"), std::string::npos)
      << scene.status().message();
  // And a feature-only scene builds no world and no renderer.
  auto plain = ExampleScene("tum_corridor_mono", {{"duration_s", 0.5}});
  ASSERT_TRUE(plain.ok());
  auto sim = Simulator::Create(*plain);
  ASSERT_TRUE(sim.ok());
  EXPECT_EQ((*sim)->world(), nullptr);
  EXPECT_FALSE((*sim)->Summary()["built"]["render"].get<bool>());
}

// The cameras a render block names are the rig's, each once, checked with the scene (path and
// line) before the world is built.
TEST(E2eRender, RenderCamerasAreTheRigsEachOnce) {
  auto scene =
      ExampleScene("tum_corridor_images", {{"render", {{"cameras", {"nope", "cam0", "cam0"}}}}});
  ASSERT_FALSE(scene.ok());
  const std::string message(scene.status().message());
  EXPECT_THAT(message,
              ::testing::HasSubstr("render.cameras[0]: no camera \"nope\" (cameras: cam0)"));
  EXPECT_THAT(message, ::testing::HasSubstr("render.cameras[2]: camera \"cam0\" is listed twice"));
}

}  // namespace
}  // namespace visim
