#include "io/jpeg_file.h"

#include <cerrno>
#include <csetjmp>
#include <cstdio>
#include <cstring>
#include <memory>

#include "absl/strings/str_cat.h"
// jpeglib.h needs FILE and size_t declared first.
#include "jpeglib.h"

namespace visim {
namespace {

// libjpeg calls error_exit on a fatal error and expects it not to return: the message is kept
// and control jumps back to RunGrayDecoder's setjmp.
struct JpegError {
  jpeg_error_mgr manager;  // first member: libjpeg passes a pointer to it
  std::jmp_buf jump;
  char message[JMSG_LENGTH_MAX] = "libjpeg error";
};

void OnJpegError(j_common_ptr cinfo) {
  auto* error = reinterpret_cast<JpegError*>(cinfo->err);
  (*cinfo->err->format_message)(cinfo, error->message);
  std::longjmp(error->jump, 1);
}

// Corrupt-data warnings are tolerated, as OpenCV's reader does.
void IgnoreJpegMessage(j_common_ptr, int) {}

// The libjpeg calls; a libjpeg error longjmps back into this frame, so it holds no object with
// a destructor. Returns false on such an error.
bool RunGrayDecoder(jpeg_decompress_struct* cinfo, JpegError* error, FILE* file, GrayImage* image,
                    const char** layout_error) {
  if (setjmp(error->jump)) return false;
  jpeg_stdio_src(cinfo, file);
  jpeg_read_header(cinfo, TRUE);
  if (cinfo->num_components == 4) {
    *layout_error = "is CMYK or YCCK; grey or YCbCr JPEGs are read";
    return true;
  }
  cinfo->out_color_space = JCS_GRAYSCALE;
  jpeg_start_decompress(cinfo);
  if (cinfo->output_components != 1) {
    *layout_error = "does not decode to one channel";
    return true;
  }
  image->width = static_cast<int>(cinfo->output_width);
  image->height = static_cast<int>(cinfo->output_height);
  image->pixels.assign(static_cast<size_t>(cinfo->output_width) * cinfo->output_height, 0);
  while (cinfo->output_scanline < cinfo->output_height) {
    JSAMPROW row =
        image->pixels.data() + static_cast<size_t>(cinfo->output_scanline) * cinfo->output_width;
    jpeg_read_scanlines(cinfo, &row, 1);
  }
  jpeg_finish_decompress(cinfo);
  return true;
}

}  // namespace

absl::StatusOr<GrayImage> ReadJpegFileAsGray(const std::string& path) {
  std::unique_ptr<FILE, int (*)(FILE*)> file(std::fopen(path.c_str(), "rb"), std::fclose);
  if (file == nullptr) {
    return absl::InvalidArgumentError(
        absl::StrCat("cannot read ", path, ": ", std::strerror(errno)));
  }
  jpeg_decompress_struct cinfo;
  JpegError error;
  cinfo.err = jpeg_std_error(&error.manager);
  error.manager.error_exit = OnJpegError;
  error.manager.emit_message = IgnoreJpegMessage;
  jpeg_create_decompress(&cinfo);
  GrayImage image;
  const char* layout_error = nullptr;
  const bool decoded = RunGrayDecoder(&cinfo, &error, file.get(), &image, &layout_error);
  jpeg_destroy_decompress(&cinfo);
  if (!decoded) {
    return absl::InvalidArgumentError(absl::StrCat(path, ": corrupt JPEG: ", error.message));
  }
  if (layout_error != nullptr) {
    return absl::InvalidArgumentError(absl::StrCat(path, ": JPEG ", layout_error));
  }
  return image;
}

}  // namespace visim
