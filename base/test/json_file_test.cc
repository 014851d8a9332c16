#include "base/json_file.h"

#include <cstdio>
#include <fstream>

#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace visim {
namespace {

using ::testing::HasSubstr;

TEST(JsonFileTest, ParsesWithComments) {
  auto j = ParseJson("{\n  // a comment\n  \"a\": 1\n}", "x.json");
  ASSERT_TRUE(j.ok()) << j.status();
  EXPECT_EQ((*j)["a"], 1);
}

TEST(JsonFileTest, SyntaxErrorNamesFileLineAndColumn) {
  auto j = ParseJson("{\n  \"a\": 1,\n  \"b\" 2\n}", "scene.json");
  ASSERT_FALSE(j.ok());
  EXPECT_EQ(j.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(j.status().message(), HasSubstr("scene.json:3:7: malformed JSON"));
}

TEST(JsonFileTest, MissingFileIsNotFound) {
  auto j = ReadJsonFile("/nonexistent/dir/scene.json");
  ASSERT_FALSE(j.ok());
  EXPECT_EQ(j.status().code(), absl::StatusCode::kNotFound);
  EXPECT_THAT(j.status().message(), HasSubstr("/nonexistent/dir/scene.json"));
}

TEST(JsonFileTest, ReadsFile) {
  const std::string path = ::testing::TempDir() + "/ok.json";
  std::ofstream(path) << "{\"k\": [1, 2]}";
  auto j = ReadJsonFile(path);
  ASSERT_TRUE(j.ok()) << j.status();
  EXPECT_EQ((*j)["k"][1], 2);
}

}  // namespace
}  // namespace visim
