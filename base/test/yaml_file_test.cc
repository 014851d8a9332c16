#include "base/yaml_file.h"

#include <string>

#include "absl/strings/str_cat.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace visim {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;

YamlNode Parse(const std::string& text) {
  absl::StatusOr<YamlNode> root = ParseYaml(text, "x.yaml");
  EXPECT_TRUE(root.ok()) << root.status();
  return root.ok() ? *std::move(root) : YamlNode();
}

std::string ErrorOf(const std::string& text) {
  absl::StatusOr<YamlNode> root = ParseYaml(text, "x.yaml");
  EXPECT_FALSE(root.ok()) << text;
  if (root.ok()) return "";
  EXPECT_EQ(root.status().code(), absl::StatusCode::kInvalidArgument) << text;
  return std::string(root.status().message());
}

TEST(YamlFileTest, ReadsMappingsSequencesAndScalarsWithTheirLines) {
  const YamlNode root = Parse(
      "# a comment\n"
      "cam0:\n"
      "  intrinsics: [458.654, 457.296, 367.215, 248.375]  # fx fy cx cy\n"
      "  T_imu_cam:\n"
      "    - [1, 0]\n"
      "    - [0, 1]\n"
      "  model: \"radtan\" # a comment after a quoted string\n"
      "  name: plain text # and after a plain one\n");
  ASSERT_TRUE(root.is_mapping());
  EXPECT_THAT(root.keys(), ElementsAre("cam0"));
  const YamlNode& cam = root["cam0"];
  ASSERT_TRUE(cam.is_mapping());
  EXPECT_EQ(cam.line(), 3);
  EXPECT_EQ(cam.key_line(), 2);
  EXPECT_EQ(root.key_line(), 0);
  EXPECT_EQ(cam["T_imu_cam"].key_line(), 4);
  EXPECT_EQ(cam["T_imu_cam"].items()[0].key_line(), 0);
  EXPECT_THAT(cam.keys(), ElementsAre("intrinsics", "T_imu_cam", "model", "name"));
  ASSERT_EQ(cam["intrinsics"].items().size(), 4u);
  double fx = 0;
  ASSERT_TRUE(cam["intrinsics"].items()[0].number(&fx));
  EXPECT_EQ(fx, 458.654);
  EXPECT_EQ(cam["T_imu_cam"].items()[1].line(), 6);
  EXPECT_EQ(cam["model"].text(), "radtan");
  EXPECT_TRUE(cam["model"].string_only());
  EXPECT_EQ(cam["name"].text(), "plain text");
  EXPECT_FALSE(cam["name"].string_only());
}

TEST(YamlFileTest, LookupsOnTheWrongKindGiveAMissingNode) {
  const YamlNode root = Parse("a: 1\nb: [1, 2]\n");
  EXPECT_TRUE(root["absent"].missing());
  EXPECT_TRUE(root["a"]["x"].missing());
  EXPECT_TRUE(root["b"]["x"].missing());
  EXPECT_TRUE(root["a"]["x"]["y"].null());
  EXPECT_TRUE(root["b"].items()[0].items().empty());
  EXPECT_EQ(root["absent"].line(), 0);
}

TEST(YamlFileTest, NumbersIntegersAndNulls) {
  const YamlNode root = Parse(
      "a: 400\nb: -1.5e-3\nc: +2\nd: .5\ne: \"7\"\nf: 1e400\ng: .inf\nh: nan\ni: 0x10\nj: 1_000\n"
      "k:\nl: ~\nm: null\nn: \"\"\no: 2.0\np: 3000000000\nq: 1.\nr: +-1\ns: ++1\nt: -e\nu: 1-2\n"
      "v: 010\nw: -07\nx: 0\ny: !!str 9.81\nz: !!float 2.5\naa: !!int 3\nab: !!opencv-matrix 1\n");
  double d = 0;
  int i = 0;
  EXPECT_TRUE(root["a"].number(&d));
  EXPECT_EQ(d, 400);
  EXPECT_TRUE(root["a"].integer(&i));
  EXPECT_EQ(i, 400);
  EXPECT_TRUE(root["b"].number(&d));
  EXPECT_EQ(d, -1.5e-3);
  EXPECT_TRUE(root["c"].integer(&i));
  EXPECT_EQ(i, 2);
  EXPECT_TRUE(root["d"].number(&d));
  EXPECT_EQ(d, 0.5);
  EXPECT_TRUE(root["q"].number(&d));
  EXPECT_EQ(d, 1.0);
  // Quoted text is a string; out of range, non-finite, hex and underscores are not numbers.
  for (const char* key : {"e", "f", "g", "h", "i", "j", "k", "n", "r", "s", "t", "u"}) {
    EXPECT_FALSE(root[key].number(&d)) << key;
    EXPECT_FALSE(root[key].integer(&i)) << key;
  }
  // Leading zeros are octal to YAML 1.1 readers and decimal to others: not a whole number here.
  EXPECT_FALSE(root["v"].integer(&i));
  EXPECT_FALSE(root["w"].integer(&i));
  EXPECT_TRUE(root["x"].integer(&i));
  EXPECT_EQ(i, 0);
  // A tag other than a number's makes a string.
  EXPECT_FALSE(root["y"].number(&d));
  EXPECT_TRUE(root["y"].string_only());
  EXPECT_FALSE(root["ab"].number(&d));
  EXPECT_TRUE(root["z"].number(&d));
  EXPECT_EQ(d, 2.5);
  EXPECT_TRUE(root["aa"].integer(&i));
  EXPECT_EQ(i, 3);
  EXPECT_FALSE(root["o"].integer(&i));
  EXPECT_FALSE(root["p"].integer(&i));
  for (const char* key : {"k", "l", "m", "absent"}) EXPECT_TRUE(root[key].null()) << key;
  for (const char* key : {"a", "e", "n"}) EXPECT_FALSE(root[key].null()) << key;
}

TEST(YamlFileTest, SyntaxErrorNamesFileLineAndColumn) {
  EXPECT_THAT(ErrorOf("a: 1\nb: [1, 2\n"), HasSubstr("x.yaml:3:1: not valid YAML: "));
  // OpenCV's "%YAML:1.0" line is not a YAML directive.
  EXPECT_THAT(ErrorOf("%YAML:1.0\na: 1\n"), HasSubstr("x.yaml:1:"));
}

TEST(YamlFileTest, DuplicateKeyNamesBothLines) {
  EXPECT_THAT(ErrorOf("cam0:\n  a: 1\ncam1:\n  a: 2\ncam0:\n  a: 3\n"),
              HasSubstr("x.yaml:5: cam0 is given twice (first at line 1)"));
  // The same key in two different mappings is fine.
  EXPECT_TRUE(Parse("cam0:\n  a: 1\ncam1:\n  a: 2\n")["cam1"]["a"].is_scalar());
}

TEST(YamlFileTest, RefusesAliasesComplexKeysAndASecondDocument) {
  EXPECT_THAT(ErrorOf("a: &x 1\nb: *x\n"), HasSubstr("x.yaml:2: aliases"));
  EXPECT_THAT(ErrorOf("? [1, 2]\n: 3\n"), HasSubstr("x.yaml:1: a mapping's key must be"));
  EXPECT_THAT(ErrorOf("a: 1\n---\nb: 2\n"), HasSubstr("x.yaml:2: a second YAML document"));
}

TEST(YamlFileTest, NestingIsBoundedAtTheLimit) {
  const auto nested = [](int depth) { return std::string(depth, '[') + std::string(depth, ']'); };
  EXPECT_TRUE(Parse(nested(kMaxYamlDepth)).is_sequence());
  EXPECT_THAT(ErrorOf(nested(kMaxYamlDepth + 1)),
              HasSubstr(absl::StrCat("nested deeper than ", kMaxYamlDepth, " levels")));
  // Far deeper input is refused as quickly, without building the tree.
  EXPECT_THAT(ErrorOf(nested(100000)), HasSubstr("nested deeper than"));
}

TEST(YamlFileTest, EmptyOrCommentOnlyTextHasAMissingRoot) {
  EXPECT_TRUE(Parse("").missing());
  EXPECT_TRUE(Parse("# nothing\n\n").missing());
}

TEST(YamlFileTest, InvalidUtf8IsAnErrorWithItsLine) {
  EXPECT_THAT(ErrorOf("a: 1\nb: \xff\xfe\n"), HasSubstr("x.yaml:2: not valid YAML"));
  // Lines end in "\r\n" or a lone "\r" too.
  EXPECT_THAT(ErrorOf("a: 1\r\nb: 2\r\nc: \xff\n"), HasSubstr("x.yaml:3: not valid YAML"));
  EXPECT_THAT(ErrorOf("a: 1\rb: 2\rc: \xff\r"), HasSubstr("x.yaml:3: not valid YAML"));
}

// The inputs that made OpenCV 4.6's FileStorage loop forever (found by the fuzz target) are
// ordinary errors for libyaml.
TEST(YamlFileTest, InputsThatHungOpenCvAreErrors) {
  EXPECT_THAT(ErrorOf("  - 1\nTa:\n  - 1\n"), HasSubstr("x.yaml:2:"));
  EXPECT_THAT(ErrorOf("    - [ 0.0 ]\n----Y%M\n"), HasSubstr("x.yaml:2:"));
}

}  // namespace
}  // namespace visim
