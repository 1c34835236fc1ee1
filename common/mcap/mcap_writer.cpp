#include "common/mcap/mcap_writer.hpp"

#include <fcntl.h>
#include <unistd.h>
#include <zstd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <limits>

#include "common/mcap/mcap_encoding.hpp"

namespace farsight::mcap {

Result<std::unique_ptr<McapWriter>> McapWriter::open(const std::string& path, const Options& options) {
  if (options.chunk_size_bytes == 0) return makeError("mcap writer " + path + ": chunk_size_bytes must be > 0");
  if (options.compression == Compression::kZstd &&
      (options.zstd_level < ZSTD_minCLevel() || options.zstd_level > ZSTD_maxCLevel())) {
    return makeError("mcap writer " + path + ": zstd_level " + std::to_string(options.zstd_level) +
                     " outside [" + std::to_string(ZSTD_minCLevel()) + ", " + std::to_string(ZSTD_maxCLevel()) + "]");
  }
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) return makeError("mcap writer: cannot create " + path + ": " + std::strerror(errno));
  std::unique_ptr<McapWriter> w(new McapWriter(path, fd, options));

  std::vector<std::uint8_t> buf;
  ByteWriter bw(buf);
  bw.bytes(std::span<const std::uint8_t>(kMagic));
  const auto r = bw.beginRecord(Opcode::kHeader);
  bw.string(options.profile);
  bw.string(options.library);
  bw.endRecord(r);
  w->data_crc_ = crc32Update(0, buf);
  if (auto s = w->writeBytes(buf); !s.ok()) return s.error();
  return w;
}

McapWriter::McapWriter(std::string path, int fd, Options options)
    : path_(std::move(path)), fd_(fd), options_(std::move(options)) {
  chunk_.reserve(static_cast<std::size_t>(std::min<std::uint64_t>(options_.chunk_size_bytes, 64ULL << 20)) + 4096);
}

McapWriter::~McapWriter() {
  if (!closed_) {
    // A destructor cannot report; callers that care call close() themselves.
    if (const Status s = close(); !s.ok()) {
    }
  }
}

Error McapWriter::failure(const std::string& what) {
  failed_ = true;
  return makeError("mcap writer " + path_ + ": " + what);
}

Status McapWriter::writeBytes(std::span<const std::uint8_t> bytes) {
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd_, bytes.data() + done, bytes.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      const int err = errno;
      offset_ += done;
      return failure("write of " + std::to_string(bytes.size()) + " bytes at offset " +
                     std::to_string(offset_ - done) + " failed: " + std::strerror(err) + " (" +
                     std::to_string(offset_) + " bytes of the file are on disk)");
    }
    done += static_cast<std::size_t>(n);
  }
  offset_ += bytes.size();
  return okStatus();
}

Result<std::uint16_t> McapWriter::addSchema(const std::string& name, const std::string& encoding,
                                            const std::string& data) {
  if (failed_ || closed_) return failure("addSchema after the writer " + std::string(closed_ ? "closed" : "failed"));
  if (schemas_.size() >= std::numeric_limits<std::uint16_t>::max()) return failure("more than 65535 schemas");
  Schema s{static_cast<std::uint16_t>(schemas_.size() + 1), name, encoding, data};
  ByteWriter bw(chunk_);
  writeSchema(bw, s);  // inside the chunk, ahead of every message that needs it
  schemas_.push_back(std::move(s));
  return schemas_.back().id;
}

Result<std::uint16_t> McapWriter::addChannel(std::uint16_t schema_id, const std::string& topic,
                                             const std::string& message_encoding,
                                             const std::map<std::string, std::string>& metadata) {
  if (failed_ || closed_) return failure("addChannel after the writer " + std::string(closed_ ? "closed" : "failed"));
  if (schema_id > schemas_.size()) {
    return makeError("mcap writer " + path_ + ": channel " + topic + " names unknown schema id " +
                     std::to_string(schema_id));
  }
  if (channels_.size() >= std::numeric_limits<std::uint16_t>::max()) return failure("more than 65535 channels");
  Channel c{static_cast<std::uint16_t>(channels_.size() + 1), schema_id, topic, message_encoding, metadata};
  ByteWriter bw(chunk_);
  writeChannel(bw, c);
  channels_.push_back(std::move(c));
  sequences_.push_back(0);
  return channels_.back().id;
}

Status McapWriter::write(std::uint16_t channel_id, std::uint64_t log_time_ns, std::uint64_t publish_time_ns,
                         std::span<const std::uint8_t> data) {
  if (failed_ || closed_) return failure("write after the writer " + std::string(closed_ ? "closed" : "failed"));
  if (channel_id == 0 || channel_id > channels_.size()) {
    return makeError("mcap writer " + path_ + ": write to unknown channel id " + std::to_string(channel_id));
  }
  const std::uint64_t record_offset = chunk_.size();
  ByteWriter bw(chunk_);
  const auto r = bw.beginRecord(Opcode::kMessage);
  bw.u16(channel_id);
  bw.u32(++sequences_[channel_id - 1]);
  bw.u64(log_time_ns);
  bw.u64(publish_time_ns);
  bw.bytes(data);
  bw.endRecord(r);
  chunk_index_[channel_id].emplace_back(log_time_ns, record_offset);

  if (!chunk_has_messages_) {
    chunk_start_ = chunk_end_ = log_time_ns;
    chunk_has_messages_ = true;
  }
  chunk_start_ = std::min(chunk_start_, log_time_ns);
  chunk_end_ = std::max(chunk_end_, log_time_ns);
  if (stats_.message_count == 0) stats_.message_start_time = stats_.message_end_time = log_time_ns;
  stats_.message_start_time = std::min(stats_.message_start_time, log_time_ns);
  stats_.message_end_time = std::max(stats_.message_end_time, log_time_ns);
  ++stats_.message_count;
  ++stats_.channel_message_counts[channel_id];

  if (chunk_.size() >= options_.chunk_size_bytes) return flushChunk();
  return okStatus();
}

Status McapWriter::flushChunk() {
  if (failed_ || closed_) return failure("flushChunk after the writer " + std::string(closed_ ? "closed" : "failed"));
  if (chunk_.empty()) return okStatus();

  const std::uint32_t crc = crc32Update(0, chunk_);
  std::span<const std::uint8_t> payload = chunk_;
  std::string compression;
  if (options_.compression == Compression::kZstd) {
    scratch_.resize(ZSTD_compressBound(chunk_.size()));
    const std::size_t n = ZSTD_compress(scratch_.data(), scratch_.size(), chunk_.data(), chunk_.size(),
                                        options_.zstd_level);
    if (ZSTD_isError(n)) return failure(std::string("zstd compression of a chunk failed: ") + ZSTD_getErrorName(n));
    payload = std::span<const std::uint8_t>(scratch_.data(), n);
    compression = "zstd";
  }

  ChunkIndex ci;
  ci.message_start_time = chunk_has_messages_ ? chunk_start_ : 0;
  ci.message_end_time = chunk_has_messages_ ? chunk_end_ : 0;
  ci.chunk_start_offset = offset_;
  ci.compression = compression;
  ci.compressed_size = payload.size();
  ci.uncompressed_size = chunk_.size();

  std::vector<std::uint8_t> head;
  ByteWriter hw(head);
  hw.u8(static_cast<std::uint8_t>(Opcode::kChunk));
  const std::uint64_t content = 8 + 8 + 8 + 4 + 4 + compression.size() + 8 + payload.size();
  hw.u64(content);
  hw.u64(ci.message_start_time);
  hw.u64(ci.message_end_time);
  hw.u64(ci.uncompressed_size);
  hw.u32(crc);
  hw.string(compression);
  hw.u64(payload.size());
  ci.chunk_length = kRecordPrefixSize + content;

  data_crc_ = crc32Update(data_crc_, head);
  data_crc_ = crc32Update(data_crc_, payload);
  if (auto s = writeBytes(head); !s.ok()) return s;
  if (auto s = writeBytes(payload); !s.ok()) return s;

  // One Message Index per channel that has messages in the chunk, in log-time order.
  std::vector<std::uint8_t> index;
  ByteWriter iw(index);
  for (auto& [channel_id, entries] : chunk_index_) {
    std::stable_sort(entries.begin(), entries.end(),
                     [](const auto& a, const auto& b) { return a.first < b.first; });
    ci.message_index_offsets[channel_id] = offset_ + index.size();
    const auto r = iw.beginRecord(Opcode::kMessageIndex);
    iw.u16(channel_id);
    iw.u32(static_cast<std::uint32_t>(entries.size() * 16));
    for (const auto& [t, off] : entries) {
      iw.u64(t);
      iw.u64(off);
    }
    iw.endRecord(r);
  }
  ci.message_index_length = index.size();
  data_crc_ = crc32Update(data_crc_, index);
  if (auto s = writeBytes(index); !s.ok()) return s;

  chunk_indexes_.push_back(std::move(ci));
  ++stats_.chunk_count;
  chunk_.clear();
  chunk_index_.clear();
  chunk_has_messages_ = false;
  return okStatus();
}

Status McapWriter::close() {
  if (closed_) return okStatus();
  Status result = okStatus();
  if (failed_) {
    result = makeError("mcap writer " + path_ + ": close after a failed write; the file ends at byte " +
                       std::to_string(offset_) + " without its summary");
  } else if (auto flushed = flushChunk(); !flushed.ok()) {
    result = flushed;
  } else {
    // The data-section CRC covers the file from its first byte (magic and
    // Header included) to the byte before Data End.
    std::vector<std::uint8_t> buf;
    ByteWriter bw(buf);
    const auto de = bw.beginRecord(Opcode::kDataEnd);
    bw.u32(data_crc_);
    bw.endRecord(de);

    const std::uint64_t summary_start = offset_ + buf.size();
    std::vector<SummaryOffset> groups;
    auto group = [&](Opcode op, auto&& emit) {
      const std::uint64_t start = offset_ + buf.size();
      emit();
      const std::uint64_t len = offset_ + buf.size() - start;
      if (len > 0) groups.push_back({static_cast<std::uint8_t>(op), start, len});
    };
    group(Opcode::kSchema, [&] { for (const auto& s : schemas_) writeSchema(bw, s); });
    group(Opcode::kChannel, [&] { for (const auto& c : channels_) writeChannel(bw, c); });
    stats_.schema_count = static_cast<std::uint16_t>(schemas_.size());
    stats_.channel_count = static_cast<std::uint32_t>(channels_.size());
    group(Opcode::kStatistics, [&] { writeStatistics(bw, stats_); });
    group(Opcode::kChunkIndex, [&] { for (const auto& c : chunk_indexes_) writeChunkIndex(bw, c); });

    const std::uint64_t summary_offset_start = offset_ + buf.size();
    for (const auto& g : groups) {
      const auto r = bw.beginRecord(Opcode::kSummaryOffset);
      bw.u8(g.group_opcode);
      bw.u64(g.group_start);
      bw.u64(g.group_length);
      bw.endRecord(r);
    }
    const std::size_t summary_pos = static_cast<std::size_t>(summary_start - offset_);
    bw.u8(static_cast<std::uint8_t>(Opcode::kFooter));
    bw.u64(kFooterContentSize);
    bw.u64(summary_start);
    bw.u64(summary_offset_start);
    // Summary CRC: from the first summary record through summary_offset_start.
    const std::uint32_t summary_crc =
        crc32Update(0, std::span<const std::uint8_t>(buf.data() + summary_pos, buf.size() - summary_pos));
    bw.u32(summary_crc);
    bw.bytes(std::span<const std::uint8_t>(kMagic));
    if (auto written = writeBytes(buf); !written.ok()) result = written;
  }
  closed_ = true;
  if (::close(fd_) != 0 && result.ok()) {
    result = failure(std::string("close failed: ") + std::strerror(errno));
  }
  fd_ = -1;
  return result;
}

}  // namespace farsight::mcap
