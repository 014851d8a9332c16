#include "base/echo.h"

#include "gtest/gtest.h"

namespace visim {
namespace {

TEST(EchoTest, ShortValuesAreKept) { EXPECT_EQ(EchoValue("cam0"), "cam0"); }

TEST(EchoTest, LongValuesAreCutWithTheirSize) {
  const std::string echoed = EchoValue(std::string(200'000'000 / 1000, 'x'));
  EXPECT_EQ(echoed, std::string(kMaxEchoedValue, 'x') + "... (200000 bytes)");
}

TEST(EchoTest, CutDoesNotSplitAUtf8Character) {
  // "é" is two bytes; 79 ASCII bytes put its first byte at index 79 and its second at 80.
  const std::string value = std::string(79, 'a') + "\xC3\xA9" + std::string(10, 'b');
  EXPECT_EQ(EchoValue(value), std::string(79, 'a') + "... (91 bytes)");
}

}  // namespace
}  // namespace visim
