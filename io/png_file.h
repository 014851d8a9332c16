#ifndef VISIM_IO_PNG_FILE_H_
#define VISIM_IO_PNG_FILE_H_

#include <cstddef>
#include <string>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "io/gray_image.h"

namespace visim {

// Pixels to encode as PNG, not owned. 16-bit samples are in the machine's byte order (PNG
// stores them big-endian; the encoder swaps).
struct PngPixels {
  int width = 0;
  int height = 0;
  int channels = 1;  // 1: grey, 3: R, G, B
  int bits = 8;      // bits per sample: 8 or 16
  const void* data = nullptr;
  size_t stride_bytes = 0;  // bytes from one row to the next; 0: width * channels * bits / 8
};

// Encodes `image` as a PNG (zlib `compression_level` 0 none .. 9 smallest, libpng's adaptive
// row filters, zlib's default strategy) into `*png`, replacing its content; the string's
// capacity is reused, so a caller encoding frame after frame does not allocate per frame. Equal
// pixels give equal bytes, and the same bytes as OpenCV's imwrite with IMWRITE_PNG_COMPRESSION
// at the same level.
// InvalidArgument for a layout PNG cannot hold or a level outside 0..9.
absl::Status EncodePng(const PngPixels& image, int compression_level, std::string* png);

// EncodePng, then writes the bytes to `path` (created or truncated). `scratch` holds the
// encoded bytes between calls. Errors name the path.
absl::Status WritePngFile(const std::string& path, const PngPixels& image, int compression_level,
                          std::string* scratch);

// Decodes any PNG (grey, grey + alpha, RGB, RGBA or palette; 1 to 16 bits; interlaced or not) to
// 8-bit grey with the same libpng transforms as OpenCV's `imread(path, IMREAD_GRAYSCALE)`:
// alpha dropped, 16-bit samples reduced to their high byte, colour to
// grey = 0.299 R + 0.587 G + 0.114 B, so a texture decodes to the pixels it did through OpenCV.
// InvalidArgument naming the path for a file that is missing, not a PNG or corrupt.
absl::StatusOr<GrayImage> ReadPngFileAsGray(const std::string& path);

}  // namespace visim

#endif  // VISIM_IO_PNG_FILE_H_
