#pragma once
// McapWriter: writes an indexed MCAP file (https://mcap.dev/spec) record by
// record. Messages go into chunks (zstd-compressed or not, each with the CRC
// of its uncompressed records); every closed chunk is followed by one Message
// Index per channel in it. close() adds Data End, the summary (Schemas,
// Channels, Statistics, Chunk Indexes), Summary Offsets and the Footer.
//
// Memory: one open chunk (about chunk_size_bytes) plus the per-chunk index
// entries kept for the summary. Every byte goes to the file as soon as its
// record is complete, so a process killed mid-recording leaves a file that
// McapReader reads up to its last complete chunk.
// Errors: each call returns an Error naming the path and what failed (e.g.
// "write ... : No space left on device"); after a failed write the writer
// refuses further calls and leaves the file as far as it got.
// Thread safety: none; one thread owns a writer.

#include <cstdint>
#include <map>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "common/core/result.hpp"
#include "common/mcap/mcap_records.hpp"

namespace farsight::mcap {

enum class Compression { kNone, kZstd };

class McapWriter {
 public:
  struct Options {
    std::string profile = "ros2";
    std::string library = "farsight-mcap";
    std::uint64_t chunk_size_bytes = 4ULL << 20;  // close a chunk past this many uncompressed bytes
    Compression compression = Compression::kZstd;
    int zstd_level = 3;  // 1 (fast) .. 19 (small)
  };

  // Creates (truncates) `path` and writes the magic and Header.
  static Result<std::unique_ptr<McapWriter>> open(const std::string& path, const Options& options);
  static Result<std::unique_ptr<McapWriter>> open(const std::string& path) { return open(path, Options{}); }

  McapWriter(const McapWriter&) = delete;
  McapWriter& operator=(const McapWriter&) = delete;
  // Closes the file if close() was not called; errors there are lost, so call close().
  ~McapWriter();

  // Registers a schema (e.g. "sensor_msgs/msg/Image", "ros2msg", its text); returns its id (>= 1).
  Result<std::uint16_t> addSchema(const std::string& name, const std::string& encoding, const std::string& data);
  // Registers a channel on a schema (0: none); returns its id. Fails for an unknown schema id.
  Result<std::uint16_t> addChannel(std::uint16_t schema_id, const std::string& topic,
                                   const std::string& message_encoding,
                                   const std::map<std::string, std::string>& metadata = {});
  // Appends one message; sequence numbers count per channel from 1.
  // Times are [ns]; a message may be older than the previous one.
  Status write(std::uint16_t channel_id, std::uint64_t log_time_ns, std::uint64_t publish_time_ns,
               std::span<const std::uint8_t> data);
  // Writes the open chunk now (e.g. before a risky operation); a no-op when it is empty.
  Status flushChunk();
  // Completes the file: last chunk, Data End, summary, Footer, magic; closes the descriptor.
  Status close();

  const std::string& path() const { return path_; }
  std::uint64_t bytesWritten() const { return offset_; }
  const Statistics& statistics() const { return stats_; }

 private:
  McapWriter(std::string path, int fd, Options options);
  Status writeBytes(std::span<const std::uint8_t> bytes);
  Error failure(const std::string& what);

  std::string path_;
  int fd_ = -1;
  Options options_;
  bool failed_ = false;
  bool closed_ = false;
  std::uint64_t offset_ = 0;
  std::uint32_t data_crc_ = 0;

  std::vector<Schema> schemas_;
  std::vector<Channel> channels_;  // index = id - 1
  std::vector<std::uint32_t> sequences_;
  Statistics stats_;
  std::vector<ChunkIndex> chunk_indexes_;

  // The open chunk: its uncompressed records and the message offsets per channel.
  std::vector<std::uint8_t> chunk_;
  std::map<std::uint16_t, std::vector<std::pair<std::uint64_t, std::uint64_t>>> chunk_index_;
  std::uint64_t chunk_start_ = 0;
  std::uint64_t chunk_end_ = 0;
  bool chunk_has_messages_ = false;
  std::vector<std::uint8_t> scratch_;  // compressed chunk, reused
};

}  // namespace farsight::mcap
