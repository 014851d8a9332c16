#include "plugins/params.h"

#include <cstdint>
#include <limits>

#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace visim {
namespace {

using ::testing::HasSubstr;

struct LensParams {
  double fx = 400.0;
  int width = 640;
  std::string model = "radtan";
  bool enabled = true;
  std::vector<double> distortion = {0.0, 0.0, 0.0, 0.0};
  std::optional<double> timeoffset;
  template <typename V>
  void Fields(V& v) {
    v("fx", fx, Field().Positive());
    v("width", width, Field().Min(1).Max(100000));
    v("model", model, Field().OneOf({"radtan", "equidistant"}));
    v("enabled", enabled);
    v("distortion", distortion, Field().SizeRange(4, 5));
    v("timeoffset", timeoffset);
  }
};

struct CameraParams {
  std::string name;
  LensParams model;
  Eigen::Matrix4d T_IC = Eigen::Matrix4d::Identity();
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();
  template <typename V>
  void Fields(V& v) {
    v("name", name, Field().Required());
    v("model", model);
    v("T_IC", T_IC);
    v("offset", offset);
  }
  void Validate(const std::string& path, ConfigErrors* errors) const {
    if (name == "forbidden") errors->Add(JoinPath(path, "name"), "name is reserved");
  }
};

struct RigParams {
  std::vector<CameraParams> cameras;
  double rate_hz = 10.0;
  template <typename V>
  void Fields(V& v) {
    v("cameras", cameras);
    v("rate_hz", rate_hz, Field().Positive());
  }
};

std::string ErrorOf(const nlohmann::json& j) {
  auto p = ReadParams<RigParams>(j, "", "scene.json");
  return p.ok() ? std::string("ok") : std::string(p.status().message());
}

// For errors of code that does not know where its config is (a plugin's Create, an output's
// Close).
TEST(ConfigErrorsTest, WithPathPrefixNamesThePathOnce) {
  const absl::Status disk = absl::DataLossError("disk on fire");
  EXPECT_EQ(WithPathPrefix("outputs[1]", disk, "rosbag"),
            absl::DataLossError("outputs[1] (rosbag): disk on fire"));
  EXPECT_EQ(WithPathPrefix("outputs[1]", disk), absl::DataLossError("outputs[1]: disk on fire"));
  EXPECT_EQ(WithPathPrefix("", disk), disk);
  EXPECT_EQ(WithPathPrefix("outputs[1]", absl::OkStatus()), absl::OkStatus());
  const absl::Status named = absl::InvalidArgumentError("outputs[1].topic: empty");
  EXPECT_EQ(WithPathPrefix("outputs[1]", named, "rosbag"), named);
}

TEST(ParamsTest, ReadsValuesAndKeepsDefaults) {
  auto p = ReadParams<RigParams>(
      {{"cameras", {{{"name", "cam0"}, {"model", {{"fx", 300.5}, {"width", 752.0}}}}}}});
  ASSERT_TRUE(p.ok()) << p.status();
  ASSERT_EQ(p->cameras.size(), 1u);
  EXPECT_EQ(p->cameras[0].model.fx, 300.5);
  EXPECT_EQ(p->cameras[0].model.width, 752);
  EXPECT_EQ(p->cameras[0].model.model, "radtan");
  EXPECT_EQ(p->rate_hz, 10.0);
  EXPECT_FALSE(p->cameras[0].model.timeoffset.has_value());
}

TEST(ParamsTest, UnknownKeyNamesPathAndKnownKeys) {
  const std::string e = ErrorOf({{"cameras", {{{"name", "a"}, {"model", {{"fxx", 1.0}}}}}}});
  EXPECT_THAT(e, HasSubstr("cameras[0].model.fxx: unknown key"));
  EXPECT_THAT(e, HasSubstr("known keys: distortion, enabled, fx"));
}

TEST(ParamsTest, WrongTypeNamesPath) {
  EXPECT_THAT(ErrorOf({{"rate_hz", "fast"}}),
              HasSubstr("rate_hz: expected a number, got a string"));
  EXPECT_THAT(ErrorOf({{"cameras", {{{"name", "a"}, {"model", {{"enabled", 1}}}}}}}),
              HasSubstr("cameras[0].model.enabled: expected a boolean"));
  EXPECT_THAT(ErrorOf({{"cameras", {{{"name", "a"}, {"model", {{"width", 10.5}}}}}}}),
              HasSubstr("cameras[0].model.width: expected an integer, got 10.5"));
  EXPECT_THAT(ErrorOf({{"cameras", 3}}), HasSubstr("cameras: expected an array"));
}

TEST(ParamsTest, OutOfRangeNamesPath) {
  EXPECT_THAT(ErrorOf({{"rate_hz", 0.0}}), HasSubstr("rate_hz: 0 is out of range: must be > 0"));
  EXPECT_THAT(ErrorOf({{"cameras", {{{"name", "a"}, {"model", {{"width", 0}}}}}}}),
              HasSubstr("cameras[0].model.width: 0 is out of range: must be >= 1"));
}

struct IntegerParams {
  uint64_t u64 = 0;
  int64_t i64 = 0;
  int32_t i32 = 0;
  template <typename V>
  void Fields(V& v) {
    v("u64", u64);
    v("i64", i64);
    v("i32", i32);
  }
};

// Each integer type takes exactly its range, from JSON integers and from integral floats: as a
// double, 2^64 - 1 rounds to 2^64, and a check against it let 2^64 through to wrap to 0.
TEST(ParamsTest, IntegersTakeExactlyTheirTypesRange) {
  const auto read = [](const std::string& text) {
    return ReadParams<IntegerParams>(nlohmann::json::parse(text), "", "s.json");
  };
  auto max =
      read(R"({"u64": 18446744073709551615, "i64": 9223372036854775807, "i32": -2147483648})");
  ASSERT_TRUE(max.ok()) << max.status();
  EXPECT_EQ(max->u64, std::numeric_limits<uint64_t>::max());
  EXPECT_EQ(max->i64, std::numeric_limits<int64_t>::max());
  EXPECT_EQ(max->i32, std::numeric_limits<int32_t>::lowest());
  for (const char* text :
       {R"({"u64": 18446744073709551616})", R"({"u64": 1.8446744073709552e19})", R"({"u64": -1})",
        R"({"i64": 9223372036854775808})", R"({"i64": 9.223372036854775808e18})",
        R"({"i32": 2147483648})", R"({"i32": -2147483649.0})"}) {
    auto refused = read(text);
    ASSERT_FALSE(refused.ok()) << text;
    EXPECT_THAT(refused.status().message(), HasSubstr("does not fit")) << text;
  }
  // In digits, as typed: not as the double it arrived as (1.8446744073709552e+19).
  EXPECT_THAT(read(R"({"u64": 18446744073709551616})").status().message(),
              HasSubstr("integer 18446744073709551616 does not fit"));
  auto as_float = read(R"({"u64": 1.8446744073709550e19, "i64": -9.223372036854775808e18})");
  ASSERT_TRUE(as_float.ok()) << as_float.status();
  EXPECT_EQ(as_float->u64, 18446744073709549568u);  // the double below 2^64
  EXPECT_EQ(as_float->i64, std::numeric_limits<int64_t>::lowest());
}

TEST(ParamsTest, ChoicesAndSizesAreChecked) {
  EXPECT_THAT(ErrorOf({{"cameras", {{{"name", "a"}, {"model", {{"model", "fisheye"}}}}}}}),
              HasSubstr("\"fisheye\" is not one of: radtan, equidistant"));
  EXPECT_THAT(ErrorOf({{"cameras", {{{"name", "a"}, {"model", {{"distortion", {1.0, 2.0}}}}}}}}),
              HasSubstr("cameras[0].model.distortion: expected at least 4 elements, got 2"));
  EXPECT_THAT(
      ErrorOf({{"cameras", {{{"name", "a"}, {"model", {{"distortion", {1.0, 2.0, "x", 4.0}}}}}}}}),
      HasSubstr("cameras[0].model.distortion[2]: expected a number"));
}

TEST(ParamsTest, MissingRequiredValueNamesPath) {
  EXPECT_THAT(ErrorOf({{"cameras", {{{"model", {{"fx", 1.0}}}}}}}),
              HasSubstr("cameras[0].name: required value is missing"));
}

TEST(ParamsTest, MatrixShapeIsChecked) {
  EXPECT_THAT(
      ErrorOf({{"cameras", {{{"name", "a"}, {"T_IC", {{1, 0, 0, 0}}}}}}}),
      HasSubstr("cameras[0].T_IC: expected a 4x4 matrix as an array of 4 rows, got 1 rows"));
  EXPECT_THAT(ErrorOf({{"cameras", {{{"name", "a"}, {"offset", {1, 2}}}}}}),
              HasSubstr("cameras[0].offset: expected 3 elements, got 2"));
}

TEST(ParamsTest, AllErrorsOfAFileAreReportedTogether) {
  const std::string e = ErrorOf({{"rate_hz", -1.0},
                                 {"bogus", true},
                                 {"cameras", {{{"model", {{"fx", "a"}}}}, {{"name", "b"}}}}});
  EXPECT_THAT(e, HasSubstr("scene.json: 4 errors"));
  EXPECT_THAT(e, HasSubstr("rate_hz:"));
  EXPECT_THAT(e, HasSubstr("bogus: unknown key"));
  EXPECT_THAT(e, HasSubstr("cameras[0].name: required"));
  EXPECT_THAT(e, HasSubstr("cameras[0].model.fx: expected a number"));
}

TEST(ParamsTest, CrossFieldValidationRunsAfterFieldsAreClean) {
  EXPECT_THAT(ErrorOf({{"cameras", {{{"name", "forbidden"}}}}}),
              HasSubstr("cameras[0].name: name is reserved"));
}

TEST(ParamsTest, ResolvedConfigRoundTrips) {
  auto p =
      ReadParams<RigParams>({{"cameras", {{{"name", "cam0"}, {"model", {{"timeoffset", 0.5}}}}}}});
  ASSERT_TRUE(p.ok());
  const nlohmann::json resolved = WriteParams(*p);
  EXPECT_EQ(resolved["rate_hz"], 10.0);
  EXPECT_EQ(resolved["cameras"][0]["model"]["model"], "radtan");
  EXPECT_EQ(resolved["cameras"][0]["model"]["timeoffset"], 0.5);
  EXPECT_EQ(resolved["cameras"][0]["T_IC"][3][3], 1.0);
  auto again = ReadParams<RigParams>(resolved);
  ASSERT_TRUE(again.ok()) << again.status();
  EXPECT_EQ(WriteParams(*again), resolved);
}

TEST(ParamsTest, RootMustBeAnObject) {
  EXPECT_THAT(ErrorOf(nlohmann::json::array()), HasSubstr("(root): expected an object"));
}

}  // namespace
}  // namespace visim
