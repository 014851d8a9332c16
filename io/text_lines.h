#ifndef VISIM_IO_TEXT_LINES_H_
#define VISIM_IO_TEXT_LINES_H_

// Reading a text file line by line whether it is plain or gzip-compressed, so that visim's
// readers open the CSV files of an output written with "compression": "gzip" as they open plain
// ones. zlib reads a file that is not gzip through as it is, so one path serves both.

#include <memory>
#include <string>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"

namespace visim {

// `path` if it exists, else `path + ".gz"` if that exists (a CSV written compressed), else "".
std::string PlainOrGzipPath(const std::string& path);

// Whether PlainOrGzipPath(path) finds a file.
bool PlainOrGzipExists(const std::string& path);

// NotFound for a `path` that PlainOrGzipPath does not find: "<path>: cannot open file", or, when
// `path` or `path.gz` is a dangling link, that it is one and where it leads.
absl::Status FileNotFoundError(const std::string& path);

class TextLineReader {
 public:
  // Opens PlainOrGzipPath(path); NotFound names `path` when neither file exists.
  static absl::StatusOr<std::unique_ptr<TextLineReader>> Open(const std::string& path);
  ~TextLineReader();
  TextLineReader(const TextLineReader&) = delete;
  TextLineReader& operator=(const TextLineReader&) = delete;

  // The next line, without its "\n" or "\r\n"; false at the end of the file or on an error, which
  // status() then reports (a truncated or corrupt gzip file is DataLoss naming the file).
  bool Next(std::string* line);
  // The same as a view into the reader's buffer, valid until the next call: no copy per line.
  bool Next(absl::string_view* line);
  const absl::Status& status() const { return status_; }
  // The file being read (`path` or `path.gz`).
  const std::string& path() const { return path_; }

 private:
  TextLineReader(std::string path, void* file) : path_(std::move(path)), file_(file) {}

  // Reads more of the file into buffer_ after its unread part; false on an error.
  bool Refill();

  std::string path_;
  void* file_;  // gzFile, kept opaque so that users need not include zlib.h
  absl::Status status_;
  // Lines are cut from blocks read whole (zlib copies a plain file straight into the block).
  std::string buffer_;
  size_t begin_ = 0;  // the unread part is [begin_, end_)
  size_t end_ = 0;
  bool at_end_ = false;  // the file has no more to read
};

}  // namespace visim

#endif  // VISIM_IO_TEXT_LINES_H_
