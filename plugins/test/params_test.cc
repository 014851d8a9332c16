#include "plugins/params.h"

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
