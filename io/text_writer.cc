#include "io/text_writer.h"

#include <cerrno>
#include <charconv>
#include <cstring>
#include <vector>

#include "absl/strings/str_cat.h"
#include "zlib.h"

namespace visim {

void AppendDouble(std::string* out, double value) {
  char buffer[kShortestDoubleScratchChars];
  out->append(buffer, WriteShortestDouble(value, buffer));
}

std::string DoubleText(double value) {
  std::string text;
  AppendDouble(&text, value);
  return text;
}

void AppendInt(std::string* out, int64_t value) {
  char buffer[24];
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), value);
  out->append(buffer, result.ptr);
}

struct TextWriter::Deflater {
  z_stream stream{};
  std::vector<unsigned char> out = std::vector<unsigned char>(1 << 18);
  ~Deflater() { deflateEnd(&stream); }
};

TextWriter::TextWriter() = default;

TextWriter::~TextWriter() {
  if (file_ != nullptr) std::fclose(file_);
}

absl::Status TextWriter::Open(const std::string& path, TextCompression compression) {
  path_ = path;
  deflater_.reset();
  if (compression.gzip) {
    if (compression.level < 1 || compression.level > 9) {
      return absl::InvalidArgumentError(
          absl::StrCat(path, ": gzip level ", compression.level, " is not in [1, 9]"));
    }
    auto deflater = std::make_unique<Deflater>();
    // windowBits 15 + 16: a gzip wrapper; memLevel 8 is zlib's default.
    if (deflateInit2(&deflater->stream, compression.level, Z_DEFLATED, 15 + 16, 8,
                     Z_DEFAULT_STRATEGY) != Z_OK) {
      return absl::InternalError(absl::StrCat(path, ": zlib deflateInit2 failed"));
    }
    deflater_ = std::move(deflater);
  }
  file_ = std::fopen(path.c_str(), "wb");
  if (file_ == nullptr) {
    return absl::FailedPreconditionError(
        absl::StrCat(path, ": cannot create: ", std::strerror(errno)));
  }
  if (capacity_ == 0) {
    capacity_ = kFlushBytes + 64 * 1024;
    buffer_.reset(new char[capacity_]);
  }
  used_ = 0;
  return absl::OkStatus();
}

void TextWriter::SetWriteError(const char* what) {
  if (status_.ok()) {
    status_ = absl::DataLossError(absl::StrCat(path_, ": ", what, ": ", std::strerror(errno)));
  }
}

void TextWriter::WriteRaw(const char* data, size_t size) {
  if (std::fwrite(data, 1, size, file_) != size) SetWriteError("write failed");
}

void TextWriter::Emit(const char* data, size_t size) {
  if (file_ == nullptr || !status_.ok() || size == 0) return;
  if (deflater_ == nullptr) return WriteRaw(data, size);
  z_stream& z = deflater_->stream;
  z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(data));
  z.avail_in = static_cast<uInt>(size);
  while (z.avail_in > 0 && status_.ok()) {
    z.next_out = deflater_->out.data();
    z.avail_out = static_cast<uInt>(deflater_->out.size());
    if (deflate(&z, Z_NO_FLUSH) == Z_STREAM_ERROR) {
      status_ = absl::InternalError(absl::StrCat(path_, ": zlib deflate failed"));
      return;
    }
    WriteRaw(reinterpret_cast<const char*>(deflater_->out.data()),
             deflater_->out.size() - z.avail_out);
  }
}

void TextWriter::Flush() {
  Emit(buffer_.get(), used_);
  used_ = 0;
}

void TextWriter::WriteThrough(absl::string_view text) { Emit(text.data(), text.size()); }

absl::Status TextWriter::Close() {
  if (file_ == nullptr) return status_;
  Flush();
  if (deflater_ != nullptr && status_.ok()) {
    z_stream& z = deflater_->stream;
    z.next_in = nullptr;
    z.avail_in = 0;
    int result = Z_OK;
    while (result == Z_OK && status_.ok()) {
      z.next_out = deflater_->out.data();
      z.avail_out = static_cast<uInt>(deflater_->out.size());
      result = deflate(&z, Z_FINISH);
      if (result != Z_OK && result != Z_STREAM_END) {
        status_ = absl::InternalError(absl::StrCat(path_, ": zlib deflate failed to finish"));
        break;
      }
      WriteRaw(reinterpret_cast<const char*>(deflater_->out.data()),
               deflater_->out.size() - z.avail_out);
    }
  }
  deflater_.reset();
  if (std::fclose(file_) != 0) SetWriteError("close failed");
  file_ = nullptr;
  return status_;
}

}  // namespace visim
