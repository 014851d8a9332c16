#ifndef VISIM_SIM_OUTPUTS_BAG_WRITER_H_
#define VISIM_SIM_OUTPUTS_BAG_WRITER_H_

// A streaming writer of ROS 1 bags (format 2.0: chunks, per-chunk index records, connection and
// chunk-info records at the end), for ROS messages serialised with Debian's roscpp
// serialization headers, chunks compressed with roslz4 or bzip2.
//
// Why not librosbag_storage's rosbag::Bag: it seeks to the end of the file before every message
// (an fstat, lseek and read per message), which made a tum_corridor bag 8x dearer to write than
// the EuRoC folder. Here a message is serialised straight into the chunk buffer and the file
// sees one write per chunk.
//
// Memory: the chunk buffer (about one chunk), its compressed copy, the chunk's index entries,
// and per finished chunk one small chunk-info entry (~40 bytes + 8 per connection): flat in
// the run's length up to that last item, a few bytes per MB written.
//
// Errors are sticky: a failed write is kept, later calls do nothing, Close() reports it.

#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "ros/message_traits.h"
#include "ros/serialization.h"

namespace visim {

class BagWriter {
 public:
  enum class Compression { kNone, kLz4, kBz2 };

  // Creates (or truncates) `path`.
  static absl::StatusOr<std::unique_ptr<BagWriter>> Create(const std::string& path,
                                                           Compression compression,
                                                           size_t chunk_bytes);
  ~BagWriter();
  BagWriter(const BagWriter&) = delete;
  BagWriter& operator=(const BagWriter&) = delete;

  // A topic with one message type; the returned id is for Write.
  template <typename Message>
  uint32_t AddConnection(const std::string& topic) {
    return AddConnection(topic, ros::message_traits::datatype<Message>(),
                         ros::message_traits::md5sum<Message>(),
                         ros::message_traits::definition<Message>());
  }

  // Appends one message, stamped `sec`/`nsec` (the record time); `connection` from
  // AddConnection with the same Message type.
  template <typename Message>
  void Write(uint32_t connection, uint32_t sec, uint32_t nsec, const Message& message) {
    if (!status_.ok()) return;
    const uint32_t size = ros::serialization::serializationLength(message);
    uint8_t* data = BeginMessage(connection, sec, nsec, size);
    ros::serialization::OStream stream(data, size);
    ros::serialization::serialize(stream, message);
    EndMessage();
  }

  // Writes the last chunk, the index and the header; the first error met, if any.
  absl::Status Close();
  const absl::Status& status() const { return status_; }

 private:
  struct Connection {
    std::string topic, datatype, md5sum, definition;
    bool written = false;  // its record is in a chunk already
  };
  struct IndexEntry {
    uint32_t sec, nsec, offset;
  };
  struct ChunkInfo {
    uint64_t position;
    uint32_t start_sec, start_nsec, end_sec, end_nsec;
    std::vector<std::pair<uint32_t, uint32_t>> counts;  // connection, messages
  };

  BagWriter(std::FILE* file, std::string path, Compression compression, size_t chunk_bytes);
  uint32_t AddConnection(const std::string& topic, const char* datatype, const char* md5sum,
                         const char* definition);
  uint8_t* BeginMessage(uint32_t connection, uint32_t sec, uint32_t nsec, uint32_t size);
  void EndMessage();
  void FinishChunk();
  void WriteBytes(const void* data, size_t size);
  void WriteBagHeader(uint64_t index_position);
  void Fail(const std::string& what);

  std::FILE* file_;
  std::string path_;
  Compression compression_;
  size_t chunk_bytes_;
  absl::Status status_;
  uint64_t position_ = 0;  // bytes written to the file so far
  std::vector<Connection> connections_;
  std::vector<uint8_t> chunk_;                        // the open chunk, uncompressed
  std::vector<uint8_t> compressed_;                   // reused for every chunk
  std::vector<std::vector<IndexEntry>> chunk_index_;  // per connection, the open chunk's
  bool chunk_has_time_ = false;
  uint64_t chunk_start_ = 0, chunk_end_ = 0;  // sec << 32 | nsec
  std::vector<ChunkInfo> chunks_;
  std::vector<uint8_t> scratch_;  // record headers outside the chunk
};

}  // namespace visim

#endif  // VISIM_SIM_OUTPUTS_BAG_WRITER_H_
