#ifndef VISIM_IO_JPEG_FILE_H_
#define VISIM_IO_JPEG_FILE_H_

#include <string>

#include "absl/status/statusor.h"
#include "io/gray_image.h"

namespace visim {

// Decodes a baseline or progressive JPEG (grey or YCbCr) to 8-bit grey with libjpeg's own
// colour conversion (the luma channel), as OpenCV's `imread(path, IMREAD_GRAYSCALE)` does with
// the same library. Unlike OpenCV, an EXIF orientation tag is not applied (pixels are in stored
// order), and CMYK/YCCK files are rejected. InvalidArgument naming the path for a file that is
// missing, not a JPEG or corrupt.
absl::StatusOr<GrayImage> ReadJpegFileAsGray(const std::string& path);

}  // namespace visim

#endif  // VISIM_IO_JPEG_FILE_H_
