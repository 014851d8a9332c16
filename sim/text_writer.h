#ifndef VISIM_SIM_TEXT_WRITER_H_
#define VISIM_SIM_TEXT_WRITER_H_

#include <cstdint>
#include <cstdio>
#include <string>

#include "absl/status/status.h"
#include "absl/strings/string_view.h"

namespace visim {

// Appends the shortest decimal text that parses back to exactly `value` (std::to_chars), e.g.
// 0.1 -> "0.1", 1e-300 -> "1e-300". Formatting is the dominant output cost, so no streams or
// printf here.
void AppendDouble(std::string* out, double value);
void AppendInt(std::string* out, int64_t value);

// A buffered text file for the output sinks: append, then Close(). Errors are sticky and
// reported by Close(), so a hot loop need not check every line.
class TextWriter {
 public:
  TextWriter() = default;
  ~TextWriter();
  TextWriter(const TextWriter&) = delete;
  TextWriter& operator=(const TextWriter&) = delete;

  absl::Status Open(const std::string& path);
  bool is_open() const { return file_ != nullptr; }

  // The line buffer; append to it, then call EndLine().
  std::string& buffer() { return buffer_; }
  void Append(absl::string_view text) { buffer_.append(text.data(), text.size()); }
  void AppendDouble(double v) { ::visim::AppendDouble(&buffer_, v); }
  void AppendInt(int64_t v) { ::visim::AppendInt(&buffer_, v); }
  void Comma() { buffer_.push_back(','); }
  void EndLine() {
    buffer_.push_back('\n');
    if (buffer_.size() >= kFlushBytes) Flush();
  }

  // Flushes and closes; the first error met while writing, if any.
  absl::Status Close();

 private:
  static constexpr size_t kFlushBytes = 1 << 20;
  void Flush();

  std::FILE* file_ = nullptr;
  std::string path_;
  std::string buffer_;
  absl::Status status_;
};

}  // namespace visim

#endif  // VISIM_SIM_TEXT_WRITER_H_
