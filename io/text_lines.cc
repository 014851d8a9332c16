#include "io/text_lines.h"

#include <zlib.h>

#include <filesystem>

#include "absl/strings/str_cat.h"

namespace visim {

std::string PlainOrGzipPath(const std::string& path) {
  std::error_code error;
  if (std::filesystem::exists(path, error)) return path;
  const std::string gz = path + ".gz";
  if (std::filesystem::exists(gz, error)) return gz;
  return "";
}

bool PlainOrGzipExists(const std::string& path) { return !PlainOrGzipPath(path).empty(); }

absl::StatusOr<std::unique_ptr<TextLineReader>> TextLineReader::Open(const std::string& path) {
  const std::string found = PlainOrGzipPath(path);
  if (found.empty()) return absl::NotFoundError(absl::StrCat(path, ": cannot open file"));
  gzFile file = gzopen(found.c_str(), "rb");
  if (file == nullptr) return absl::NotFoundError(absl::StrCat(found, ": cannot open file"));
  // A larger buffer than zlib's 8 KiB: fewer reads of the file for the same decompression.
  gzbuffer(file, 1 << 17);
  return std::unique_ptr<TextLineReader>(new TextLineReader(found, file));
}

TextLineReader::~TextLineReader() { gzclose(static_cast<gzFile>(file_)); }

bool TextLineReader::Next(std::string* line) {
  if (!status_.ok()) return false;
  gzFile file = static_cast<gzFile>(file_);
  line->clear();
  char buffer[4096];
  bool read_any = false;
  // gzgets stops after a '\n' or when the buffer is full: a long line takes several calls.
  while (gzgets(file, buffer, sizeof(buffer)) != nullptr) {
    read_any = true;
    line->append(buffer);
    if (!line->empty() && line->back() == '\n') break;
  }
  int code = Z_OK;
  const char* message = gzerror(file, &code);
  if (code != Z_OK && code != Z_STREAM_END) {
    status_ = absl::DataLossError(absl::StrCat(path_, ": cannot read: ", message));
    return false;
  }
  if (!read_any) return false;
  if (!line->empty() && line->back() == '\n') line->pop_back();
  if (!line->empty() && line->back() == '\r') line->pop_back();
  return true;
}

}  // namespace visim
