#include "features/map_file.h"

#include <cstdlib>
#include <fstream>
#include <string>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "plugins/registry.h"

namespace visim {
namespace {

using ::testing::HasSubstr;

std::string WriteFile(const std::string& name, const std::string& text) {
  const char* dir = std::getenv("TEST_TMPDIR");
  const std::string path = std::string(dir ? dir : "/tmp") + "/" + name;
  std::ofstream(path) << text;
  return path;
}

TEST(MapFile, ReadsPointsWithoutIdsInFileOrder) {
  const std::string path =
      WriteFile("plain.txt", "# a map\n1 2 3\n\n4.5,5,6  # comment\n-1e-3\t0 2\n");
  auto map = ReadMapFile(path);
  ASSERT_TRUE(map.ok()) << map.status();
  ASSERT_EQ(map->size(), 3u);
  EXPECT_EQ(map->position(1), Eigen::Vector3d(4.5, 5, 6));
  EXPECT_EQ(map->id(2), 2u);
}

TEST(MapFile, ReadsIdsFromTheFourthColumn) {
  auto map = ReadMapFile(WriteFile("ids.txt", "1 2 3 100\n4 5 6 7\n"));
  ASSERT_TRUE(map.ok()) << map.status();
  EXPECT_EQ(map->id(0), 100u);
  EXPECT_EQ(map->IndexOf(7), 1);
  EXPECT_EQ(map->max_id(), 100u);
}

void ExpectError(const std::string& name, const std::string& text, const std::string& where,
                 const std::string& what) {
  const std::string path = WriteFile(name, text);
  auto map = ReadMapFile(path);
  ASSERT_FALSE(map.ok());
  EXPECT_THAT(map.status().message(), HasSubstr(path + ":" + where));
  EXPECT_THAT(map.status().message(), HasSubstr(what));
}

TEST(MapFile, ErrorsNameFileAndLine) {
  ExpectError("cols.txt", "1 2 3\n1 2\n", "2", "columns");
  ExpectError("nan.txt", "1 2 3\n\n1 nan 3\n", "3", "not a finite number");
  ExpectError("word.txt", "1 2 x\n", "1", "not a finite number");
  ExpectError("dup.txt", "1 2 3 5\n1 2 3 5\n", "2", "used twice");
  ExpectError("negid.txt", "1 2 3 -5\n", "1", "non-negative integer");
  ExpectError("mix.txt", "1 2 3 5\n1 2 3\n", "2", "no id");
}

TEST(MapFile, IdAboveInt64IsAnErrorNamingFileAndLine) {
  const std::string path =
      WriteFile("huge_ids.txt", "1 2 3 9223372036854775807\n1 2 4 9223372036854775808\n");
  auto map = ReadMapFile(path);
  ASSERT_FALSE(map.ok());
  EXPECT_THAT(map.status().message(),
              HasSubstr(path + ":2: map point id 9223372036854775808 is above"));
}

TEST(MapFile, EmptyOrMissingFileIsAnError) {
  EXPECT_FALSE(ReadMapFile(WriteFile("empty.txt", "# nothing\n")).ok());
  EXPECT_EQ(ReadMapFile("no/such/file.txt").status().code(), absl::StatusCode::kNotFound);
}

TEST(MapFile, IsTheFromFileGenerator) {
  const std::string path = WriteFile("gen.txt", "0 0 1\n0 0 2\n");
  auto generator = Registry<FeatureMapGenerator>::Get().Create(
      {{"type", "from_file"}, {"path", path}, {"cell_size", 0.5}});
  ASSERT_TRUE(generator.ok()) << generator.status();
  auto map = (*generator)->Generate(MapGenerationContext{});
  ASSERT_TRUE(map.ok()) << map.status();
  EXPECT_EQ(map->size(), 2u);
  EXPECT_EQ(map->cell_size(), 0.5);
}

}  // namespace
}  // namespace visim
