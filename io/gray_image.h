#ifndef VISIM_IO_GRAY_IMAGE_H_
#define VISIM_IO_GRAY_IMAGE_H_

#include <cstdint>
#include <vector>

namespace visim {

// An 8-bit grey image as decoded from a file: rows top to bottom, no padding between them.
struct GrayImage {
  int width = 0;
  int height = 0;
  std::vector<uint8_t> pixels;  // width * height
};

}  // namespace visim

#endif  // VISIM_IO_GRAY_IMAGE_H_
