#include "io/texture_image_file.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>

#include "absl/strings/str_cat.h"
#include "io/jpeg_file.h"
#include "io/png_file.h"

namespace visim {

absl::StatusOr<GrayImage> ReadTextureImageAsGray(const std::string& path) {
  unsigned char head[8] = {};
  {
    std::unique_ptr<FILE, int (*)(FILE*)> file(std::fopen(path.c_str(), "rb"), std::fclose);
    if (file == nullptr) {
      return absl::InvalidArgumentError(
          absl::StrCat("cannot read ", path, ": ", std::strerror(errno)));
    }
    if (std::fread(head, 1, sizeof(head), file.get()) != sizeof(head)) {
      return absl::InvalidArgumentError(absl::StrCat(path, ": too short for an image file"));
    }
  }
  static constexpr unsigned char kPng[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (std::memcmp(head, kPng, sizeof(kPng)) == 0) return ReadPngFileAsGray(path);
  if (head[0] == 0xff && head[1] == 0xd8 && head[2] == 0xff) return ReadJpegFileAsGray(path);
  return absl::InvalidArgumentError(
      absl::StrCat(path, ": not a PNG or JPEG file (texture images are read in these formats)"));
}

}  // namespace visim
