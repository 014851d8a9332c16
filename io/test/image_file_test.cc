// io/png_file and io/jpeg_file against OpenCV's codecs: every PNG visim encodes decodes, through
// OpenCV's imdecode, to exactly the pixels given, and is byte for byte the file OpenCV's
// imencode makes at the same compression level; textures decode to exactly what OpenCV's
// imread(IMREAD_GRAYSCALE) gives for the same file (the reader visim used before).

#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "gtest/gtest.h"
#include "io/jpeg_file.h"
#include "io/png_file.h"
#include "io/texture_image_file.h"
#include "opencv2/imgcodecs.hpp"
#include "opencv2/imgproc.hpp"

namespace visim {
namespace {

std::string TempPath(const std::string& name) {
  const char* dir = std::getenv("TEST_TMPDIR");
  return std::string(dir != nullptr ? dir : "/tmp") + "/" + name;
}

// A texture-like test image: a gradient with value noise, edges and saturated runs, so that every
// PNG row filter and both byte halves of 16-bit samples are exercised. Deterministic.
cv::Mat TestImage(int rows, int cols, int cv_type, uint32_t seed) {
  cv::Mat m(rows, cols, cv_type);
  const int channels = m.channels();
  const bool wide = m.depth() == CV_16U;
  uint32_t state = seed;
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      for (int k = 0; k < channels; ++k) {
        state = state * 1664525u + 1013904223u;
        const uint32_t noise = state >> 24;
        uint32_t v = (r * 3 + c * 2 + k * 40) + ((c / 16 + r / 16) % 2) * 60 + noise % 24;
        if (c > cols - 8) v = wide ? 65535 : 255;
        if (wide) v = v * 257 + (state >> 8 & 0xff);
        const size_t i = static_cast<size_t>(c) * channels + k;
        if (wide) {
          m.ptr<uint16_t>(r)[i] = static_cast<uint16_t>(v & 0xffff);
        } else {
          m.ptr<uint8_t>(r)[i] = static_cast<uint8_t>(v & 0xff);
        }
      }
    }
  }
  return m;
}

PngPixels PixelsOf(const cv::Mat& m) {
  PngPixels p;
  p.width = m.cols;
  p.height = m.rows;
  p.channels = m.channels();
  p.bits = m.depth() == CV_16U ? 16 : 8;
  p.data = m.data;
  p.stride_bytes = m.step;
  return p;
}

std::string ReadBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void ExpectSamePixels(const cv::Mat& expected, const cv::Mat& actual) {
  ASSERT_EQ(expected.type(), actual.type());
  ASSERT_EQ(expected.size(), actual.size());
  EXPECT_EQ(cv::norm(expected, actual, cv::NORM_INF), 0.0);
}

// Grey and RGB, 8 and 16 bits, every compression level: OpenCV decodes the pixels given (RGB
// files read back as B, G, R).
TEST(EncodePng, OpenCvDecodesTheExactPixels) {
  for (int type : {CV_8UC1, CV_16UC1, CV_8UC3, CV_16UC3}) {
    const cv::Mat image = TestImage(61, 97, type, 7);
    for (int level = 0; level <= 9; ++level) {
      SCOPED_TRACE(testing::Message() << "type " << type << " level " << level);
      std::string png;
      ASSERT_TRUE(EncodePng(PixelsOf(image), level, &png).ok());
      const cv::Mat decoded =
          cv::imdecode(std::vector<uint8_t>(png.begin(), png.end()), cv::IMREAD_UNCHANGED);
      cv::Mat expected = image;
      if (image.channels() == 3) cv::cvtColor(image, expected, cv::COLOR_RGB2BGR);
      ExpectSamePixels(expected, decoded);
      // And the file is the one OpenCV's encoder (visim's PNG writer before) makes of them.
      std::vector<uint8_t> opencv_png;
      ASSERT_TRUE(cv::imencode(".png", expected, opencv_png, {cv::IMWRITE_PNG_COMPRESSION, level}));
      EXPECT_TRUE(png == std::string(opencv_png.begin(), opencv_png.end()));
    }
  }
}

// A row stride wider than the row (a view into a larger buffer) encodes the view only.
TEST(EncodePng, HonoursTheRowStride) {
  const cv::Mat big = TestImage(40, 80, CV_16UC1, 3);
  const cv::Mat view = big(cv::Rect(5, 3, 50, 30));
  std::string png;
  ASSERT_TRUE(EncodePng(PixelsOf(view), 1, &png).ok());
  ExpectSamePixels(view.clone(), cv::imdecode(std::vector<uint8_t>(png.begin(), png.end()),
                                              cv::IMREAD_UNCHANGED));
}

// The same pixels give the same bytes, with a fresh or a reused buffer, and a higher level gives
// a smaller file on this texture-like image (the level reaches zlib).
TEST(EncodePng, SamePixelsSameBytes) {
  const cv::Mat image = TestImage(120, 160, CV_8UC1, 11);
  std::string first, reused = "some earlier frame's bytes";
  ASSERT_TRUE(EncodePng(PixelsOf(image), 3, &first).ok());
  ASSERT_TRUE(EncodePng(PixelsOf(image), 3, &reused).ok());
  EXPECT_EQ(first, reused);
  std::string stored, smallest;
  ASSERT_TRUE(EncodePng(PixelsOf(image), 0, &stored).ok());
  ASSERT_TRUE(EncodePng(PixelsOf(image), 9, &smallest).ok());
  EXPECT_GT(stored.size(), first.size());
  EXPECT_LE(smallest.size(), first.size());
}

TEST(EncodePng, RejectsWhatPngCannotHold) {
  const cv::Mat image = TestImage(4, 4, CV_8UC1, 1);
  std::string png;
  PngPixels p = PixelsOf(image);
  p.channels = 2;
  EXPECT_EQ(EncodePng(p, 1, &png).code(), absl::StatusCode::kInvalidArgument);
  p = PixelsOf(image);
  p.bits = 12;
  EXPECT_EQ(EncodePng(p, 1, &png).code(), absl::StatusCode::kInvalidArgument);
  p = PixelsOf(image);
  EXPECT_EQ(EncodePng(p, 10, &png).code(), absl::StatusCode::kInvalidArgument);
  p.stride_bytes = 3;
  EXPECT_EQ(EncodePng(p, 1, &png).code(), absl::StatusCode::kInvalidArgument);
  p = PixelsOf(image);
  p.width = 0;
  EXPECT_EQ(EncodePng(p, 1, &png).code(), absl::StatusCode::kInvalidArgument);
}

TEST(WritePngFile, WritesTheEncodedBytesAndNamesThePathOnFailure) {
  const cv::Mat image = TestImage(30, 40, CV_8UC3, 5);
  const std::string path = TempPath("written.png");
  std::string scratch, encoded;
  ASSERT_TRUE(WritePngFile(path, PixelsOf(image), 1, &scratch).ok());
  ASSERT_TRUE(EncodePng(PixelsOf(image), 1, &encoded).ok());
  EXPECT_EQ(ReadBytes(path), encoded);
  const absl::Status missing =
      WritePngFile(TempPath("no_such_folder/x.png"), PixelsOf(image), 1, &scratch);
  EXPECT_FALSE(missing.ok());
  EXPECT_NE(missing.message().find("no_such_folder/x.png"), std::string::npos) << missing;
}

// Files OpenCV writes in every layout it can: visim's grey decode equals OpenCV's.
TEST(ReadPngFileAsGray, MatchesOpenCvImreadGrayscale) {
  struct Case {
    const char* name;
    int type;
    std::vector<int> params;
  };
  const std::vector<Case> cases = {
      {"gray8", CV_8UC1, {}},
      {"gray16", CV_16UC1, {}},
      {"bgr8", CV_8UC3, {}},
      {"bgr16", CV_16UC3, {}},
      {"bgra8", CV_8UC4, {}},
      {"bgra16", CV_16UC4, {}},
      {"bilevel", CV_8UC1, {cv::IMWRITE_PNG_BILEVEL, 1}},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const std::string path = TempPath(std::string(c.name) + ".png");
    ASSERT_TRUE(cv::imwrite(path, TestImage(37, 53, c.type, 13), c.params));
    const absl::StatusOr<GrayImage> ours = ReadPngFileAsGray(path);
    ASSERT_TRUE(ours.ok()) << ours.status();
    const cv::Mat theirs = cv::imread(path, cv::IMREAD_GRAYSCALE);
    ASSERT_EQ(ours->width, theirs.cols);
    ASSERT_EQ(ours->height, theirs.rows);
    const cv::Mat ours_mat(ours->height, ours->width, CV_8UC1,
                           const_cast<uint8_t*>(ours->pixels.data()));
    ExpectSamePixels(theirs, ours_mat);
    const absl::StatusOr<GrayImage> sniffed = ReadTextureImageAsGray(path);
    ASSERT_TRUE(sniffed.ok());
    EXPECT_EQ(sniffed->pixels, ours->pixels);
  }
}

TEST(ReadJpegFileAsGray, MatchesOpenCvImreadGrayscale) {
  struct Case {
    const char* name;
    int type;
    std::vector<int> params;
  };
  const std::vector<Case> cases = {
      {"gray", CV_8UC1, {cv::IMWRITE_JPEG_QUALITY, 90}},
      {"colour_420", CV_8UC3, {cv::IMWRITE_JPEG_QUALITY, 75}},  // libjpeg subsamples chroma
      {"progressive", CV_8UC3, {cv::IMWRITE_JPEG_PROGRESSIVE, 1}},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const std::string path = TempPath(std::string(c.name) + ".jpg");
    ASSERT_TRUE(cv::imwrite(path, TestImage(45, 67, c.type, 17), c.params));
    const absl::StatusOr<GrayImage> ours = ReadTextureImageAsGray(path);
    ASSERT_TRUE(ours.ok()) << ours.status();
    const cv::Mat theirs = cv::imread(path, cv::IMREAD_GRAYSCALE);
    const cv::Mat ours_mat(ours->height, ours->width, CV_8UC1,
                           const_cast<uint8_t*>(ours->pixels.data()));
    ExpectSamePixels(theirs, ours_mat);
  }
}

TEST(ReadTextureImageAsGray, OtherFormatsAndBrokenFilesAreErrorsNamingThePath) {
  const std::string bmp = TempPath("texture.bmp");
  ASSERT_TRUE(cv::imwrite(bmp, TestImage(8, 8, CV_8UC1, 1)));
  absl::StatusOr<GrayImage> read = ReadTextureImageAsGray(bmp);
  ASSERT_FALSE(read.ok());
  EXPECT_NE(read.status().message().find("texture.bmp: not a PNG or JPEG"), std::string::npos)
      << read.status();

  EXPECT_FALSE(ReadTextureImageAsGray(TempPath("missing.png")).ok());

  // A PNG cut after its first 100 bytes, and a JPEG cut in half.
  const std::string png = TempPath("whole.png"), cut_png = TempPath("cut.png");
  ASSERT_TRUE(cv::imwrite(png, TestImage(50, 50, CV_8UC1, 2)));
  std::ofstream(cut_png, std::ios::binary) << ReadBytes(png).substr(0, 100);
  read = ReadTextureImageAsGray(cut_png);
  ASSERT_FALSE(read.ok());
  EXPECT_NE(read.status().message().find("cut.png: corrupt PNG"), std::string::npos)
      << read.status();
  const std::string jpg = TempPath("whole.jpg"), cut_jpg = TempPath("cut.jpg");
  ASSERT_TRUE(cv::imwrite(jpg, TestImage(50, 50, CV_8UC1, 2)));
  const std::string jpg_bytes = ReadBytes(jpg);
  std::ofstream(cut_jpg, std::ios::binary) << jpg_bytes.substr(0, 20);
  read = ReadTextureImageAsGray(cut_jpg);
  ASSERT_FALSE(read.ok());
  EXPECT_NE(read.status().message().find("cut.jpg: corrupt JPEG"), std::string::npos)
      << read.status();
}

}  // namespace
}  // namespace visim
