#include "simd/isa.h"

#include "gtest/gtest.h"

namespace visim {
namespace simd {
namespace {

TEST(Isa, ActiveIsTheBestAvailableUnlessCapped) {
  EXPECT_TRUE(IsaAvailable(Isa::kPortable));
  EXPECT_TRUE(IsaAvailable(BestIsa()));
  EXPECT_EQ(ActiveIsa(), BestIsa());
  {
    ScopedIsaCap cap(Isa::kPortable);
    EXPECT_EQ(ActiveIsa(), Isa::kPortable);
    {
      ScopedIsaCap wider(Isa::kAvx512);  // a cap never widens past what the processor has
      EXPECT_EQ(ActiveIsa(), BestIsa());
    }
    EXPECT_EQ(ActiveIsa(), Isa::kPortable);
  }
  EXPECT_EQ(ActiveIsa(), BestIsa());
}

#if defined(__x86_64__)
TEST(Isa, EveryX86_64HasSse2) { EXPECT_TRUE(IsaAvailable(Isa::kSse2)); }
#endif

}  // namespace
}  // namespace simd
}  // namespace visim
