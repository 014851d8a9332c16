// TextWriter: the text it is given, byte for byte, plain or as a gzip file that zlib's own reader
// (gzread, which checks the CRC and length trailer) inflates back to the same bytes; equal text
// gives equal compressed bytes; a bad level and an unwritable path are errors.

#include "io/text_writer.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include "gtest/gtest.h"
#include "zlib.h"

namespace visim {
namespace {

std::string TempPath(const std::string& name) {
  return std::string(std::getenv("TEST_TMPDIR")) + "/" + name;
}

std::string ReadBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream bytes;
  bytes << in.rdbuf();
  return bytes.str();
}

std::string Gunzip(const std::string& path) {
  gzFile file = gzopen(path.c_str(), "rb");
  EXPECT_NE(file, nullptr);
  if (file == nullptr) return "";
  std::string text;
  char buffer[1 << 16];
  int n;
  while ((n = gzread(file, buffer, sizeof(buffer))) > 0) text.append(buffer, n);
  EXPECT_EQ(n, 0) << "gzread failed (bad CRC or length?)";
  EXPECT_EQ(gzclose(file), Z_OK);
  return text;
}

// The text libstdc++'s std::to_chars gives `value`: what the writer's numbers must read, so the
// expected text does not come from the writer's own formatter.
std::string ToChars(double value) {
  char buffer[64];
  return std::string(buffer, std::to_chars(buffer, buffer + sizeof(buffer), value).ptr);
}

// About 3 MB of CSV, so the text crosses buffer flushes (1 MB), plus a line longer than the buffer
// (written through).
std::string WriteCsv(TextWriter* out) {
  std::string expected = "#t,x,y\n";
  out->Append("#t,x,y");
  out->EndLine();
  for (int64_t i = 0; i < 60000; ++i) {
    const double x = 0.1 * static_cast<double>(i), y = 1.0 / (1.0 + static_cast<double>(i));
    out->AppendInt(i * 2500000);
    out->Comma();
    out->AppendDouble(x);
    out->Comma();
    out->AppendDouble(y);
    out->EndLine();
    expected += std::to_string(i * 2500000);
    expected += ',' + ToChars(x) + ',' + ToChars(y);
    expected += '\n';
  }
  // Rows of 0..7 values written by AppendDoubles (two at a time, the odd one alone), with commas
  // and with spaces between them.
  for (int64_t i = 0; i < 20000; ++i) {
    const size_t n = static_cast<size_t>(i % 8);
    const char separator = (i / 8) % 2 == 0 ? ',' : ' ';
    double values[7];
    std::string row;
    for (size_t k = 0; k < n; ++k) {
      values[k] = (k == 3 ? -1.0 : 1.0) *
                  std::ldexp(1.0 + 0.37 * static_cast<double>(i + k), static_cast<int>(k) * 9 - 30);
      if (k > 0) row += separator;
      row += ToChars(values[k]);
    }
    out->AppendDoubles(values, n, separator);
    out->EndLine();
    expected += row + '\n';
  }
  // Rows written straight into the buffer (BeginLine / EndLineAt), over 1 MB of them, so that
  // they too cross flushes.
  for (int64_t i = 0; i < 40000; ++i) {
    const int64_t stamp = 1000000000 + 7 * i;
    const double value = std::ldexp(1.0 + 0.61 * static_cast<double>(i), static_cast<int>(i % 40));
    char* end = out->BeginLine(TextWriter::kMaxIntChars + 1 + kShortestDoubleScratchChars);
    end = std::to_chars(end, end + TextWriter::kMaxIntChars, stamp).ptr;
    *end++ = ';';
    out->EndLineAt(WriteShortestDouble(value, end));
    expected += std::to_string(stamp) + ';' + ToChars(value) + '\n';
  }
  const std::string long_line(5 << 18, 'z');
  out->Append(long_line);
  out->EndLine();
  return expected + long_line + '\n';
}

TEST(TextWriter, PlainFileHoldsTheText) {
  TextWriter out;
  ASSERT_TRUE(out.Open(TempPath("plain.csv")).ok());
  const std::string expected = WriteCsv(&out);
  ASSERT_TRUE(out.Close().ok());
  EXPECT_TRUE(ReadBytes(TempPath("plain.csv")) == expected);
}

TEST(TextWriter, GzipFileInflatesToTheSameTextAndIsReproducible) {
  for (int level : {1, 6, 9}) {
    SCOPED_TRACE(level);
    std::string bytes[2];
    for (int run = 0; run < 2; ++run) {
      const std::string path = TempPath("gz" + std::to_string(run) + ".csv.gz");
      TextWriter out;
      ASSERT_TRUE(out.Open(path, TextCompression{true, level}).ok());
      const std::string expected = WriteCsv(&out);
      ASSERT_TRUE(out.Close().ok());
      bytes[run] = ReadBytes(path);
      ASSERT_GE(bytes[run].size(), 18u);
      EXPECT_EQ(static_cast<unsigned char>(bytes[run][0]), 0x1f);  // gzip magic
      EXPECT_EQ(static_cast<unsigned char>(bytes[run][1]), 0x8b);
      EXPECT_LT(bytes[run].size(), expected.size() / 3);
      EXPECT_TRUE(Gunzip(path) == expected);
    }
    EXPECT_TRUE(bytes[0] == bytes[1]) << "the same text gave other compressed bytes";
  }
}

TEST(TextWriter, EmptyGzipFileIsAValidEmptyStream) {
  TextWriter out;
  ASSERT_TRUE(out.Open(TempPath("empty.csv.gz"), TextCompression{true, 1}).ok());
  ASSERT_TRUE(out.Close().ok());
  EXPECT_EQ(Gunzip(TempPath("empty.csv.gz")), "");
}

TEST(TextWriter, BadLevelAndUnwritablePathAreErrors) {
  TextWriter out;
  const absl::Status level = out.Open(TempPath("x.csv.gz"), TextCompression{true, 0});
  EXPECT_EQ(level.code(), absl::StatusCode::kInvalidArgument) << level;
  EXPECT_NE(level.message().find("x.csv.gz"), std::string::npos) << level;
  TextWriter other;
  const absl::Status path = other.Open(TempPath("no/such/folder/x.csv.gz"), TextCompression{true});
  EXPECT_FALSE(path.ok());
  EXPECT_NE(path.message().find("no/such/folder"), std::string::npos) << path;
}

}  // namespace
}  // namespace visim
