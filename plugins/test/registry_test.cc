#include "plugins/registry.h"

#include <cstdio>
#include <memory>
#include <stdexcept>
#include <string>

#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace visim {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

// A category that exists only in this test.
class Shape {
 public:
  static constexpr char kCategory[] = "test_shape";
  static constexpr char kCategoryDescription[] = "shapes used by the registry test";
  virtual ~Shape() = default;
  virtual double Area() const = 0;
};

struct SquareParams {
  double side = 1.0;
  template <typename V>
  void Fields(V& v) {
    v("side", side, Field().Positive());
  }
};

class Square : public Shape {
 public:
  using Params = SquareParams;
  explicit Square(double side) : side_(side) {}
  static absl::StatusOr<std::unique_ptr<Square>> Create(const Params& p) {
    return std::make_unique<Square>(p.side);
  }
  double Area() const override { return side_ * side_; }

 private:
  double side_;
};

struct CircleParams {
  double radius = 2.0;
  template <typename V>
  void Fields(V& v) {
    v("radius", radius, Field().Required().Positive());
  }
};

class Circle : public Shape {
 public:
  using Params = CircleParams;
  explicit Circle(double r) : r_(r) {}
  static absl::StatusOr<std::unique_ptr<Circle>> Create(const Params& p) {
    return std::make_unique<Circle>(p.radius);
  }
  double Area() const override { return 3.0 * r_ * r_; }

 private:
  double r_;
};

// A shape read from a file, its input path in a nested params struct.
struct OutlineSourceParams {
  std::string file;
  std::string texture;  // optional
  template <typename V>
  void Fields(V& v) {
    v("file", file, Field().Required().InputPath());
    v("texture", texture, Field().InputPath());
  }
};
struct TracedParams {
  OutlineSourceParams source;
  template <typename V>
  void Fields(V& v) {
    v("source", source);
  }
};

class Traced : public Shape {
 public:
  using Params = TracedParams;
  static absl::StatusOr<std::unique_ptr<Traced>> Create(const Params&) {
    return std::make_unique<Traced>();
  }
  double Area() const override { return 0.5; }
};

VISIM_REGISTER_PLUGIN(Shape, Square, "square", "a square");
VISIM_REGISTER_PLUGIN(Shape, Circle, "circle", "a circle with radius");
VISIM_REGISTER_PLUGIN(Shape, Traced, "traced", "a shape read from a file");

// A container of shapes, to check that nested plugin errors are collected with their paths.
struct DrawingParams {
  std::vector<PluginSpec<Shape>> shapes;
  template <typename V>
  void Fields(V& v) {
    v("shapes", shapes, Field().MinSize(1));
  }
};

TEST(RegistryTest, CreatesRegisteredPluginFromJson) {
  auto shape = Registry<Shape>::Get().Create({{"type", "square"}, {"side", 3.0}});
  ASSERT_TRUE(shape.ok()) << shape.status();
  EXPECT_DOUBLE_EQ((*shape)->Area(), 9.0);
}

TEST(RegistryTest, DefaultsFillMissingOptionalFields) {
  auto shape = Registry<Shape>::Get().Create({{"type", "square"}});
  ASSERT_TRUE(shape.ok()) << shape.status();
  EXPECT_DOUBLE_EQ((*shape)->Area(), 1.0);
}

TEST(RegistryTest, UnknownTypeIsNotFoundAndListsEveryName) {
  auto shape = Registry<Shape>::Get().Create({{"type", "hexagon"}}, "drawing.shape");
  ASSERT_FALSE(shape.ok());
  EXPECT_EQ(shape.status().code(), absl::StatusCode::kNotFound);
  EXPECT_THAT(shape.status().message(), HasSubstr("drawing.shape.type"));
  EXPECT_THAT(shape.status().message(), HasSubstr("hexagon"));
  EXPECT_THAT(shape.status().message(), HasSubstr("registered: circle, square, traced"));
}

TEST(RegistryTest, MissingTypeIsAnError) {
  auto shape = Registry<Shape>::Get().Create({{"side", 2.0}}, "s");
  ASSERT_FALSE(shape.ok());
  EXPECT_EQ(shape.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(shape.status().message(), HasSubstr("s.type"));
}

TEST(RegistryTest, DuplicateNameIsRejected) {
  Registry<Shape>::Entry entry;
  entry.name = "square";
  const absl::Status status = Registry<Shape>::Get().Register(entry);
  EXPECT_EQ(status.code(), absl::StatusCode::kAlreadyExists);
  EXPECT_THAT(status.message(), HasSubstr("square"));
}

// A category of plugins whose factories fail as `fault` says (a user's plugin's bugs).
class Widget {
 public:
  static constexpr char kCategory[] = "test_widget";
  static constexpr char kCategoryDescription[] = "widgets whose factories fail";
  virtual ~Widget() = default;
};

struct FaultyWidgetParams {
  std::string fault;
  template <typename V>
  void Fields(V& v) {
    v("fault", fault);
  }
};

class FaultyWidget : public Widget {
 public:
  using Params = FaultyWidgetParams;
  static absl::StatusOr<std::unique_ptr<FaultyWidget>> Create(const Params& p) {
    if (p.fault == "error") return absl::OutOfRangeError("amplitude too big");
    if (p.fault == "error_with_path") return absl::OutOfRangeError("drawing.w.amplitude: too big");
    if (p.fault == "throw") throw std::length_error("vector too long");
    if (p.fault == "throw_int") throw 7;
    if (p.fault == "null") return std::unique_ptr<FaultyWidget>();
    return std::make_unique<FaultyWidget>();
  }
};

VISIM_REGISTER_PLUGIN(Widget, FaultyWidget, "faulty", "fails as asked");

absl::Status CreateWidget(const std::string& fault, const std::string& path = "drawing.w") {
  return Registry<Widget>::Get().Create({{"type", "faulty"}, {"fault", fault}}, path).status();
}

TEST(RegistryTest, APluginsCreateErrorIsPrefixedWithItsPath) {
  EXPECT_TRUE(CreateWidget("").ok());
  EXPECT_EQ(CreateWidget("error"), absl::OutOfRangeError("drawing.w: amplitude too big"));
  // Already there, or no path to give: as the plugin said.
  EXPECT_EQ(CreateWidget("error_with_path"), absl::OutOfRangeError("drawing.w.amplitude: too big"));
  EXPECT_EQ(CreateWidget("error", ""), absl::OutOfRangeError("amplitude too big"));
}

TEST(RegistryTest, AFactoryThatThrowsOrReturnsNullIsAnInternalErrorNamingThePlugin) {
  EXPECT_EQ(CreateWidget("throw"),
            absl::InternalError(
                "drawing.w: test_widget \"faulty\" threw from its factory: vector too long"));
  EXPECT_EQ(CreateWidget("throw_int"),
            absl::InternalError("drawing.w: test_widget \"faulty\" threw from its factory (not "
                                "a std::exception)"));
  EXPECT_EQ(CreateWidget("null"),
            absl::InternalError("drawing.w: test_widget \"faulty\" was created as a null pointer"));
}

TEST(RegistryTest, NamesAreSorted) {
  EXPECT_THAT(Registry<Shape>::Get().Names(), ::testing::ElementsAre("circle", "square", "traced"));
}

TEST(RegistryTest, BadPluginConfigNamesPath) {
  auto shape = Registry<Shape>::Get().Create({{"type", "circle"}, {"radius", -1.0}}, "c");
  ASSERT_FALSE(shape.ok());
  EXPECT_EQ(shape.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(shape.status().message(), HasSubstr("c.radius"));
}

TEST(RegistryTest, AnUnreadableInputFileIsNamedByItsJsonPathWhenThePluginIsCreated) {
  const nlohmann::json missing = {{"type", "traced"},
                                  {"source", {{"file", "/nonexistent-visim-dir/outline.txt"}}}};
  // Reading and resolving a config does not need its files (an import checks what it writes).
  ConfigErrors read_errors;
  Registry<Shape>::Get().Resolve(missing, "drawing.shape", &read_errors);
  EXPECT_TRUE(read_errors.empty());

  auto shape = Registry<Shape>::Get().Create(missing, "drawing.shape");
  ASSERT_FALSE(shape.ok());
  EXPECT_EQ(shape.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(shape.status().message(),
              HasSubstr("drawing.shape.source.file: /nonexistent-visim-dir/outline.txt: "
                        "cannot open file"));

  const std::string folder = ::testing::TempDir();
  auto a_folder =
      Registry<Shape>::Get().Create({{"type", "traced"}, {"source", {{"file", folder}}}}, "s");
  ASSERT_FALSE(a_folder.ok());
  EXPECT_THAT(a_folder.status().message(), HasSubstr("s.source.file: "));
  EXPECT_THAT(a_folder.status().message(), HasSubstr("is a directory"));

  const std::string file = folder + "/outline.txt";
  std::FILE* f = std::fopen(file.c_str(), "w");
  ASSERT_NE(f, nullptr);
  std::fclose(f);
  auto readable =
      Registry<Shape>::Get().Create({{"type", "traced"}, {"source", {{"file", file}}}}, "s");
  EXPECT_TRUE(readable.ok()) << readable.status();

  // A required file given as "" names none (it was "s.source.file: : cannot open file" from the
  // plugin); an optional one may be "".
  auto empty = Registry<Shape>::Get().Create(
      {{"type", "traced"}, {"source", {{"file", ""}, {"texture", ""}}}}, "s");
  ASSERT_FALSE(empty.ok());
  EXPECT_THAT(empty.status().message(), HasSubstr("s.source.file: is empty: name a file"));
  EXPECT_THAT(empty.status().message(), Not(HasSubstr("texture")));
}

// Reading a config lists its input files at their JSON paths, nested plugins' too, resolved
// against the input folder: the files a run reads, which its output folder must not hold.
TEST(RegistryTest, ReadingAConfigListsItsInputFilesWithTheirPaths) {
  ConfigErrors errors;
  errors.set_input_folder("/data/scenes");
  DrawingParams drawing;
  ReadParamsInto(
      {{"shapes",
        {{{"type", "square"}},
         {{"type", "traced"}, {"source", {{"file", "a/outline.txt"}, {"texture", ""}}}},
         {{"type", "traced"}, {"source", {{"file", "/abs/b.txt"}, {"texture", "../t.png"}}}}}}},
      "", &drawing, &errors);
  ASSERT_TRUE(errors.empty());
  std::vector<std::pair<std::string, std::string>> inputs;
  for (const InputFileRef& input : errors.inputs()) inputs.emplace_back(input.given_as, input.file);
  EXPECT_THAT(inputs,
              ::testing::ElementsAre(
                  std::pair<std::string, std::string>{"shapes[1].source.file",
                                                      "/data/scenes/a/outline.txt"},
                  std::pair<std::string, std::string>{"shapes[2].source.file", "/abs/b.txt"},
                  std::pair<std::string, std::string>{"shapes[2].source.texture", "/data/t.png"}));
}

TEST(RegistryTest, NestedPluginErrorsAreAllCollectedWithPaths) {
  nlohmann::json drawing = {
      {"shapes",
       {{{"type", "square"}, {"side", "big"}}, {{"type", "circle"}}, {{"type", "blob"}}}}};
  auto params = ReadParams<DrawingParams>(drawing, "", "drawing.json");
  ASSERT_FALSE(params.ok());
  const std::string message(params.status().message());
  EXPECT_THAT(message, HasSubstr("drawing.json: 3 errors"));
  EXPECT_THAT(message, HasSubstr("shapes[0].side: expected a number"));
  EXPECT_THAT(message, HasSubstr("shapes[1].radius: required value is missing"));
  EXPECT_THAT(message, HasSubstr("shapes[2].type: unknown test_shape \"blob\""));
}

TEST(RegistryTest, ResolvedSpecShowsDefaults) {
  auto params = ReadParams<DrawingParams>({{"shapes", {{{"type", "square"}}}}});
  ASSERT_TRUE(params.ok()) << params.status();
  const nlohmann::json resolved = WriteParams(*params);
  EXPECT_EQ(resolved["shapes"][0]["side"], 1.0);
  EXPECT_EQ(resolved["shapes"][0]["type"], "square");
  auto shape = params->shapes[0].Create();
  ASSERT_TRUE(shape.ok());
}

TEST(RegistryTest, ABareTypeNameIsThatPluginWithItsDefaults) {
  auto params =
      ReadParams<DrawingParams>({{"shapes", {"square", {{"type", "circle"}, {"radius", 2.0}}}}});
  ASSERT_TRUE(params.ok()) << params.status();
  const nlohmann::json resolved = WriteParams(*params);
  EXPECT_EQ(resolved["shapes"][0], Registry<Shape>::Get().Find("square")->default_config);
  auto square = Registry<Shape>::Get().Create("square");
  ASSERT_TRUE(square.ok()) << square.status();
  EXPECT_DOUBLE_EQ((*square)->Area(), 1.0);
  auto unknown = Registry<Shape>::Get().Create("blob", "s");
  EXPECT_EQ(unknown.status().code(), absl::StatusCode::kNotFound);
  EXPECT_THAT(unknown.status().message(), HasSubstr("s.type: unknown test_shape \"blob\""));
  auto number = Registry<Shape>::Get().Create(3, "s");
  EXPECT_EQ(number.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(number.status().message(), HasSubstr("or a bare type name"));
}

TEST(RegistryTest, CatalogListsCategoryWithDefaults) {
  bool found = false;
  for (const CategoryInfo& category : AllCategories()) {
    if (category.name != "test_shape") continue;
    found = true;
    const auto plugins = category.list();
    ASSERT_EQ(plugins.size(), 3u);
    EXPECT_EQ(plugins[1].name, "square");
    EXPECT_EQ(plugins[1].default_config["side"], 1.0);
    EXPECT_EQ(plugins[1].default_config["type"], "square");
  }
  EXPECT_TRUE(found);
  EXPECT_THAT(DescribeAllPlugins(), HasSubstr("a circle with radius"));
}

// An on-demand library is located and tried once, at the first miss (not at start-up, not for a
// known name), and why it failed to load is part of every unknown-plugin message after.
TEST(RegistryTest, OnDemandLibraryIsTriedOnceAtTheFirstMissAndItsFailureReported) {
  static int located = 0;  // static: the library list outlives the test
  AddOnDemandPluginLibrary("shapes_extra.so", []() -> absl::StatusOr<std::string> {
    ++located;
    return absl::NotFoundError("shapes_extra.so is nowhere");
  });
  EXPECT_TRUE(Registry<Shape>::Get().Create(nlohmann::json{{"type", "square"}}).ok());
  EXPECT_EQ(located, 0);
  for (int i = 0; i < 2; ++i) {
    auto missing = Registry<Shape>::Get().Create(nlohmann::json{{"type", "hexagon"}});
    EXPECT_EQ(missing.status().code(), absl::StatusCode::kNotFound);
    EXPECT_THAT(
        missing.status().message(),
        HasSubstr("plugin library shapes_extra.so did not load: shapes_extra.so is nowhere"));
  }
  EXPECT_EQ(located, 1);
  EXPECT_FALSE(LoadOnDemandPluginLibraries());  // nothing left to try
}

}  // namespace
}  // namespace visim
