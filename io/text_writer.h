#ifndef VISIM_IO_TEXT_WRITER_H_
#define VISIM_IO_TEXT_WRITER_H_

#include <charconv>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>

#include "absl/status/status.h"
#include "absl/strings/string_view.h"
#include "io/shortest_double.h"

namespace visim {

// Appends the shortest decimal text that parses back to exactly `value`, the same characters as
// std::to_chars (WriteShortestDouble), e.g. 0.1 -> "0.1", 1e-300 -> "1e-300". Formatting is the
// dominant output cost, so no streams or printf here.
void AppendDouble(std::string* out, double value);
void AppendInt(std::string* out, int64_t value);
// The same text as a string.
std::string DoubleText(double value);

// How a TextWriter stores its text: as is, or as one gzip member (RFC 1952, zlib's deflate at
// `level` 1-9; no name or time in the header, so equal text gives equal bytes), which gzip,
// pandas.read_csv and numpy.loadtxt open directly.
struct TextCompression {
  bool gzip = false;
  int level = 1;
};

// A buffered text file for the output sinks: append, then Close(). Numbers are formatted
// straight into the buffer (formatting is the dominant output cost, so no std::string or stream
// in between). Errors are sticky and reported by Close(), so a hot loop need not check every line.
class TextWriter {
 public:
  TextWriter();
  ~TextWriter();
  TextWriter(const TextWriter&) = delete;
  TextWriter& operator=(const TextWriter&) = delete;

  // Creates `path` (the caller names it, e.g. with ".gz" when compressing).
  absl::Status Open(const std::string& path, TextCompression compression = {});
  bool is_open() const { return file_ != nullptr; }

  void Append(absl::string_view text) {
    if (used_ + text.size() > capacity_) Flush();
    if (text.size() > capacity_) return WriteThrough(text);
    std::memcpy(buffer_.get() + used_, text.data(), text.size());
    used_ += text.size();
  }
  void AppendDouble(double v) {
    Reserve(kShortestDoubleScratchChars);
    used_ = WriteShortestDouble(v, buffer_.get() + used_) - buffer_.get();
  }
  // values[0..n) with `separator` between them (WriteShortestDoubles), up to kDoublesPerCall
  // values a call.
  void AppendDoubles(const double* values, size_t n, char separator = ',') {
    AppendInCalls(n, separator, [&](size_t i, size_t count, char* out) {
      return WriteShortestDoubles(values + i, count, separator, out);
    });
  }
  // Values [first, first + count) of `texts` (found together, ShortestDoubleTexts::Find), as
  // AppendDoubles writes them.
  void AppendDoubles(const ShortestDoubleTexts& texts, size_t first, size_t count,
                     char separator = ',') {
    AppendInCalls(count, separator, [&](size_t i, size_t n, char* out) {
      return texts.Write(first + i, n, separator, out);
    });
  }
  void AppendInt(int64_t v) {
    Reserve(kMaxIntChars);
    used_ = std::to_chars(buffer_.get() + used_, buffer_.get() + capacity_, v).ptr - buffer_.get();
  }
  void Comma() { Char(','); }
  void Char(char c) {
    Reserve(1);
    buffer_[used_++] = c;
  }
  void EndLine() {
    Char('\n');
    if (used_ >= kFlushBytes) Flush();
  }

  // A line written straight into the buffer, for rows of small fixed parts (one room check a row
  // instead of one a part): write at most `max_chars` characters from the pointer returned, then
  // EndLineAt(the end of them) adds the newline.
  char* BeginLine(size_t max_chars) {
    Reserve(max_chars + 1);
    return buffer_.get() + used_;
  }
  void EndLineAt(char* end) {
    *end++ = '\n';
    used_ = end - buffer_.get();
    if (used_ >= kFlushBytes) Flush();
  }
  static constexpr size_t kMaxIntChars = 20;  // "-9223372036854775808"

  // Flushes and closes; the first error met while writing, if any.
  absl::Status Close();

 private:
  static constexpr size_t kFlushBytes = 1 << 20;
  static constexpr size_t kDoublesPerCall = 64;  // so one call's scratch fits the buffer's slack
  void Reserve(size_t n) {
    if (used_ + n > capacity_) Flush();
  }
  // n values with `separator` between them, written by write(i, count, out) (values i..i + count,
  // returning the end of their text) in calls of up to kDoublesPerCall values.
  template <typename Write>
  void AppendInCalls(size_t n, char separator, Write&& write) {
    for (size_t i = 0; i < n; i += kDoublesPerCall) {
      const size_t count = n - i < kDoublesPerCall ? n - i : kDoublesPerCall;
      if (i > 0) Char(separator);
      Reserve(ShortestDoublesScratchChars(count));
      used_ = write(i, count, buffer_.get() + used_) - buffer_.get();
    }
  }
  void Flush();
  void WriteThrough(absl::string_view text);
  // Writes `size` bytes of text to the file, through the compressor when there is one.
  void Emit(const char* data, size_t size);
  void WriteRaw(const char* data, size_t size);
  void SetWriteError(const char* what);

  struct Deflater;  // zlib's stream, only with gzip
  std::unique_ptr<Deflater> deflater_;
  std::FILE* file_ = nullptr;
  std::string path_;
  // Not zero-filled: only the first used_ bytes are ever read.
  std::unique_ptr<char[]> buffer_;
  size_t capacity_ = 0;
  size_t used_ = 0;
  absl::Status status_;
};

}  // namespace visim

#endif  // VISIM_IO_TEXT_WRITER_H_
