#include "trajectory/pose_file.h"

#include <cstdlib>
#include <cstring>
#include <fstream>
#include <limits>
#include <string>

#include "absl/strings/str_cat.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "simd/isa.h"
#include "trajectory/decimal_time.h"

namespace visim {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

std::string WriteFile(const std::string& name, const std::string& contents) {
  const char* dir = std::getenv("TEST_TMPDIR");
  const std::string path = std::string(dir ? dir : ".") + "/" + name;
  std::ofstream(path) << contents;
  return path;
}

const char kTumHeader[] = "# t x y z qx qy qz qw\n";

TEST(DecimalTimeTest, ParsesDecimalSecondsExactly) {
  EXPECT_EQ(ParseDecimalSecondsToNanos("0.050001860"), 50001860);
  EXPECT_EQ(ParseDecimalSecondsToNanos("1520621175.986759000"), 1520621175986759000);
  EXPECT_EQ(ParseDecimalSecondsToNanos("299.259253502"), 299259253502);
  EXPECT_EQ(ParseDecimalSecondsToNanos("12"), 12000000000);
  EXPECT_EQ(ParseDecimalSecondsToNanos("-0.5"), -500000000);
  EXPECT_EQ(ParseDecimalSecondsToNanos("+.25"), 250000000);
  EXPECT_EQ(ParseDecimalSecondsToNanos("1.5e9"), 1500000000000000000);
  EXPECT_EQ(ParseDecimalSecondsToNanos("15e-10"), 2);  // 1.5 ns rounds away from zero
  EXPECT_EQ(ParseDecimalSecondsToNanos("0.050001859664916992"), 50001860);
  EXPECT_EQ(ParseDecimalSecondsToNanos("0.0000000004"), 0);
  // Plain stamps are read in integers, others (exponents, 11 or more integer digits) by the
  // general parser: the same rounding on the tenth fraction digit and the same limits.
  EXPECT_EQ(ParseDecimalSecondsToNanos("1562774231.216000080108643"), 1562774231216000080);
  EXPECT_EQ(ParseDecimalSecondsToNanos("0.0000000005"), 1);
  EXPECT_EQ(ParseDecimalSecondsToNanos("0.00000000049999"), 0);
  EXPECT_EQ(ParseDecimalSecondsToNanos("1.9999999995"), 2000000000);
  EXPECT_EQ(ParseDecimalSecondsToNanos("-1.9999999995"), -2000000000);
  EXPECT_EQ(ParseDecimalSecondsToNanos("7."), 7000000000);
  EXPECT_EQ(ParseDecimalSecondsToNanos("0000000000012.5"), 12500000000);
  EXPECT_EQ(ParseDecimalSecondsToNanos("9223372035.999999999"), 9223372035999999999);
  EXPECT_EQ(ParseDecimalSecondsToNanos("9223372036.854775807"), std::numeric_limits<TimeNs>::max());
  EXPECT_EQ(ParseDecimalSecondsToNanos("-9223372036.854775807"),
            -std::numeric_limits<TimeNs>::max());
  EXPECT_FALSE(ParseDecimalSecondsToNanos("9223372036.854775808").has_value());
  EXPECT_FALSE(ParseDecimalSecondsToNanos("12345678901.5").has_value());
  for (const char* bad : {".", "-", "+", "-.", "1..5", "1.5.", "1.5 ", " 1.5", "1,5", "0x10"}) {
    EXPECT_FALSE(ParseDecimalSecondsToNanos(bad).has_value()) << bad;
  }
}

TEST(DecimalTimeTest, RejectsMalformedAndOverflow) {
  for (const char* bad :
       {"", "-", ".", "1.2.3", "abc", "1e", "nan", "inf", "1x", "1e400", "9300000000"}) {
    EXPECT_FALSE(ParseDecimalSecondsToNanos(bad).has_value()) << bad;
  }
  EXPECT_EQ(ParseIntegerNanos("1403636579758555392"), 1403636579758555392);
  EXPECT_FALSE(ParseIntegerNanos("1.5").has_value());
  EXPECT_FALSE(ParseIntegerNanos("99999999999999999999").has_value());
}

TEST(PoseFileTest, ReadsTumWithCommentsExtraColumnsAndSignFlips) {
  const std::string path =
      WriteFile("good.txt", std::string(kTumHeader) +
                                "1520621175.986759000 1 2 3 0 0 0 1 9 9 9\n"
                                "\n"
                                "# a comment in the middle\n"
                                "1520621176.000000001 1.5 2 3 0 0 -0.7071067811865476 "
                                "-0.7071067811865476\n"
                                "1520621176.1\t4 5 6 0 0 0 -1.0000001\n");
  auto poses = ReadTumPoseFile(path);
  ASSERT_TRUE(poses.ok()) << poses.status();
  ASSERT_EQ(poses->size(), 3u);
  EXPECT_EQ((*poses)[0].t, 1520621175986759000);
  EXPECT_EQ((*poses)[1].t, 1520621176000000001);
  EXPECT_EQ((*poses)[2].t, 1520621176100000000);
  EXPECT_EQ((*poses)[0].p_GI, Eigen::Vector3d(1, 2, 3));
  // Small norm defects are normalised.
  EXPECT_NEAR((*poses)[2].q_GI.norm(), 1.0, 1e-15);
  EXPECT_NEAR((*poses)[1].q_GI.z(), -std::sqrt(0.5), 1e-15);
}

// Lines the one-pass reader takes and lines it leaves to the general parser (a '+' sign, a
// field that is not a number read whole, leading blanks and tabs, a carriage return, extra
// columns) give the same numbers as the text says: positions are compared with strtod's.
TEST(PoseFileTest, EveryNumberFormReadsAsStrtodReadsIt) {
  const std::vector<std::string> positions = {
      "1.5e3", "+2.25", ".5", "-.5", "1.", "-0", "123456789.123456789", "4e-320", "0.1"};
  std::string contents;
  for (size_t i = 0; i < positions.size(); ++i) {
    const std::string& x = positions[i];
    const std::string& y = positions[(i + 1) % positions.size()];
    const std::string t = absl::StrCat(i, ".5");
    switch (i % 4) {
      case 0:
        contents += absl::StrCat(t, " ", x, " ", y, " 3 0 0 0 1\n");
        break;
      case 1:
        contents += absl::StrCat("  \t", t, "\t", x, "  ", y, " 3 0 0 0 1 extra 7\n");
        break;
      case 2:
        contents += absl::StrCat(t, " ", x, " ", y, " 3 0 0 0 1\r\n");
        break;
      default:
        contents += absl::StrCat(t, " ", x, " ", y, " 3 0 0 0 1.0 \n");
        break;
    }
  }
  auto poses = ReadTumPoseFile(WriteFile("forms.txt", contents));
  ASSERT_TRUE(poses.ok()) << poses.status();
  ASSERT_EQ(poses->size(), positions.size());
  for (size_t i = 0; i < positions.size(); ++i) {
    const StampedPose& pose = (*poses)[i];
    EXPECT_EQ(pose.t, static_cast<TimeNs>(i) * 1000000000 + 500000000) << i;
    EXPECT_EQ(pose.p_GI.x(), std::strtod(positions[i].c_str(), nullptr)) << positions[i];
    EXPECT_EQ(pose.p_GI.y(), std::strtod(positions[(i + 1) % positions.size()].c_str(), nullptr))
        << i;
    EXPECT_EQ(pose.p_GI.z(), 3.0);
    EXPECT_EQ(pose.q_GI.w(), 1.0);
  }
}

TEST(PoseFileTest, ReadsTheCorridorReferenceFile) {
  auto poses = ReadTumPoseFile("trajectory/testdata/tum_corridor1_t0ns_qnorm.txt");
  ASSERT_TRUE(poses.ok()) << poses.status();
  ASSERT_EQ(poses->size(), 5986u);
  EXPECT_EQ(poses->front().t, 0);
  EXPECT_EQ((*poses)[1].t, 50001860);
  EXPECT_EQ(poses->back().t, 299259253502);
}

// The AVX2 line parser (picked when the processor has it) and the portable one read the same
// poses, bit for bit, from the corridor's file (17-20 digit quaternions), a udel file (6
// decimals) and a file of every shape the vector path takes or declines; and give the same
// message for a malformed line.
TEST(PoseFileTest, VectorAndPortableParsersAgree) {
  if (!simd::IsaAvailable(simd::Isa::kAvx2)) GTEST_SKIP() << "no AVX2";
  std::string shapes = kTumHeader;
  const std::vector<std::string> numbers = {
      "-82.9376452730", "0.5", "1234567890123.4",     "-0.0",  "12345678901234.5",
      "1e-3",           "7",   "0.99894087079384375", "-3.25", "5."};
  for (size_t i = 0; i < 200; ++i) {
    shapes += absl::StrCat(i, ".25");
    for (int k = 0; k < 3; ++k) shapes += " " + numbers[(i * 3 + k) % numbers.size()];
    shapes += (i % 2 == 0) ? " 0 0 0 1\n" : " 0 0 0 1 0.0000000000 0.0000000000\n";
  }
  const std::string bad =
      WriteFile("bad_number.txt", absl::StrCat(kTumHeader, "0.5 1.25 2.5 3.75 0 0 0 1 9.0 9.0\n",
                                               "1.5 1.25 2.5x 3.75 0 0 0 1 9.0 9.0\n"));
  for (const std::string& path : {std::string("trajectory/testdata/tum_corridor1_t0ns_qnorm.txt"),
                                  std::string("trajectory/testdata/udel_arl_short_3400.txt"),
                                  WriteFile("shapes.txt", shapes), bad}) {
    const absl::StatusOr<std::vector<StampedPose>> vector = ReadTumPoseFile(path);
    absl::StatusOr<std::vector<StampedPose>> portable;
    {
      const simd::ScopedIsaCap cap(simd::Isa::kSse2);
      portable = ReadTumPoseFile(path);
    }
    ASSERT_EQ(vector.ok(), portable.ok()) << path;
    if (!vector.ok()) {
      EXPECT_EQ(vector.status(), portable.status());
      EXPECT_THAT(std::string(vector.status().message()), HasSubstr(":3: y \"2.5x\""));
      continue;
    }
    ASSERT_EQ(vector->size(), portable->size()) << path;
    for (size_t i = 0; i < vector->size(); ++i) {
      const StampedPose& a = (*vector)[i];
      const StampedPose& b = (*portable)[i];
      ASSERT_EQ(a.t, b.t) << path << " pose " << i;
      ASSERT_EQ(std::memcmp(a.p_GI.data(), b.p_GI.data(), 3 * sizeof(double)), 0)
          << path << " pose " << i;
      ASSERT_EQ(std::memcmp(a.q_GI.coeffs().data(), b.q_GI.coeffs().data(), 4 * sizeof(double)), 0)
          << path << " pose " << i;
    }
  }
}

TEST(PoseFileTest, ReadsEuroc) {
  const std::string path = WriteFile(
      "good.csv",
      "#timestamp, p_RS_R_x [m], p_RS_R_y [m], p_RS_R_z [m], q_RS_w [], q_RS_x [], q_RS_y [], "
      "q_RS_z [], v_RS_R_x [m s^-1]\n"
      "1403636579758555392, 4.688319, -1.786938, 0.783338, 0.534108, -0.153029, -0.827383, "
      "-0.082152, 0.1\n"
      "1403636579763555584,4.688177,-1.786770,0.787350,-0.534640,0.152990,0.826976,0.082863\n");
  auto poses = ReadEurocPoseFile(path);
  ASSERT_TRUE(poses.ok()) << poses.status();
  ASSERT_EQ(poses->size(), 2u);
  EXPECT_EQ((*poses)[0].t, 1403636579758555392);
  EXPECT_NEAR((*poses)[0].q_GI.w(), 0.534108 / 1.0000002, 1e-6);
  EXPECT_NEAR((*poses)[0].q_GI.x(), -0.153029, 1e-6);
  EXPECT_NEAR((*poses)[0].q_GI.z(), -0.082152, 1e-6);
  EXPECT_DOUBLE_EQ((*poses)[1].p_GI.z(), 0.787350);
}

struct BadFileCase {
  const char* name;
  bool euroc;
  const char* contents;
  const char* expected;  // substring of the message, file:line included
};

class MalformedPoseFileTest : public ::testing::TestWithParam<BadFileCase> {};

TEST_P(MalformedPoseFileTest, GivesClearErrorWithFileAndLine) {
  const BadFileCase& c = GetParam();
  const std::string path = WriteFile(std::string(c.name) + (c.euroc ? ".csv" : ".txt"), c.contents);
  auto poses = c.euroc ? ReadEurocPoseFile(path, 2) : ReadTumPoseFile(path, 2);
  ASSERT_FALSE(poses.ok());
  EXPECT_EQ(poses.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(poses.status().message()), HasSubstr(path + c.expected));
}

INSTANTIATE_TEST_SUITE_P(
    AllReaderErrors, MalformedPoseFileTest,
    ::testing::Values(
        BadFileCase{"nan_position", false, "# h\n0.0 0 0 0 0 0 0 1\n0.1 nan 0 0 0 0 0 1\n",
                    ":3: non-finite value nan for x"},
        BadFileCase{"inf_quaternion", false, "0.0 0 0 0 0 0 0 inf\n0.1 0 0 0 0 0 0 1\n",
                    ":1: non-finite value inf for qw"},
        BadFileCase{"nan_time", false, "nan 0 0 0 0 0 0 1\n",
                    ":1: non-finite value nan for the time"},
        // The message says what the format's times are.
        BadFileCase{"euroc_time_in_scientific", true,
                    "1403715273262142976,0,0,0,1,0,0,0\n1.4037152733e18,0,0,0,1,0,0,0\n",
                    ":2: time \"1.4037152733e18\" is not a whole number of nanoseconds (EuRoC)"},
        BadFileCase{"tum_time_malformed", false, "0.0 0 0 0 0 0 0 1\n0.1.2 0 0 0 0 0 0 1\n",
                    ":2: time \"0.1.2\" is not a decimal number of seconds (TUM)"},
        BadFileCase{"duplicate_time", false,
                    "0.0 0 0 0 0 0 0 1\n0.1 0 0 0 0 0 0 1\n0.100000000 0 0 0 0 0 0 1\n",
                    ":3: duplicate timestamp 100000000 ns"},
        BadFileCase{"out_of_order", false, "0.2 0 0 0 0 0 0 1\n# c\n0.1 0 0 0 0 0 0 1\n",
                    ":3: out-of-order timestamp"},
        BadFileCase{"bad_quaternion_norm", false, "0.0 0 0 0 0 0 0 1\n0.1 0 0 0 0 0 0 1.002\n",
                    ":2: quaternion norm 1.002 is off unit"},
        BadFileCase{"too_few_poses", false, "# only one\n0.0 0 0 0 0 0 0 1\n",
                    ":2: only 1 pose, need at least 2"},
        BadFileCase{"too_few_columns", false, "0.0 0 0 0 0 0 1\n", ":1: expected at least 8"},
        BadFileCase{"not_a_number", false, "0.0 0 0 zero 0 0 0 1\n",
                    ":1: z \"zero\" is not a number"},
        BadFileCase{"euroc_nan", true, "#h\n1,0,0,0,1,0,0,0\n2,0,NaN,0,1,0,0,0\n",
                    ":3: non-finite value NaN for y"},
        BadFileCase{"euroc_duplicate", true, "1,0,0,0,1,0,0,0\n1,0,0,0,1,0,0,0\n",
                    ":2: duplicate timestamp 1 ns"},
        BadFileCase{"euroc_out_of_order", true, "5,0,0,0,1,0,0,0\n4,0,0,0,1,0,0,0\n",
                    ":2: out-of-order timestamp 4 ns"},
        BadFileCase{"euroc_norm", true, "1,0,0,0,0.99,0,0,0\n2,0,0,0,1,0,0,0\n",
                    ":1: quaternion norm 0.99 is off unit"},
        BadFileCase{"euroc_too_few", true, "#h\n1,0,0,0,1,0,0,0\n", ":2: only 1 pose,"},
        BadFileCase{"euroc_fractional_time", true, "1.5,0,0,0,1,0,0,0\n", ":1: time \"1.5\""}),
    [](const ::testing::TestParamInfo<BadFileCase>& info) { return info.param.name; });

TEST(PoseFileTest, MissingFileIsNotFound) {
  auto poses = ReadTumPoseFile("no/such/file.txt");
  EXPECT_EQ(poses.status().code(), absl::StatusCode::kNotFound);
  EXPECT_THAT(std::string(poses.status().message()), HasSubstr("no/such/file.txt"));
}

}  // namespace
}  // namespace visim

namespace visim {
namespace {

TEST(PoseFileHardeningTest, ByteOrderMarkIsAccepted) {
  const std::string path = WriteFile("bom.txt",
                                     "\xEF\xBB\xBF"
                                     "0.0 0 0 0 0 0 0 1\n0.1 1 0 0 0 0 0 1\n");
  auto poses = ReadTumPoseFile(path);
  ASSERT_TRUE(poses.ok()) << poses.status();
  EXPECT_EQ(poses->size(), 2u);
  const std::string csv =
      WriteFile("bom.csv",
                "\xEF\xBB\xBF"
                "#timestamp,x,y,z,qw,qx,qy,qz\n0,0,0,0,1,0,0,0\n5,0,0,0,1,0,0,0\n");
  EXPECT_TRUE(ReadEurocPoseFile(csv).ok());
}

TEST(PoseFileHardeningTest, NanosecondStampsInATumFileAreNamed) {
  const std::string path = WriteFile("ns.txt", "1403636579763555584 0 0 0 0 0 0 1\n");
  auto poses = ReadTumPoseFile(path);
  ASSERT_FALSE(poses.ok());
  EXPECT_THAT(poses.status().message(),
              HasSubstr("ns.txt:1: time \"1403636579763555584\" looks like "
                        "nanoseconds"));
  EXPECT_THAT(poses.status().message(), HasSubstr("use format euroc"));
}

TEST(PoseFileHardeningTest, WholeNumberTimesHoursApartAreNamedAsAnotherUnit) {
  // Nanoseconds from 0, 50 ms apart: read as seconds, the poses would be 1.6 years apart.
  std::string ns;
  for (int i = 0; i < 8; ++i) ns += std::to_string(i * 50000000) + " 0 0 0 0 0 0 1\n";
  auto poses = ReadTumPoseFile(WriteFile("ns_from_zero.txt", ns));
  ASSERT_FALSE(poses.ok());
  EXPECT_THAT(poses.status().message(), HasSubstr("ns_from_zero.txt:2: every time is a whole"));
  EXPECT_THAT(poses.status().message(), HasSubstr("a median 5e+07 s apart"));
  EXPECT_THAT(poses.status().message(), HasSubstr("divide nanoseconds by 1e9"));
  // A longer such file runs out of the time range first: the message says why.
  auto far =
      ReadTumPoseFile(WriteFile("ns_far.txt", "0 0 0 0 0 0 0 1\n9250460863 0 0 0 0 0 0 1\n"));
  ASSERT_FALSE(far.ok());
  EXPECT_THAT(far.status().message(), HasSubstr("ns_far.txt:2:"));
  EXPECT_THAT(far.status().message(), HasSubstr("most likely nanoseconds or microseconds"));
  // Whole seconds at a GPS's 1 Hz, or decimals hours apart, are seconds.
  std::string gps, decimals;
  for (int i = 0; i < 8; ++i) {
    gps += std::to_string(i) + " 0 0 0 0 0 0 1\n";
    decimals += std::to_string(i * 5000) + ".5 0 0 0 0 0 0 1\n";
  }
  EXPECT_TRUE(ReadTumPoseFile(WriteFile("gps.txt", gps)).ok());
  EXPECT_TRUE(ReadTumPoseFile(WriteFile("decimals.txt", decimals)).ok());
  // EuRoC stamps are nanoseconds by definition.
  std::string euroc;
  for (int i = 0; i < 8; ++i) euroc += std::to_string(i * 5000000000LL) + ",0,0,0,1,0,0,0\n";
  EXPECT_TRUE(ReadEurocPoseFile(WriteFile("euroc_ns.csv", euroc)).ok());
}

TEST(PoseFileHardeningTest, LinesEndingInCarriageReturnsAloneAreNamed) {
  auto cr = ReadTumPoseFile(
      WriteFile("cr_only.txt", "# t x y z qx qy qz qw\r0 0 0 0 0 0 0 1\r0.1 0 0 0 0 0 0 1\r"), 2);
  ASSERT_FALSE(cr.ok());
  EXPECT_THAT(cr.status().message(), HasSubstr("cr_only.txt:1: only 0 poses"));
  EXPECT_THAT(cr.status().message(), HasSubstr("carriage return alone"));
  // CR LF is read as it is everywhere, and says nothing of CRs.
  auto crlf = ReadTumPoseFile(WriteFile("crlf.txt", "# header\r\n0 0 0 0 0 0 0 1\r\n"), 2);
  ASSERT_FALSE(crlf.ok());
  EXPECT_THAT(crlf.status().message(), Not(HasSubstr("carriage return")));
}

TEST(PoseFileHardeningTest, CommaSeparatedLinesSayWhichFormatTheyLookLike) {
  // Nanosecond stamps: an EuRoC file read as TUM.
  auto euroc = ReadTumPoseFile(WriteFile("euroc.csv", "1403636579763555584,0,0,0,1,0,0,0\n"));
  ASSERT_FALSE(euroc.ok());
  EXPECT_THAT(euroc.status().message(), HasSubstr("euroc.csv:1: expected at least 8"));
  EXPECT_THAT(euroc.status().message(),
              HasSubstr("is read as \"euroc\" (a scene's trajectory \"format\": "
                        "\"euroc\", evaluate's --format=euroc)"));
  // Seconds: TUM's columns with commas, which the euroc format would refuse as well.
  auto tum = ReadTumPoseFile(WriteFile("tum_commas.txt", "0.25,1,2,3,0,0,0,1\n"));
  ASSERT_FALSE(tum.ok());
  EXPECT_THAT(tum.status().message(), HasSubstr("its time \"0.25\" is not whole nanoseconds"));
  EXPECT_THAT(tum.status().message(), HasSubstr("replace the commas with spaces"));
  EXPECT_THAT(tum.status().message(), Not(HasSubstr("\"format\": \"euroc\"")));
  // Neither: a line with too few values and no commas gets no hint.
  auto short_line = ReadTumPoseFile(WriteFile("short.txt", "0.25 1 2 3\n"));
  ASSERT_FALSE(short_line.ok());
  EXPECT_THAT(short_line.status().message(), Not(HasSubstr("comma")));
}

TEST(PoseFileHardeningTest, DirectoryIsNamedAsSuch) {
  auto poses = ReadTumPoseFile(::testing::TempDir());
  ASSERT_FALSE(poses.ok());
  EXPECT_EQ(poses.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(poses.status().message(), HasSubstr("is a directory"));
}

TEST(PoseFileHardeningTest, LongTokensAreCut) {
  const std::string path =
      WriteFile("long.txt", "0.0 " + std::string(100000, 'x') + " 0 0 0 0 0 1\n");
  auto poses = ReadTumPoseFile(path);
  ASSERT_FALSE(poses.ok());
  EXPECT_LT(poses.status().message().size(), 300u);
  EXPECT_THAT(poses.status().message(), HasSubstr("(100000 bytes)"));
}

}  // namespace
}  // namespace visim
