#ifndef VISIM_IO_TEXTURE_IMAGE_FILE_H_
#define VISIM_IO_TEXTURE_IMAGE_FILE_H_

#include <string>

#include "absl/status/statusor.h"
#include "io/gray_image.h"

namespace visim {

// Reads a texture image, PNG or JPEG (told apart by the file's first bytes, not its name), as
// 8-bit grey: see ReadPngFileAsGray and ReadJpegFileAsGray. InvalidArgument naming the path for
// any other format.
absl::StatusOr<GrayImage> ReadTextureImageAsGray(const std::string& path);

}  // namespace visim

#endif  // VISIM_IO_TEXTURE_IMAGE_FILE_H_
