#pragma once
// McapReader: reads an MCAP file (https://mcap.dev/spec) written by
// McapWriter or any other conforming writer.
//
// open() checks the magic and Header, then reads the Footer and the summary
// (Schemas, Channels, Statistics, Chunk Indexes) when present and intact; the
// message calls then seek to just the chunks a query needs. A file without a
// usable summary (cut short by SIGKILL or power loss, or a summary whose CRC
// fails) is scanned from the start instead: every complete chunk is kept, a
// truncated trailing record is skipped, and report() says what was lost.
// Errors name the record and its offset: bad magic, a record length past the
// end, a chunk CRC mismatch, an unknown compression.
// Memory: one decompressed chunk at a time in file order; in log-time order,
// the chunks whose time ranges overlap.
// Thread safety: after open(), every method is const and reads with pread(),
// so several threads may iterate one reader at once.

#include <cstdint>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <set>
#include <span>
#include <string>
#include <vector>

#include "common/core/result.hpp"
#include "common/mcap/mcap_records.hpp"

namespace farsight::mcap {

// One message as iterated; `channel` and `data` are valid during the callback only.
struct MessageView {
  const Channel& channel;
  std::uint32_t sequence;
  std::uint64_t log_time_ns;
  std::uint64_t publish_time_ns;
  std::span<const std::uint8_t> data;
};

// An owned copy of a message (readMessages()).
struct Message {
  std::uint16_t channel_id = 0;
  std::uint32_t sequence = 0;
  std::uint64_t log_time_ns = 0;
  std::uint64_t publish_time_ns = 0;
  std::vector<std::uint8_t> data;
};

enum class ReadOrder { kLogTime, kFile };

struct ReadOptions {
  std::vector<std::string> topics;  // empty: every topic
  std::uint64_t start_time_ns = 0;  // inclusive [ns] on log time
  std::uint64_t end_time_ns = std::numeric_limits<std::uint64_t>::max();  // inclusive [ns]
  ReadOrder order = ReadOrder::kLogTime;  // ties keep file order
};

// How open() read the file and what it could not read.
struct ReadReport {
  bool summary_used = false;          // indexes came from the summary section
  std::vector<std::string> problems;  // each names the record and offset, and what was skipped
  std::uint64_t file_size = 0;
  std::uint64_t readable_end = 0;  // end of the last record read (file_size when nothing was lost)
  std::uint64_t bytesLost() const { return file_size - readable_end; }
};

class McapReader {
 public:
  static Result<std::unique_ptr<McapReader>> open(const std::string& path);

  McapReader(const McapReader&) = delete;
  McapReader& operator=(const McapReader&) = delete;
  ~McapReader();

  const std::string& path() const { return path_; }
  const Header& header() const { return header_; }
  const std::map<std::uint16_t, Schema>& schemas() const { return schemas_; }
  const std::map<std::uint16_t, Channel>& channels() const { return channels_; }
  // Message counts per channel and the log-time span; from the summary or the scan.
  const Statistics& statistics() const { return stats_; }
  // Every chunk in file order, with its compressed and uncompressed sizes. In a
  // scanned file message_index_offsets names the chunk's channels, offsets 0.
  const std::vector<ChunkIndex>& chunks() const { return chunks_; }
  const ReadReport& report() const { return report_; }

  // Calls `visit` for each message matching `options`; `visit` returns false to stop.
  // Errors: a chunk that fails its CRC or cannot be decompressed, named by offset.
  Status forEachMessage(const ReadOptions& options, const std::function<bool(const MessageView&)>& visit) const;
  // The same, copied into a vector (small files, tests).
  Result<std::vector<Message>> readMessages(const ReadOptions& options = {}) const;

 private:
  struct Segment;  // a chunk, or one message outside any chunk
  McapReader(std::string path, int fd, std::uint64_t size);
  Result<std::vector<std::uint8_t>> readAt(std::uint64_t offset, std::uint64_t length) const;
  Status readHeader();
  Status readSummary();  // an error here means: scan instead
  Status scan();
  std::string where(std::uint8_t opcode, std::uint64_t offset) const;

  std::string path_;
  int fd_ = -1;
  std::uint64_t size_ = 0;
  Header header_;
  std::map<std::uint16_t, Schema> schemas_;
  std::map<std::uint16_t, Channel> channels_;
  Statistics stats_;
  std::vector<ChunkIndex> chunks_;
  std::vector<Segment> segments_;
  ReadReport report_;
};

}  // namespace farsight::mcap
