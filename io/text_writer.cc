#include "io/text_writer.h"

#include <cerrno>
#include <charconv>
#include <cstring>

#include "absl/strings/str_cat.h"

namespace visim {

void AppendDouble(std::string* out, double value) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), value);
  out->append(buffer, result.ptr);
}

void AppendInt(std::string* out, int64_t value) {
  char buffer[24];
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), value);
  out->append(buffer, result.ptr);
}

TextWriter::~TextWriter() {
  if (file_ != nullptr) std::fclose(file_);
}

absl::Status TextWriter::Open(const std::string& path) {
  path_ = path;
  file_ = std::fopen(path.c_str(), "wb");
  if (file_ == nullptr) {
    return absl::FailedPreconditionError(
        absl::StrCat(path, ": cannot create: ", std::strerror(errno)));
  }
  buffer_.resize(kFlushBytes + 64 * 1024);
  used_ = 0;
  return absl::OkStatus();
}

void TextWriter::Flush() {
  if (file_ != nullptr && status_.ok() && used_ > 0) {
    if (std::fwrite(buffer_.data(), 1, used_, file_) != used_) {
      status_ = absl::DataLossError(absl::StrCat(path_, ": write failed: ", std::strerror(errno)));
    }
  }
  used_ = 0;
}

void TextWriter::WriteThrough(absl::string_view text) {
  if (file_ != nullptr && status_.ok() &&
      std::fwrite(text.data(), 1, text.size(), file_) != text.size()) {
    status_ = absl::DataLossError(absl::StrCat(path_, ": write failed: ", std::strerror(errno)));
  }
}

absl::Status TextWriter::Close() {
  if (file_ == nullptr) return status_;
  Flush();
  if (std::fclose(file_) != 0 && status_.ok()) {
    status_ = absl::DataLossError(absl::StrCat(path_, ": close failed: ", std::strerror(errno)));
  }
  file_ = nullptr;
  return status_;
}

}  // namespace visim
