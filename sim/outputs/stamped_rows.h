#ifndef VISIM_SIM_OUTPUTS_STAMPED_ROWS_H_
#define VISIM_SIM_OUTPUTS_STAMPED_ROWS_H_

// CSV rows of an integer stamp and a fixed number of doubles, held back and written a block at a
// time, so that a block's values have their digits found together (ShortestDoubleTexts: the few
// values of one row do not fill the formatter's AVX-512 lanes). The text is what writing each
// row at once gives; only when it reaches the writer differs.

#include <charconv>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <memory>

#include "base/status_macros.h"
#include "io/shortest_double.h"
#include "io/text_writer.h"

namespace visim {

class StampedRows {
 public:
  // Rows of `columns` doubles, 1 to ShortestDoubleTexts::kCapacity.
  explicit StampedRows(size_t columns)
      : columns_(CheckedColumns(columns)),
        block_rows_(ShortestDoubleTexts::kCapacity / columns_),
        stamps_(new int64_t[block_rows_]),
        texts_(std::make_unique<ShortestDoubleTexts>()) {}

  // Adds the row "stamp,values[0],...,values[columns - 1]"; writes the block to `writer` once it
  // is full.
  void Add(int64_t stamp, const double* values, TextWriter* writer) {
    stamps_[pending_] = stamp;
    std::memcpy(texts_->values() + columns_ * pending_, values, columns_ * sizeof(double));
    if (++pending_ == block_rows_) Write(writer);
  }

  // Writes the rows held back: when the block is full, and before the writer is closed.
  void Write(TextWriter* writer) {
    texts_->Find(columns_ * pending_);
    const size_t max_row_chars =
        TextWriter::kMaxIntChars + 1 + ShortestDoublesScratchChars(columns_);
    for (size_t r = 0; r < pending_; ++r) {
      char* out = writer->BeginLine(max_row_chars);
      out = std::to_chars(out, out + TextWriter::kMaxIntChars, stamps_[r]).ptr;
      *out++ = ',';
      writer->EndLineAt(texts_->Write(columns_ * r, columns_, ',', out));
    }
    pending_ = 0;
  }

 private:
  static size_t CheckedColumns(size_t columns) {
    VISIM_CHECK(columns >= 1 && columns <= ShortestDoubleTexts::kCapacity)
        << "StampedRows of " << columns << " columns";
    return columns;
  }

  size_t columns_;
  size_t block_rows_;
  size_t pending_ = 0;
  std::unique_ptr<int64_t[]> stamps_;
  std::unique_ptr<ShortestDoubleTexts> texts_;
};

}  // namespace visim

#endif  // VISIM_SIM_OUTPUTS_STAMPED_ROWS_H_
