// The "rosbag" output, read back by Debian's python3-rosbag (tests/rosbag_check.py), a reader
// visim did not write:
// - a tum_corridor run writing both the EuRoC folder and a bag (each compression): every IMU,
//   ground-truth, frame and feature stamp and value of the folder is in the bag, exactly, and
//   the reader's rosbag-info summary (topics, types, counts, start, end, duration) equals
//   summary.json;
// - lenses ROS can describe get a CameraInfo (plumb_bob, equidistant), the others none, as the
//   summary says;
// - rendered images (synthetic mono8 with padded rows, and mono16) driven through
//   OutputSink::OnImage equal, byte for byte, the PNGs OpenCV wrote of the same pixels;
// - a bag that cannot be created, and a disk that fills up mid-run, fail the run with the
//   earlier output folder untouched and nothing left beside it.

#include <filesystem>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "base/json_file.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "opencv2/imgcodecs.hpp"
#include "plugins/registry.h"
#include "rig/camera_rig.h"
#include "sim/camera_frame.h"
#include "sim/output_sink.h"
#include "tests/e2e_util.h"
#include "tests/tool_runner.h"

namespace visim::e2e {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;
using ::visim::testing::Listing;
using ::visim::testing::MakeTempDir;
using ::visim::testing::RunTool;
using ::visim::testing::ToolResult;
using ::visim::testing::WriteTextFile;

// Debian's interpreter, where python3-rosbag is installed (not whatever python3 is first on PATH).
constexpr char kPython[] = "/usr/bin/python3";

ToolResult CheckBag(const std::string& args) {
  return RunTool(absl::StrCat(kPython, " tests/rosbag_check.py ", args));
}

std::string TestName() {
  std::string name = ::testing::UnitTest::GetInstance()->current_test_info()->name();
  for (char& c : name) c = (c == '/') ? '_' : c;
  return name;
}

class RosbagCompressionTest : public ::testing::TestWithParam<std::string> {};

TEST_P(RosbagCompressionTest, MonoBagEqualsTheEurocFolder) {
  const std::string dir = MakeTempDir(TestName()) + "/out";
  auto scene =
      ExampleScene("tum_corridor_mono",
                   {{"duration_s", 4.0},
                    {"outputs",
                     {{{"type", "euroc"}},
                      {{"type", "rosbag"}, {"compression", GetParam()}, {"chunk_kib", 64}}}}});
  ASSERT_TRUE(scene.ok()) << scene.status();
  auto summary = RunInto(*scene, dir);
  ASSERT_TRUE(summary.ok()) << summary.status();
  const nlohmann::json& bag = summary->json["outputs"]["rosbag"];
  EXPECT_EQ(bag["topics"]["/imu0"]["messages"], summary->json["counts"]["imu_samples"]);
  EXPECT_EQ(bag["camera_info"], nlohmann::json::array({"plumb_bob"}));
  const std::string compression = GetParam() == "none" ? "none" : GetParam();
  const ToolResult r =
      CheckBag(absl::StrCat("--bag=", dir, "/dataset.bag --summary=", dir,
                            "/summary.json --euroc=", dir, "/mav0 --compression=", compression));
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("/imu0 sensor_msgs/Imu"));
  EXPECT_THAT(r.output, HasSubstr("/cam0/features sensor_msgs/PointCloud"));
  std::printf("%s", r.output.c_str());
}

INSTANTIATE_TEST_SUITE_P(Compressions, RosbagCompressionTest,
                         ::testing::Values("none", "lz4", "bz2"));

TEST(RosbagTest, CameraInfoOnlyForLensesRosDescribes) {
  const std::string dir = MakeTempDir(TestName()) + "/out";
  auto json = ExampleSceneJson("tum_corridor_stereo");
  ASSERT_TRUE(json.ok()) << json.status();
  (*json)["duration_s"] = 2.0;
  (*json)["cameras"]["cameras"][0]["model"] = {{"type", "equidistant"}};
  (*json)["cameras"]["cameras"][1]["model"] = {{"type", "eucm"}};
  (*json)["outputs"] = {{{"type", "euroc"}}, {{"type", "rosbag"}}};
  auto scene = ReadScene(*json, "configs/tum_corridor_stereo.json", "configs");
  ASSERT_TRUE(scene.ok()) << scene.status();
  auto summary = RunInto(*scene, dir);
  ASSERT_TRUE(summary.ok()) << summary.status();
  const nlohmann::json& notes = summary->json["outputs"]["rosbag"]["camera_info"];
  ASSERT_EQ(notes.size(), 2u);
  EXPECT_EQ(notes[0], "equidistant");
  EXPECT_THAT(notes[1].get<std::string>(), HasSubstr("no distortion model for eucm"));
  const ToolResult r = CheckBag(absl::StrCat("--bag=", dir, "/dataset.bag --summary=", dir,
                                             "/summary.json --euroc=", dir, "/mav0"));
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("cam1: "));
  EXPECT_THAT(r.output, Not(HasSubstr("/cam1/camera_info")));
  std::printf("%s", r.output.c_str());
}

// Synthetic frames: a pattern that differs per pixel, row and frame, so any shift, stride or
// byte-order slip shows.
std::vector<uint8_t> Pattern(int width, int height, size_t stride, int bits, int frame) {
  std::vector<uint8_t> pixels(stride * height, 0xAB);  // padding bytes must not leak
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const uint32_t v = static_cast<uint32_t>(x * 7919 + y * 104729 + frame * 1299709) ^
                         static_cast<uint32_t>(x * y);
      if (bits == 8) {
        pixels[y * stride + x] = static_cast<uint8_t>(v);
      } else {
        const uint16_t w = static_cast<uint16_t>(v);
        std::memcpy(&pixels[y * stride + 2 * x], &w, 2);
      }
    }
  }
  return pixels;
}

TEST(RosbagTest, ImagesEqualThePngs) {
  const std::string dir = MakeTempDir(TestName());
  CameraRigParams rig;
  rig.cameras = {CameraParams(), CameraParams()};
  nlohmann::json calibration = {{"cameras", nlohmann::json::array()}};
  for (const CameraParams& c : rig.cameras) calibration["cameras"].push_back(WriteParams(c));
  const int width = calibration["cameras"][0]["model"]["width"];
  const int height = calibration["cameras"][0]["model"]["height"];

  auto sink = Registry<OutputSink>::Get().Create(
      {{"type", "rosbag"}, {"compression", "lz4"}, {"chunk_kib", 256}}, "outputs[0]");
  ASSERT_TRUE(sink.ok()) << sink.status();
  OutputContext context;
  context.dir = dir;
  context.cameras = &rig;
  context.calibration_true = calibration;
  ASSERT_TRUE((*sink)->Open(context).ok());

  const std::vector<CameraObservation> none;
  const int bits[2] = {8, 16};
  const size_t stride[2] = {static_cast<size_t>(width) + 48, 2 * static_cast<size_t>(width)};
  for (int frame = 0; frame < 6; ++frame) {
    for (int cam = 0; cam < 2; ++cam) {
      const TimeNs t = 1403636579763555584 + frame * 50000000LL + cam;  // EuRoC-like epoch
      (*sink)->OnFrame({cam, t, t, &none});
      const std::vector<uint8_t> pixels = Pattern(width, height, stride[cam], bits[cam], frame);
      (*sink)->OnImage({cam, t, width, height, bits[cam], pixels.data(), stride[cam]});
      const std::string png_dir = absl::StrCat(dir, "/png/cam", cam);
      std::filesystem::create_directories(png_dir);
      const cv::Mat image(height, width, bits[cam] == 8 ? CV_8UC1 : CV_16UC1,
                          const_cast<uint8_t*>(pixels.data()), stride[cam]);
      ASSERT_TRUE(cv::imwrite(absl::StrCat(png_dir, "/", t, ".png"), image));
    }
  }
  nlohmann::json outputs;
  ASSERT_TRUE((*sink)->Close(&outputs).ok());
  EXPECT_EQ(outputs["rosbag"]["topics"]["/cam0/image_raw"]["messages"], 6);
  EXPECT_EQ(outputs["rosbag"]["topics"]["/cam1/image_raw"]["messages"], 6);
  WriteTextFile(dir + "/summary.json", nlohmann::json({{"outputs", outputs}}).dump());
  const ToolResult r =
      CheckBag(absl::StrCat("--bag=", dir, "/dataset.bag --summary=", dir,
                            "/summary.json --compression=lz4 --png_dir=", dir, "/png"));
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("12 images equal to their PNGs"));
}

// What a sink is opened with for a one-camera rig (the default camera), writing into `dir`.
OutputContext OneCameraContext(const std::string& dir, const CameraRigParams* rig) {
  OutputContext context;
  context.dir = dir;
  context.cameras = rig;
  context.calibration_true = {{"cameras", {WriteParams(rig->cameras[0])}}};
  return context;
}

TEST(RosbagTest, ImageOfTheWrongSizeFailsTheClose) {
  const CameraRigParams rig;
  const OutputContext context = OneCameraContext(MakeTempDir(TestName()), &rig);
  auto sink = Registry<OutputSink>::Get().Create({{"type", "rosbag"}}, "outputs[0]");
  ASSERT_TRUE(sink.ok()) << sink.status();
  ASSERT_TRUE((*sink)->Open(context).ok());
  const std::vector<uint8_t> pixels(100 * 100);
  (*sink)->OnImage({0, 1000, 100, 100, 8, pixels.data(), 100});
  nlohmann::json outputs;
  const absl::Status closed = (*sink)->Close(&outputs);
  EXPECT_FALSE(closed.ok());
  EXPECT_THAT(std::string(closed.message()), HasSubstr("100x100"));
}

// A float32 channel holds ids exactly below 2^24: an id_offset past that is refused when the bag
// is opened, before the run; an id past it met during the run names what to change, and the bag
// by its name, not by the staging folder's path.
TEST(RosbagTest, FeatureIdsPastAFloatChannelAreRefusedWithWhatToChange) {
  CameraRigParams rig;
  const OutputContext context = OneCameraContext(MakeTempDir(TestName()), &rig);
  rig.id_offset = uint64_t{1} << 24;
  auto early = Registry<OutputSink>::Get().Create({{"type", "rosbag"}}, "outputs[0]");
  ASSERT_TRUE(early.ok()) << early.status();
  const absl::Status opened = (*early)->Open(context);
  EXPECT_EQ(opened.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(opened.message()),
              HasSubstr("cameras.id_offset: 16777216 leaves no feature id below 2^24"));
  // Without features in the bag the offset does not matter.
  auto no_features = Registry<OutputSink>::Get().Create(
      {{"type", "rosbag"}, {"features_topic", ""}, {"filename", "b.bag"}}, "outputs[0]");
  ASSERT_TRUE(no_features.ok()) << no_features.status();
  EXPECT_TRUE((*no_features)->Open(context).ok());

  rig.id_offset = 0;
  auto late =
      Registry<OutputSink>::Get().Create({{"type", "rosbag"}, {"filename", "c.bag"}}, "outputs[0]");
  ASSERT_TRUE(late.ok()) << late.status();
  ASSERT_TRUE((*late)->Open(context).ok());
  std::vector<CameraObservation> observations(1);
  observations[0].feature_id = (uint64_t{1} << 24) + 5;
  (*late)->OnFrame({0, 1000000000, 1000000000, &observations});
  nlohmann::json outputs;
  const absl::Status closed = (*late)->Close(&outputs);
  EXPECT_FALSE(closed.ok());
  EXPECT_THAT(std::string(closed.message()),
              HasSubstr("rosbag output c.bag: feature id 16777221 is not exact in a float32 "
                        "channel (ids must stay below 2^24 = 16777216): lower cameras.id_offset"));
}

// A stamp before 0 (a trajectory with negative times, or a camera offset reaching before the
// first IMU time) is refused when the bag is opened: it failed the bag only mid-run.
// (The simulator finds the run's stamps from the frame clocks: e2e_limits_test.)
TEST(RosbagTest, StampsOutsideRosTimeAreRefusedBeforeTheRun) {
  CameraRigParams rig;
  OutputContext context = OneCameraContext(MakeTempDir(TestName()), &rig);
  context.simulated = {1000000000, 5000000000};
  context.stamps = {500000000, 5000000000};
  auto inside = Registry<OutputSink>::Get().Create({{"type", "rosbag"}}, "outputs[0]");
  ASSERT_TRUE(inside.ok());
  EXPECT_TRUE((*inside)->Open(context).ok());
  context.stamps = {-1000000000, 5000000000};  // the first frame stamped at -1 s
  auto shifted =
      Registry<OutputSink>::Get().Create({{"type", "rosbag"}, {"filename", "b.bag"}}, "outputs[0]");
  ASSERT_TRUE(shifted.ok());
  const absl::Status opened = (*shifted)->Open(context);
  EXPECT_EQ(opened.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(opened.message()),
              HasSubstr("the run's stamps span -1.000000000 to 5.000000000 s"));
  context.simulated = context.stamps = {-3000000000, 5000000000};  // a trajectory's negative times
  auto negative =
      Registry<OutputSink>::Get().Create({{"type", "rosbag"}, {"filename", "c.bag"}}, "outputs[0]");
  ASSERT_TRUE(negative.ok());
  EXPECT_EQ((*negative)->Open(context).code(), absl::StatusCode::kInvalidArgument);
}

TEST(RosbagTest, BadTopicsAreAllReportedWithTheirPaths) {
  auto sink = Registry<OutputSink>::Get().Create({{"type", "rosbag"},
                                                  {"imu_topic", "imu0"},
                                                  {"image_topic", "/cam/image_raw"},
                                                  {"features_topic", "/features"},
                                                  {"pose_topic", "/groundtruth/odometry"},
                                                  {"filename", "a/b.bag"}},
                                                 "outputs[1]");
  ASSERT_FALSE(sink.ok());
  const std::string message(sink.status().message());
  EXPECT_THAT(message, HasSubstr("outputs[1].imu_topic"));
  EXPECT_THAT(message, HasSubstr("outputs[1].image_topic"));
  EXPECT_THAT(message, HasSubstr("outputs[1].filename"));
  EXPECT_THAT(
      message,
      HasSubstr("outputs[1].odometry_topic: \"/groundtruth/odometry\" is also pose_topic's topic"));
  EXPECT_THAT(message, HasSubstr("outputs[1].features_topic"));  // per camera, but no {i}
}

TEST(RosbagTest, UnknownCompressionIsRejected) {
  auto sink =
      Registry<OutputSink>::Get().Create({{"type", "rosbag"}, {"compression", "zstd"}}, "out");
  ASSERT_FALSE(sink.ok());
  EXPECT_THAT(std::string(sink.status().message()),
              HasSubstr("out.compression: \"zstd\" is not one of: none, lz4, bz2"));
}

// ---- failures through the simulate tool: the earlier output folder survives ----

class RosbagFailureTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = MakeTempDir(TestName());
    out_ = dir_ + "/out";
    ASSERT_EQ(Simulate(Scene(R"([{"type": "euroc"}, {"type": "rosbag"}])"), "").exit_code, 0);
    before_ = ReadFolder(out_);
    ASSERT_TRUE(before_.count("dataset.bag"));
    listing_ = Listing(dir_);
  }

  std::string Scene(const std::string& outputs) {
    static int n = 0;
    const std::string path = absl::StrCat(dir_, "/scene", n++, ".json");
    WriteTextFile(
        path,
        absl::StrCat(
            R"({"trajectory": {"type": "bspline_se3", "file": ")",
            std::filesystem::absolute("trajectory/testdata/tum_corridor1_t0ns_qnorm.txt").string(),
            R"("}, "imu": {"rate_hz": 400}, "cameras": {},
                                     "duration_s": 6.0, "outputs": )",
            outputs, "}"));
    return path;
  }
  ToolResult Simulate(const std::string& scene, const std::string& shell_prefix) {
    return RunTool(absl::StrCat(shell_prefix, "tools/simulate --config=", scene, " --out=", out_));
  }
  void ExpectEarlierOutputIntact() {
    const auto after = ReadFolder(out_);
    ASSERT_EQ(after.size(), before_.size());
    for (const auto& [path, bytes] : before_) {
      auto it = after.find(path);
      ASSERT_NE(it, after.end()) << path << " was removed";
      EXPECT_TRUE(bytes == it->second) << path << " was changed";
    }
    for (const std::string& name : Listing(dir_)) {
      EXPECT_TRUE(listing_.count(name) || name.rfind("scene", 0) == 0)
          << name << " left beside the output folder";
    }
  }

  std::string dir_, out_;
  std::map<std::string, std::string> before_;
  std::set<std::string> listing_;
};

TEST_F(RosbagFailureTest, BagThatCannotBeCreatedFailsTheRun) {
  // "mav0" is the EuRoC sink's folder, opened first: the bag cannot be created there.
  const ToolResult r =
      Simulate(Scene(R"([{"type": "euroc"}, {"type": "rosbag", "filename": "mav0"}])"), "");
  EXPECT_NE(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("mav0: cannot open"));
  ExpectEarlierOutputIntact();
}

TEST_F(RosbagFailureTest, DiskFullMidRunFailsTheRun) {
  // A file-size limit makes write() fail with EFBIG once the bag passes 1 MB (the test shell
  // counts 512-byte blocks), as a full disk fails it with ENOSPC; SIGXFSZ is ignored so the
  // write returns the error. The bag of this scene is about 3 MB.
  const ToolResult r = Simulate(Scene(R"([{"type": "rosbag", "compression": "none"}])"),
                                "trap '' XFSZ; ulimit -f 2048; ");
  EXPECT_NE(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("dataset.bag"));
  EXPECT_THAT(r.output, HasSubstr("writing"));
  std::printf("%s", r.output.c_str());
  ExpectEarlierOutputIntact();
}

}  // namespace
}  // namespace visim::e2e
