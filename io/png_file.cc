#include "io/png_file.h"

#include <cerrno>
#include <csetjmp>
#include <cstdio>
#include <cstring>
#include <memory>

#include "absl/strings/str_cat.h"
#include "png.h"
#include "zlib.h"

namespace visim {
namespace {

#if !defined(__BYTE_ORDER__) || __BYTE_ORDER__ != __ORDER_LITTLE_ENDIAN__
#error "png_file.cc swaps 16-bit samples to PNG's big-endian order: little-endian hosts only"
#endif

// libpng reports errors by calling this and expects it not to return: the message is kept for
// the Status and control jumps back to the setjmp of the function that drives libpng.
struct LibpngError {
  char message[256] = "libpng error";
};

void OnLibpngError(png_structp png, png_const_charp message) {
  auto* error = static_cast<LibpngError*>(png_get_error_ptr(png));
  std::snprintf(error->message, sizeof(error->message), "%s", message);
  png_longjmp(png, 1);
}

// Warnings (e.g. an unknown ancillary chunk) do not change the pixels.
void IgnoreLibpngWarning(png_structp, png_const_charp) {}

void AppendToString(png_structp png, png_bytep data, size_t size) {
  static_cast<std::string*>(png_get_io_ptr(png))->append(reinterpret_cast<const char*>(data), size);
}

void NoFlush(png_structp) {}

struct WriteStructs {
  png_structp png = nullptr;
  png_infop info = nullptr;
  ~WriteStructs() { png_destroy_write_struct(&png, &info); }
};

struct ReadStructs {
  png_structp png = nullptr;
  png_infop info = nullptr;
  ~ReadStructs() { png_destroy_read_struct(&png, &info, nullptr); }
};

// The libpng calls of EncodePng. A libpng error longjmps back into this frame, so it holds no
// object with a destructor; returns false on such an error.
bool RunEncoder(png_structp png, png_infop info, const PngPixels& image, size_t stride,
                int compression_level, std::string* out) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_set_write_fn(png, out, AppendToString, NoFlush);
  png_set_compression_level(png, compression_level);
  // zlib's default strategy rather than libpng's Z_FILTERED: the bytes then equal those of
  // OpenCV's imwrite at every level (Z_FILTERED changes levels 4-9 only, ~8 % smaller there).
  png_set_compression_strategy(png, Z_DEFAULT_STRATEGY);
  png_set_IHDR(png, info, image.width, image.height, image.bits,
               image.channels == 1 ? PNG_COLOR_TYPE_GRAY : PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  if (image.bits == 16) png_set_swap(png);
  const auto* row = static_cast<const unsigned char*>(image.data);
  for (int r = 0; r < image.height; ++r, row += stride) png_write_row(png, row);
  png_write_end(png, info);
  return true;
}

// The libpng calls of ReadPngFileAsGray; same rule as RunEncoder.
bool RunGrayDecoder(png_structp png, png_infop info, FILE* file, GrayImage* image,
                    const char** layout_error) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_init_io(png, file);
  png_read_info(png, info);
  png_uint_32 width = 0, height = 0;
  int bit_depth = 0, color_type = 0;
  png_get_IHDR(png, info, &width, &height, &bit_depth, &color_type, nullptr, nullptr, nullptr);
  // OpenCV's transforms for an 8-bit single-channel destination, in its order.
  if (bit_depth == 16) png_set_strip_16(png);
  png_set_strip_alpha(png);
  if (color_type == PNG_COLOR_TYPE_PALETTE) png_set_palette_to_rgb(png);
  if ((color_type & PNG_COLOR_MASK_COLOR) == 0 && bit_depth < 8) {
    png_set_expand_gray_1_2_4_to_8(png);
  }
  png_set_rgb_to_gray(png, PNG_ERROR_ACTION_NONE, 0.299, 0.587);
  const int passes = png_set_interlace_handling(png);
  png_read_update_info(png, info);
  if (png_get_channels(png, info) != 1 || png_get_bit_depth(png, info) != 8 ||
      png_get_rowbytes(png, info) != width) {
    *layout_error = "does not decode to one 8-bit channel";
    return true;
  }
  image->width = static_cast<int>(width);
  image->height = static_cast<int>(height);
  image->pixels.assign(static_cast<size_t>(width) * height, 0);
  // Every pass updates only its own pixels of a row, so the rows are complete after the last.
  for (int pass = 0; pass < passes; ++pass) {
    for (png_uint_32 r = 0; r < height; ++r) {
      png_read_row(png, image->pixels.data() + static_cast<size_t>(r) * width, nullptr);
    }
  }
  png_read_end(png, nullptr);
  return true;
}

}  // namespace

absl::Status EncodePng(const PngPixels& image, int compression_level, std::string* png) {
  if (image.width <= 0 || image.height <= 0 || image.data == nullptr) {
    return absl::InvalidArgumentError(
        absl::StrCat("PNG: empty image (", image.width, " x ", image.height, ")"));
  }
  if (image.channels != 1 && image.channels != 3) {
    return absl::InvalidArgumentError(
        absl::StrCat("PNG: ", image.channels, " channels; 1 (grey) or 3 (RGB) are written"));
  }
  if (image.bits != 8 && image.bits != 16) {
    return absl::InvalidArgumentError(
        absl::StrCat("PNG: ", image.bits, " bits per sample; 8 or 16 are written"));
  }
  if (compression_level < 0 || compression_level > 9) {
    return absl::InvalidArgumentError(
        absl::StrCat("PNG: compression level ", compression_level, " is not in 0..9"));
  }
  const size_t row_bytes = static_cast<size_t>(image.width) * image.channels * image.bits / 8;
  const size_t stride = image.stride_bytes == 0 ? row_bytes : image.stride_bytes;
  if (stride < row_bytes) {
    return absl::InvalidArgumentError(
        absl::StrCat("PNG: row stride ", stride, " bytes is below the row's ", row_bytes));
  }
  LibpngError error;
  WriteStructs structs;
  structs.png =
      png_create_write_struct(PNG_LIBPNG_VER_STRING, &error, OnLibpngError, IgnoreLibpngWarning);
  if (structs.png != nullptr) structs.info = png_create_info_struct(structs.png);
  if (structs.info == nullptr) return absl::ResourceExhaustedError("PNG: libpng out of memory");
  png->clear();
  if (!RunEncoder(structs.png, structs.info, image, stride, compression_level, png)) {
    return absl::InternalError(absl::StrCat("PNG: libpng: ", error.message));
  }
  return absl::OkStatus();
}

absl::Status WritePngFile(const std::string& path, const PngPixels& image, int compression_level,
                          std::string* scratch) {
  if (absl::Status encoded = EncodePng(image, compression_level, scratch); !encoded.ok()) {
    return absl::Status(encoded.code(), absl::StrCat(path, ": ", encoded.message()));
  }
  std::unique_ptr<FILE, int (*)(FILE*)> file(std::fopen(path.c_str(), "wb"), std::fclose);
  if (file == nullptr) {
    return absl::PermissionDeniedError(
        absl::StrCat("cannot write ", path, ": ", std::strerror(errno)));
  }
  const bool written =
      std::fwrite(scratch->data(), 1, scratch->size(), file.get()) == scratch->size();
  const int write_errno = errno;
  if (std::fclose(file.release()) != 0 || !written) {
    return absl::DataLossError(
        absl::StrCat("cannot write ", path, ": ", std::strerror(written ? errno : write_errno)));
  }
  return absl::OkStatus();
}

absl::StatusOr<GrayImage> ReadPngFileAsGray(const std::string& path) {
  std::unique_ptr<FILE, int (*)(FILE*)> file(std::fopen(path.c_str(), "rb"), std::fclose);
  if (file == nullptr) {
    return absl::InvalidArgumentError(
        absl::StrCat("cannot read ", path, ": ", std::strerror(errno)));
  }
  unsigned char signature[8] = {};
  if (std::fread(signature, 1, sizeof(signature), file.get()) != sizeof(signature) ||
      png_sig_cmp(signature, 0, sizeof(signature)) != 0) {
    return absl::InvalidArgumentError(absl::StrCat(path, ": not a PNG file"));
  }
  std::rewind(file.get());
  LibpngError error;
  ReadStructs structs;
  structs.png =
      png_create_read_struct(PNG_LIBPNG_VER_STRING, &error, OnLibpngError, IgnoreLibpngWarning);
  if (structs.png != nullptr) structs.info = png_create_info_struct(structs.png);
  if (structs.info == nullptr) return absl::ResourceExhaustedError("PNG: libpng out of memory");
  GrayImage image;
  const char* layout_error = nullptr;
  if (!RunGrayDecoder(structs.png, structs.info, file.get(), &image, &layout_error)) {
    return absl::InvalidArgumentError(absl::StrCat(path, ": corrupt PNG: ", error.message));
  }
  if (layout_error != nullptr) {
    return absl::InvalidArgumentError(absl::StrCat(path, ": PNG ", layout_error));
  }
  return image;
}

}  // namespace visim
