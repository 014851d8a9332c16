#include "sim/outputs/bag_writer.h"

#include <bzlib.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

#include "absl/strings/str_cat.h"
#include "roslz4/lz4s.h"

namespace visim {
namespace {

// The bag format 2.0: a magic line, a fixed-size bag header record (rewritten at the end with
// the index position), chunk records each followed by its index records, then the connection
// and chunk-info records. A record is <u32 header length><header><u32 data length><data>; a
// header is a list of <u32 length>name=value fields; integers are little-endian.
constexpr char kMagic[] = "#ROSBAG V2.0\n";
constexpr size_t kMagicBytes = sizeof(kMagic) - 1;
constexpr size_t kBagHeaderRecordBytes = 4096;  // padded, as rosbag does, so it can be rewritten
constexpr uint8_t kOpMessageData = 0x02;
constexpr uint8_t kOpBagHeader = 0x03;
constexpr uint8_t kOpIndexData = 0x04;
constexpr uint8_t kOpChunk = 0x05;
constexpr uint8_t kOpChunkInfo = 0x06;
constexpr uint8_t kOpConnection = 0x07;
constexpr int kLz4BlockSizeId = 6;  // 1 MiB blocks, rosbag's choice
constexpr int kBz2BlockSize100k = 9;
constexpr int kBz2WorkFactor = 30;

static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__, "the bag format is little-endian");

void Append(std::vector<uint8_t>* out, const void* data, size_t size) {
  const auto* bytes = static_cast<const uint8_t*>(data);
  out->insert(out->end(), bytes, bytes + size);
}
template <typename T>
void AppendValue(std::vector<uint8_t>* out, T value) {
  Append(out, &value, sizeof(value));
}
void AppendField(std::vector<uint8_t>* out, const char* name, const void* value, size_t size) {
  const size_t name_size = std::strlen(name);
  AppendValue<uint32_t>(out, static_cast<uint32_t>(name_size + 1 + size));
  Append(out, name, name_size);
  out->push_back('=');
  Append(out, value, size);
}
template <typename T>
void AppendFieldValue(std::vector<uint8_t>* out, const char* name, T value) {
  AppendField(out, name, &value, sizeof(value));
}
void AppendFieldText(std::vector<uint8_t>* out, const char* name, const std::string& text) {
  AppendField(out, name, text.data(), text.size());
}
uint64_t RosTime(uint32_t sec, uint32_t nsec) {
  return static_cast<uint64_t>(nsec) << 32 | sec;  // sec first in the file's byte order
}
uint64_t Order(uint32_t sec, uint32_t nsec) { return static_cast<uint64_t>(sec) << 32 | nsec; }

// Header fields of a message data record: op, conn, time.
constexpr uint32_t kMessageHeaderBytes = (4 + 3 + 1) + (4 + 5 + 4) + (4 + 5 + 8);

// One complete record from its header fields (already in `header`) and data.
void AppendRecord(std::vector<uint8_t>* out, const std::vector<uint8_t>& header, const void* data,
                  size_t data_size) {
  AppendValue<uint32_t>(out, static_cast<uint32_t>(header.size()));
  Append(out, header.data(), header.size());
  AppendValue<uint32_t>(out, static_cast<uint32_t>(data_size));
  Append(out, data, data_size);
}

void AppendConnectionRecord(std::vector<uint8_t>* out, uint32_t id, const std::string& topic,
                            const std::string& datatype, const std::string& md5sum,
                            const std::string& definition) {
  std::vector<uint8_t> header, data;
  AppendFieldValue<uint8_t>(&header, "op", kOpConnection);
  AppendFieldValue<uint32_t>(&header, "conn", id);
  AppendFieldText(&header, "topic", topic);
  AppendFieldText(&data, "topic", topic);
  AppendFieldText(&data, "type", datatype);
  AppendFieldText(&data, "md5sum", md5sum);
  AppendFieldText(&data, "message_definition", definition);
  AppendRecord(out, header, data.data(), data.size());
}

const char* CompressionName(BagWriter::Compression c) {
  switch (c) {
    case BagWriter::Compression::kLz4:
      return "lz4";
    case BagWriter::Compression::kBz2:
      return "bz2";
    case BagWriter::Compression::kNone:
      break;
  }
  return "none";
}

}  // namespace

absl::StatusOr<std::unique_ptr<BagWriter>> BagWriter::Create(const std::string& path,
                                                             Compression compression,
                                                             size_t chunk_bytes) {
  std::FILE* file = std::fopen(path.c_str(), "wb");
  if (file == nullptr) {
    return absl::FailedPreconditionError(
        absl::StrCat(path, ": cannot open: ", std::strerror(errno)));
  }
  std::unique_ptr<BagWriter> writer(new BagWriter(file, path, compression, chunk_bytes));
  writer->WriteBytes(kMagic, kMagicBytes);
  writer->WriteBagHeader(0);  // rewritten by Close with the index position
  if (!writer->status_.ok()) return writer->status_;
  return writer;
}

BagWriter::BagWriter(std::FILE* file, std::string path, Compression compression, size_t chunk_bytes)
    : file_(file), path_(std::move(path)), compression_(compression), chunk_bytes_(chunk_bytes) {
  chunk_.reserve(chunk_bytes_ + (64 << 10));
}

BagWriter::~BagWriter() {
  if (file_ != nullptr) std::fclose(file_);  // unfinished: a failed run's staging folder
}

uint32_t BagWriter::AddConnection(const std::string& topic, const char* datatype,
                                  const char* md5sum, const char* definition) {
  connections_.push_back({topic, datatype, md5sum, definition});
  chunk_index_.emplace_back();
  return static_cast<uint32_t>(connections_.size() - 1);
}

uint8_t* BagWriter::BeginMessage(uint32_t connection, uint32_t sec, uint32_t nsec, uint32_t size) {
  Connection& c = connections_[connection];
  if (!c.written) {  // rosbag's layout: the record also precedes the first message, in its chunk
    AppendConnectionRecord(&chunk_, connection, c.topic, c.datatype, c.md5sum, c.definition);
    c.written = true;
  }
  const size_t offset = chunk_.size();
  chunk_index_[connection].push_back({sec, nsec, static_cast<uint32_t>(offset)});
  const uint64_t order = Order(sec, nsec);
  if (!chunk_has_time_ || order < chunk_start_) chunk_start_ = order;
  if (!chunk_has_time_ || order > chunk_end_) chunk_end_ = order;
  chunk_has_time_ = true;

  chunk_.resize(offset + 4 + kMessageHeaderBytes + 4 + size);
  uint8_t* p = chunk_.data() + offset;
  const auto put = [&p](const void* data, size_t n) {
    std::memcpy(p, data, n);
    p += n;
  };
  const auto put_u32 = [&put](uint32_t v) { put(&v, 4); };
  put_u32(kMessageHeaderBytes);
  put_u32(4);
  put("op=", 3);
  put(&kOpMessageData, 1);
  put_u32(9);
  put("conn=", 5);
  put_u32(connection);
  put_u32(13);
  put("time=", 5);
  const uint64_t time = RosTime(sec, nsec);
  put(&time, 8);
  put_u32(size);
  return p;
}

void BagWriter::EndMessage() {
  if (chunk_.size() >= chunk_bytes_) FinishChunk();
}

void BagWriter::FinishChunk() {
  if (chunk_.empty() || !status_.ok()) return;
  const uint8_t* data = chunk_.data();
  size_t data_size = chunk_.size();
  if (compression_ == Compression::kLz4) {
    compressed_.resize(chunk_.size() + chunk_.size() / 128 + 1024);
    for (;;) {
      unsigned int out_size = static_cast<unsigned int>(compressed_.size());
      const int rc = roslz4_buffToBuffCompress(
          reinterpret_cast<char*>(chunk_.data()), static_cast<unsigned int>(chunk_.size()),
          reinterpret_cast<char*>(compressed_.data()), &out_size, kLz4BlockSizeId);
      if (rc == ROSLZ4_OUTPUT_SMALL) {
        compressed_.resize(2 * compressed_.size());
        continue;
      }
      if (rc != ROSLZ4_OK) return Fail(absl::StrCat("lz4 compression failed (", rc, ")"));
      data_size = out_size;
      break;
    }
    data = compressed_.data();
  } else if (compression_ == Compression::kBz2) {
    compressed_.resize(chunk_.size() + chunk_.size() / 100 + 1024);
    unsigned int out_size = static_cast<unsigned int>(compressed_.size());
    const int rc = BZ2_bzBuffToBuffCompress(reinterpret_cast<char*>(compressed_.data()), &out_size,
                                            reinterpret_cast<char*>(chunk_.data()),
                                            static_cast<unsigned int>(chunk_.size()),
                                            kBz2BlockSize100k, 0, kBz2WorkFactor);
    if (rc != BZ_OK) return Fail(absl::StrCat("bz2 compression failed (", rc, ")"));
    data_size = out_size;
    data = compressed_.data();
  }

  ChunkInfo info;
  info.position = position_;
  info.start_sec = static_cast<uint32_t>(chunk_start_ >> 32);
  info.start_nsec = static_cast<uint32_t>(chunk_start_);
  info.end_sec = static_cast<uint32_t>(chunk_end_ >> 32);
  info.end_nsec = static_cast<uint32_t>(chunk_end_);

  std::vector<uint8_t> header;
  AppendFieldValue<uint8_t>(&header, "op", kOpChunk);
  AppendFieldText(&header, "compression", CompressionName(compression_));
  AppendFieldValue<uint32_t>(&header, "size", static_cast<uint32_t>(chunk_.size()));
  scratch_.clear();
  AppendValue<uint32_t>(&scratch_, static_cast<uint32_t>(header.size()));
  Append(&scratch_, header.data(), header.size());
  AppendValue<uint32_t>(&scratch_, static_cast<uint32_t>(data_size));
  WriteBytes(scratch_.data(), scratch_.size());
  WriteBytes(data, data_size);

  // One index record per connection in the chunk: (time, offset in the uncompressed chunk).
  scratch_.clear();
  for (uint32_t id = 0; id < chunk_index_.size(); ++id) {
    std::vector<IndexEntry>& entries = chunk_index_[id];
    if (entries.empty()) continue;
    header.clear();
    AppendFieldValue<uint8_t>(&header, "op", kOpIndexData);
    AppendFieldValue<uint32_t>(&header, "ver", 1);
    AppendFieldValue<uint32_t>(&header, "conn", id);
    AppendFieldValue<uint32_t>(&header, "count", static_cast<uint32_t>(entries.size()));
    AppendValue<uint32_t>(&scratch_, static_cast<uint32_t>(header.size()));
    Append(&scratch_, header.data(), header.size());
    AppendValue<uint32_t>(&scratch_, static_cast<uint32_t>(entries.size() * 12));
    for (const IndexEntry& e : entries) {
      AppendValue<uint64_t>(&scratch_, RosTime(e.sec, e.nsec));
      AppendValue<uint32_t>(&scratch_, e.offset);
    }
    info.counts.emplace_back(id, static_cast<uint32_t>(entries.size()));
    entries.clear();
  }
  WriteBytes(scratch_.data(), scratch_.size());
  chunks_.push_back(std::move(info));
  chunk_.clear();
  chunk_has_time_ = false;
}

absl::Status BagWriter::Close() {
  if (file_ == nullptr) return status_;
  FinishChunk();
  const uint64_t index_position = position_;
  scratch_.clear();
  for (uint32_t id = 0; id < connections_.size(); ++id) {
    const Connection& c = connections_[id];
    if (!c.written) continue;  // never used: not in the bag
    AppendConnectionRecord(&scratch_, id, c.topic, c.datatype, c.md5sum, c.definition);
  }
  for (const ChunkInfo& info : chunks_) {
    std::vector<uint8_t> header, data;
    AppendFieldValue<uint8_t>(&header, "op", kOpChunkInfo);
    AppendFieldValue<uint32_t>(&header, "ver", 1);
    AppendFieldValue<uint64_t>(&header, "chunk_pos", info.position);
    AppendFieldValue<uint64_t>(&header, "start_time", RosTime(info.start_sec, info.start_nsec));
    AppendFieldValue<uint64_t>(&header, "end_time", RosTime(info.end_sec, info.end_nsec));
    AppendFieldValue<uint32_t>(&header, "count", static_cast<uint32_t>(info.counts.size()));
    for (const auto& [id, count] : info.counts) {
      AppendValue<uint32_t>(&data, id);
      AppendValue<uint32_t>(&data, count);
    }
    AppendRecord(&scratch_, header, data.data(), data.size());
  }
  WriteBytes(scratch_.data(), scratch_.size());
  if (status_.ok() && std::fseek(file_, kMagicBytes, SEEK_SET) != 0) {
    Fail(absl::StrCat("seek: ", std::strerror(errno)));
  }
  WriteBagHeader(index_position);
  if (status_.ok() && std::fflush(file_) != 0) Fail(std::strerror(errno));
  const int closed = std::fclose(file_);
  file_ = nullptr;
  if (status_.ok() && closed != 0) Fail(std::strerror(errno));
  return status_;
}

void BagWriter::WriteBagHeader(uint64_t index_position) {
  uint32_t connections = 0;
  for (const Connection& c : connections_) connections += c.written ? 1 : 0;
  std::vector<uint8_t> header;
  AppendFieldValue<uint8_t>(&header, "op", kOpBagHeader);
  AppendFieldValue<uint64_t>(&header, "index_pos", index_position);
  AppendFieldValue<uint32_t>(&header, "conn_count", connections);
  AppendFieldValue<uint32_t>(&header, "chunk_count", static_cast<uint32_t>(chunks_.size()));
  const std::vector<uint8_t> padding(kBagHeaderRecordBytes - 8 - header.size(), ' ');
  scratch_.clear();
  AppendRecord(&scratch_, header, padding.data(), padding.size());
  WriteBytes(scratch_.data(), scratch_.size());
}

void BagWriter::WriteBytes(const void* data, size_t size) {
  if (!status_.ok() || size == 0) return;
  if (std::fwrite(data, 1, size, file_) != size) {
    return Fail(absl::StrCat("writing: ", std::strerror(errno)));
  }
  position_ += size;
}

void BagWriter::Fail(const std::string& what) {
  if (status_.ok()) status_ = absl::InternalError(absl::StrCat(path_, ": ", what));
}

}  // namespace visim
