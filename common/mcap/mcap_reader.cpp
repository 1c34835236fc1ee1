#include "common/mcap/mcap_reader.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#include <zstd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <queue>

#include "common/mcap/mcap_encoding.hpp"

namespace farsight::mcap {

namespace {

// A chunk larger than this is taken for corruption rather than allocated.
constexpr std::uint64_t kMaxChunkBytes = 4ULL << 30;

std::string hex32(std::uint32_t v) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "0x%08x", v);
  return buf;
}

struct ParsedMessage {
  std::uint16_t channel_id = 0;
  std::uint32_t sequence = 0;
  std::uint64_t log_time = 0;
  std::uint64_t publish_time = 0;
  std::span<const std::uint8_t> data;
};

std::optional<ParsedMessage> parseMessage(std::span<const std::uint8_t> content) {
  ByteCursor c(content);
  ParsedMessage m;
  m.channel_id = c.u16();
  m.sequence = c.u32();
  m.log_time = c.u64();
  m.publish_time = c.u64();
  if (c.failed()) return std::nullopt;
  m.data = c.rest();
  return m;
}

}  // namespace

struct McapReader::Segment {
  bool is_chunk = true;
  std::uint64_t offset = 0;  // record start (opcode)
  std::uint64_t length = 0;  // whole record
  std::uint64_t start_time = 0;
  std::uint64_t end_time = 0;
  bool has_messages = true;
  std::set<std::uint16_t> channels;  // empty: not known, read it
};

namespace {

// The decompressed records of one chunk, checked against its CRC.
struct LoadedChunk {
  std::vector<std::uint8_t> owned;      // decompressed, or the raw record
  std::span<const std::uint8_t> records;
};

Result<LoadedChunk> decodeChunk(std::vector<std::uint8_t> record, std::uint64_t offset, const std::string& path) {
  const std::string at = "mcap " + path + ": Chunk (0x06) at offset " + std::to_string(offset);
  ByteCursor c(record);
  const std::uint8_t op = c.u8();
  const std::uint64_t len = c.u64();
  if (op != static_cast<std::uint8_t>(Opcode::kChunk)) {
    return makeError(at + ": found " + opcodeName(op) + " instead (the chunk index is wrong)");
  }
  if (len != record.size() - kRecordPrefixSize) return makeError(at + ": record length disagrees with its index");
  c.u64();  // message_start_time
  c.u64();  // message_end_time
  const std::uint64_t uncompressed_size = c.u64();
  const std::uint32_t crc = c.u32();
  const std::string compression = c.string();
  const std::uint64_t records_len = c.u64();
  auto payload = c.bytes(records_len);
  if (c.failed()) return makeError(at + ": record shorter than its fields");
  if (uncompressed_size > kMaxChunkBytes) {
    return makeError(at + ": uncompressed size " + std::to_string(uncompressed_size) + " is implausible");
  }
  LoadedChunk out;
  if (compression.empty()) {
    if (uncompressed_size != payload.size()) {
      return makeError(at + ": uncompressed_size " + std::to_string(uncompressed_size) + " but " +
                       std::to_string(payload.size()) + " record bytes");
    }
    const std::size_t begin = static_cast<std::size_t>(payload.data() - record.data());
    out.owned = std::move(record);
    out.records = std::span<const std::uint8_t>(out.owned.data() + begin, payload.size());
  } else if (compression == "zstd") {
    // The frame states its size: check it before allocating what a corrupt header claims.
    const unsigned long long frame_size = ZSTD_getFrameContentSize(payload.data(), payload.size());
    if (frame_size == ZSTD_CONTENTSIZE_ERROR) return makeError(at + ": records are not a zstd frame");
    if (frame_size != ZSTD_CONTENTSIZE_UNKNOWN && frame_size != uncompressed_size) {
      return makeError(at + ": zstd frame holds " + std::to_string(frame_size) + " bytes, header says " +
                       std::to_string(uncompressed_size));
    }
    out.owned.resize(static_cast<std::size_t>(uncompressed_size));
    // One context per thread: creating one per chunk costs more than small chunks take to decode.
    thread_local const std::unique_ptr<ZSTD_DCtx, std::size_t (*)(ZSTD_DCtx*)> dctx(ZSTD_createDCtx(),
                                                                                    ZSTD_freeDCtx);
    if (!dctx) return makeError(at + ": cannot allocate a zstd context");
    const std::size_t n =
        ZSTD_decompressDCtx(dctx.get(), out.owned.data(), out.owned.size(), payload.data(), payload.size());
    if (ZSTD_isError(n)) return makeError(at + ": zstd decompression failed: " + ZSTD_getErrorName(n));
    if (n != uncompressed_size) {
      return makeError(at + ": decompressed to " + std::to_string(n) + " bytes, header says " +
                       std::to_string(uncompressed_size));
    }
    out.records = out.owned;
  } else {
    return makeError(at + ": unknown compression '" + compression + "' (this reader knows zstd and none)");
  }
  if (crc != 0) {
    const std::uint32_t actual = crc32Update(0, out.records);
    if (actual != crc) {
      return makeError(at + ": CRC mismatch (stored " + hex32(crc) + ", computed " + hex32(actual) + ")");
    }
  }
  return out;
}

// Calls visit(opcode, content, offset in records) for each record of a chunk.
template <typename Visit>
Status forEachRecord(std::span<const std::uint8_t> records, std::uint64_t chunk_offset, const std::string& path,
                     Visit&& visit) {
  std::size_t pos = 0;
  while (pos < records.size()) {
    ByteCursor c(records.subspan(pos));
    const std::uint8_t op = c.u8();
    const std::uint64_t len = c.u64();
    if (c.failed() || len > c.remaining()) {
      return makeError("mcap " + path + ": " + opcodeName(op) + " at offset " + std::to_string(pos) +
                       " in the chunk at offset " + std::to_string(chunk_offset) +
                       ": record length runs past the chunk's end");
    }
    if (auto s = visit(op, c.bytes(len), pos); !s.ok()) return s;
    pos += static_cast<std::size_t>(kRecordPrefixSize + len);
  }
  return okStatus();
}

}  // namespace

McapReader::McapReader(std::string path, int fd, std::uint64_t size) : path_(std::move(path)), fd_(fd), size_(size) {
  report_.file_size = size;
}

McapReader::~McapReader() {
  if (fd_ >= 0) ::close(fd_);
}

std::string McapReader::where(std::uint8_t opcode, std::uint64_t offset) const {
  return "mcap " + path_ + ": " + opcodeName(opcode) + " at offset " + std::to_string(offset);
}

Result<std::vector<std::uint8_t>> McapReader::readAt(std::uint64_t offset, std::uint64_t length) const {
  if (offset > size_ || length > size_ - offset) {
    return makeError("mcap " + path_ + ": read of " + std::to_string(length) + " bytes at offset " +
                     std::to_string(offset) + " runs past the end of the file (size " + std::to_string(size_) + ")");
  }
  std::vector<std::uint8_t> buf(static_cast<std::size_t>(length));
  std::size_t done = 0;
  while (done < buf.size()) {
    const ssize_t n = ::pread(fd_, buf.data() + done, buf.size() - done, static_cast<off_t>(offset + done));
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      return makeError("mcap " + path_ + ": read at offset " + std::to_string(offset + done) + " failed: " +
                       (n < 0 ? std::strerror(errno) : "unexpected end of file"));
    }
    done += static_cast<std::size_t>(n);
  }
  return buf;
}

Result<std::unique_ptr<McapReader>> McapReader::open(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return makeError("mcap: cannot open " + path + ": " + std::strerror(errno));
  struct stat st {};
  if (::fstat(fd, &st) != 0) {
    const int err = errno;
    ::close(fd);
    return makeError("mcap: cannot stat " + path + ": " + std::strerror(err));
  }
  std::unique_ptr<McapReader> r(new McapReader(path, fd, static_cast<std::uint64_t>(st.st_size)));
  if (auto s = r->readHeader(); !s.ok()) return s.error();
  if (auto s = r->readSummary(); s.ok()) {
    r->report_.summary_used = true;
    r->report_.readable_end = r->size_;
  } else {
    r->report_.problems.push_back(s.error().message + "; scanning the file from the start");
    r->schemas_.clear();
    r->channels_.clear();
    r->chunks_.clear();
    r->segments_.clear();
    r->stats_ = Statistics{};
    if (auto sc = r->scan(); !sc.ok()) return sc.error();
  }
  return r;
}

Status McapReader::readHeader() {
  auto head = readAt(0, std::min<std::uint64_t>(size_, 8 + kRecordPrefixSize));
  if (!head.ok()) return head.error();
  if (head->size() < 8 || !std::equal(std::begin(kMagic), std::end(kMagic), head->begin())) {
    return makeError("mcap " + path_ + ": bad magic at offset 0 (not an MCAP file, or not major version 0)");
  }
  if (head->size() < 8 + kRecordPrefixSize) return makeError("mcap " + path_ + ": file ends before its Header");
  ByteCursor c(std::span<const std::uint8_t>(*head).subspan(8));
  const std::uint8_t op = c.u8();
  const std::uint64_t len = c.u64();
  if (op != static_cast<std::uint8_t>(Opcode::kHeader)) {
    return makeError(where(op, 8) + ": the first record must be a Header (0x01)");
  }
  if (len > size_ - 8 - kRecordPrefixSize) {
    return makeError(where(op, 8) + ": record length " + std::to_string(len) + " runs past the end of the file");
  }
  auto content = readAt(8 + kRecordPrefixSize, len);
  if (!content.ok()) return content.error();
  auto h = parseHeader(*content);
  if (!h) return makeError(where(op, 8) + ": content shorter than its fields");
  header_ = std::move(*h);
  return okStatus();
}

Status McapReader::readSummary() {
  const std::uint64_t tail = kRecordPrefixSize + kFooterContentSize + 8;
  if (size_ < 8 + tail) return makeError("mcap " + path_ + ": no Footer (file of " + std::to_string(size_) + " bytes)");
  const std::uint64_t footer_at = size_ - tail;
  auto t = readAt(footer_at, tail);
  if (!t.ok()) return t.error();
  if (!std::equal(std::begin(kMagic), std::end(kMagic), t->end() - 8)) {
    return makeError("mcap " + path_ + ": no closing magic at offset " + std::to_string(size_ - 8) +
                     " (the file was not closed)");
  }
  ByteCursor c(*t);
  const std::uint8_t op = c.u8();
  const std::uint64_t len = c.u64();
  if (op != static_cast<std::uint8_t>(Opcode::kFooter) || len != kFooterContentSize) {
    return makeError(where(op, footer_at) + ": expected a Footer (0x02) of 20 bytes");
  }
  const auto footer = parseFooter(c.bytes(kFooterContentSize));
  if (!footer) return makeError(where(op, footer_at) + ": unreadable");
  if (footer->summary_start == 0) return makeError("mcap " + path_ + ": the file has no summary section");
  if (footer->summary_start >= footer_at || footer->summary_offset_start > footer_at ||
      (footer->summary_offset_start != 0 && footer->summary_offset_start < footer->summary_start)) {
    return makeError(where(op, footer_at) + ": summary offsets " + std::to_string(footer->summary_start) + ", " +
                     std::to_string(footer->summary_offset_start) + " lie outside the file");
  }
  // The CRC covers the summary through the Footer's summary_offset_start field.
  auto summary = readAt(footer->summary_start, footer_at + kRecordPrefixSize + 16 - footer->summary_start);
  if (!summary.ok()) return summary.error();
  if (footer->summary_crc != 0) {
    const std::uint32_t actual = crc32Update(0, *summary);
    if (actual != footer->summary_crc) {
      return makeError(where(op, footer_at) + ": summary CRC mismatch (stored " + hex32(footer->summary_crc) +
                       ", computed " + hex32(actual) + ")");
    }
  }
  const std::uint64_t records_end =
      (footer->summary_offset_start != 0 ? footer->summary_offset_start : footer_at) - footer->summary_start;
  bool have_stats = false;
  std::size_t pos = 0;
  const auto bytes = std::span<const std::uint8_t>(*summary).first(static_cast<std::size_t>(records_end));
  while (pos < bytes.size()) {
    ByteCursor rc(bytes.subspan(pos));
    const std::uint8_t rop = rc.u8();
    const std::uint64_t rlen = rc.u64();
    const std::uint64_t at = footer->summary_start + pos;
    if (rc.failed() || rlen > rc.remaining()) {
      return makeError(where(rop, at) + ": record length runs past the summary section");
    }
    const auto content = rc.bytes(rlen);
    switch (static_cast<Opcode>(rop)) {
      case Opcode::kSchema: {
        auto s = parseSchema(content);
        if (!s) return makeError(where(rop, at) + ": content shorter than its fields");
        if (s->id != 0) schemas_[s->id] = std::move(*s);
        break;
      }
      case Opcode::kChannel: {
        auto ch = parseChannel(content);
        if (!ch) return makeError(where(rop, at) + ": content shorter than its fields");
        channels_[ch->id] = std::move(*ch);
        break;
      }
      case Opcode::kStatistics: {
        auto st = parseStatistics(content);
        if (!st) return makeError(where(rop, at) + ": content shorter than its fields");
        stats_ = std::move(*st);
        have_stats = true;
        break;
      }
      case Opcode::kChunkIndex: {
        auto ci = parseChunkIndex(content);
        if (!ci) return makeError(where(rop, at) + ": content shorter than its fields");
        if (ci->chunk_start_offset > size_ || ci->chunk_length > size_ - ci->chunk_start_offset) {
          return makeError(where(rop, at) + ": chunk at offset " + std::to_string(ci->chunk_start_offset) +
                           " of length " + std::to_string(ci->chunk_length) + " runs past the end of the file");
        }
        chunks_.push_back(std::move(*ci));
        break;
      }
      default:
        break;  // attachment and metadata indexes: not used here
    }
    pos += static_cast<std::size_t>(kRecordPrefixSize + rlen);
  }
  if (!have_stats) return makeError("mcap " + path_ + ": the summary has no Statistics record");
  if (stats_.message_count > 0 && chunks_.empty()) {
    return makeError("mcap " + path_ + ": messages outside chunks are not indexed by the summary");
  }
  std::sort(chunks_.begin(), chunks_.end(),
            [](const ChunkIndex& a, const ChunkIndex& b) { return a.chunk_start_offset < b.chunk_start_offset; });
  for (const auto& ci : chunks_) {
    Segment s;
    s.offset = ci.chunk_start_offset;
    s.length = ci.chunk_length;
    s.start_time = ci.message_start_time;
    s.end_time = ci.message_end_time;
    for (const auto& [id, off] : ci.message_index_offsets) s.channels.insert(id);
    segments_.push_back(std::move(s));
  }
  return okStatus();
}

Status McapReader::scan() {
  std::uint64_t pos = 8;
  std::uint32_t data_crc = 0;
  bool data_end = false;
  // The data-section CRC runs from the first byte of the file.
  if (auto m = readAt(0, 8); m.ok()) data_crc = crc32Update(0, *m);
  auto countMessage = [&](std::uint16_t channel_id, std::uint64_t t) {
    if (stats_.message_count == 0) stats_.message_start_time = stats_.message_end_time = t;
    stats_.message_start_time = std::min(stats_.message_start_time, t);
    stats_.message_end_time = std::max(stats_.message_end_time, t);
    ++stats_.message_count;
    ++stats_.channel_message_counts[channel_id];
  };
  auto takeSchemaOrChannel = [&](std::uint8_t op, std::span<const std::uint8_t> content,
                                 const std::string& at) -> Status {
    if (op == static_cast<std::uint8_t>(Opcode::kSchema)) {
      auto s = parseSchema(content);
      if (!s) return makeError(at + ": content shorter than its fields");
      if (s->id != 0) schemas_[s->id] = std::move(*s);
    } else if (op == static_cast<std::uint8_t>(Opcode::kChannel)) {
      auto ch = parseChannel(content);
      if (!ch) return makeError(at + ": content shorter than its fields");
      channels_[ch->id] = std::move(*ch);
    }
    return okStatus();
  };

  report_.readable_end = pos;
  while (pos < size_) {
    if (size_ - pos < kRecordPrefixSize) {
      report_.problems.push_back("mcap " + path_ + ": " + std::to_string(size_ - pos) +
                                 " bytes at offset " + std::to_string(pos) +
                                 " are too few for a record; skipped");
      break;
    }
    auto prefix = readAt(pos, kRecordPrefixSize);
    if (!prefix.ok()) return prefix.error();
    ByteCursor pc(*prefix);
    const std::uint8_t op = pc.u8();
    const std::uint64_t len = pc.u64();
    if (len > size_ - pos - kRecordPrefixSize) {
      report_.problems.push_back(where(op, pos) + ": record length " + std::to_string(len) +
                                 " runs past the end of the file (size " + std::to_string(size_) +
                                 "); this record and the " + std::to_string(size_ - pos) +
                                 " bytes from its offset are skipped");
      break;
    }
    if (op == static_cast<std::uint8_t>(Opcode::kDataEnd)) {
      auto content = readAt(pos + kRecordPrefixSize, len);
      if (!content.ok()) return content.error();
      ByteCursor c(*content);
      const std::uint32_t stored = c.u32();
      if (!c.failed() && stored != 0 && stored != data_crc) {
        report_.problems.push_back(where(op, pos) + ": data section CRC mismatch (stored " + hex32(stored) +
                                   ", computed " + hex32(data_crc) + ")");
      }
      data_end = true;
      report_.readable_end = size_;
      break;
    }
    if (op == static_cast<std::uint8_t>(Opcode::kFooter)) {
      report_.readable_end = size_;
      data_end = true;
      break;
    }
    auto record = readAt(pos, kRecordPrefixSize + len);
    if (!record.ok()) return record.error();
    data_crc = crc32Update(data_crc, *record);
    const auto content = std::span<const std::uint8_t>(*record).subspan(kRecordPrefixSize);
    const std::string at = where(op, pos);

    if (op == static_cast<std::uint8_t>(Opcode::kChunk)) {
      // The chunk's own header fields, as a Chunk Index would carry them
      // (read before decodeChunk takes the record).
      ByteCursor hc(content);
      ChunkIndex ci;
      ci.message_start_time = hc.u64();
      ci.message_end_time = hc.u64();
      ci.uncompressed_size = hc.u64();
      hc.u32();
      ci.compression = hc.string();
      ci.compressed_size = hc.u64();
      auto chunk = decodeChunk(std::move(*record), pos, path_);
      if (!chunk.ok()) return chunk.error();
      Segment seg;
      seg.offset = pos;
      seg.length = kRecordPrefixSize + len;
      seg.has_messages = false;
      auto s = forEachRecord(chunk->records, pos, path_,
                             [&](std::uint8_t rop, std::span<const std::uint8_t> rc, std::size_t roff) -> Status {
                               const std::string rat = where(rop, roff) + " in the chunk at offset " +
                                                       std::to_string(pos);
                               if (rop == static_cast<std::uint8_t>(Opcode::kMessage)) {
                                 auto m = parseMessage(rc);
                                 if (!m) return makeError(rat + ": content shorter than its fields");
                                 if (!seg.has_messages) seg.start_time = seg.end_time = m->log_time;
                                 seg.has_messages = true;
                                 seg.start_time = std::min(seg.start_time, m->log_time);
                                 seg.end_time = std::max(seg.end_time, m->log_time);
                                 seg.channels.insert(m->channel_id);
                                 countMessage(m->channel_id, m->log_time);
                                 return okStatus();
                               }
                               return takeSchemaOrChannel(rop, rc, rat);
                             });
      if (!s.ok()) return s;
      ci.chunk_start_offset = pos;
      ci.chunk_length = seg.length;
      for (auto id : seg.channels) ci.message_index_offsets[id] = 0;  // present; the index itself is not used
      chunks_.push_back(std::move(ci));
      segments_.push_back(std::move(seg));
      ++stats_.chunk_count;
    } else if (op == static_cast<std::uint8_t>(Opcode::kMessage)) {
      auto m = parseMessage(content);
      if (!m) return makeError(at + ": content shorter than its fields");
      Segment seg;
      seg.is_chunk = false;
      seg.offset = pos;
      seg.length = kRecordPrefixSize + len;
      seg.start_time = seg.end_time = m->log_time;
      seg.channels.insert(m->channel_id);
      countMessage(m->channel_id, m->log_time);
      segments_.push_back(std::move(seg));
    } else if (auto s = takeSchemaOrChannel(op, content, at); !s.ok()) {
      return s;
    }
    pos += kRecordPrefixSize + len;
    report_.readable_end = pos;
  }
  if (!data_end) {
    report_.problems.push_back("mcap " + path_ + ": no Data End record; the file was cut short, read up to offset " +
                               std::to_string(report_.readable_end) + " of " + std::to_string(size_) +
                               " (" + std::to_string(report_.bytesLost()) + " bytes lost)");
  }
  stats_.schema_count = static_cast<std::uint16_t>(schemas_.size());
  stats_.channel_count = static_cast<std::uint32_t>(channels_.size());
  return okStatus();
}

Status McapReader::forEachMessage(const ReadOptions& options,
                                  const std::function<bool(const MessageView&)>& visit) const {
  std::set<std::uint16_t> wanted;
  for (const auto& [id, ch] : channels_) {
    if (options.topics.empty() ||
        std::find(options.topics.begin(), options.topics.end(), ch.topic) != options.topics.end()) {
      wanted.insert(id);
    }
  }
  if (wanted.empty()) return okStatus();

  // The segments a query needs, from their time ranges and channel sets.
  std::vector<const Segment*> selected;
  for (const auto& s : segments_) {
    if (!s.has_messages) continue;
    if (s.end_time < options.start_time_ns || s.start_time > options.end_time_ns) continue;
    if (!s.channels.empty() &&
        std::none_of(s.channels.begin(), s.channels.end(), [&](std::uint16_t id) { return wanted.count(id) > 0; })) {
      continue;
    }
    selected.push_back(&s);
  }

  struct Item {
    std::uint64_t log_time;
    std::size_t segment;  // position in selected (file order)
    std::size_t record;   // offset within the segment
    ParsedMessage msg;
    std::shared_ptr<const LoadedChunk> owner;
  };
  // Loads one segment's matching messages, in record order.
  auto load = [&](std::size_t i, std::vector<Item>& out) -> Status {
    const Segment& seg = *selected[i];
    auto bytes = readAt(seg.offset, seg.length);
    if (!bytes.ok()) return bytes.error();
    std::shared_ptr<LoadedChunk> chunk;
    if (seg.is_chunk) {
      auto decoded = decodeChunk(std::move(*bytes), seg.offset, path_);
      if (!decoded.ok()) return decoded.error();
      chunk = std::make_shared<LoadedChunk>(std::move(*decoded));
      // Records point into `owned`; a moved vector keeps its buffer.
    } else {
      chunk = std::make_shared<LoadedChunk>();
      chunk->owned = std::move(*bytes);
      chunk->records = chunk->owned;
    }
    return forEachRecord(chunk->records, seg.offset, path_,
                         [&](std::uint8_t op, std::span<const std::uint8_t> content, std::size_t roff) -> Status {
                           if (op != static_cast<std::uint8_t>(Opcode::kMessage)) return okStatus();
                           auto m = parseMessage(content);
                           if (!m) {
                             return makeError(where(op, roff) + " in the chunk at offset " +
                                              std::to_string(seg.offset) + ": content shorter than its fields");
                           }
                           if (!wanted.count(m->channel_id) || m->log_time < options.start_time_ns ||
                               m->log_time > options.end_time_ns) {
                             return okStatus();
                           }
                           out.push_back(Item{m->log_time, i, roff, *m, chunk});
                           return okStatus();
                         });
  };
  auto emit = [&](const Item& it) {
    const Channel& ch = channels_.at(it.msg.channel_id);
    return visit(MessageView{ch, it.msg.sequence, it.msg.log_time, it.msg.publish_time, it.msg.data});
  };

  if (options.order == ReadOrder::kFile) {
    for (std::size_t i = 0; i < selected.size(); ++i) {
      std::vector<Item> items;
      if (auto s = load(i, items); !s.ok()) return s;
      for (const auto& it : items) {
        if (!emit(it)) return okStatus();
      }
    }
    return okStatus();
  }

  // Log-time order: a k-way merge that opens a chunk only once the earliest
  // pending message is no earlier than the chunk's start time.
  std::vector<std::size_t> by_start(selected.size());
  for (std::size_t i = 0; i < by_start.size(); ++i) by_start[i] = i;
  std::stable_sort(by_start.begin(), by_start.end(),
                   [&](std::size_t a, std::size_t b) { return selected[a]->start_time < selected[b]->start_time; });
  auto later = [](const Item& a, const Item& b) {
    if (a.log_time != b.log_time) return a.log_time > b.log_time;
    if (a.segment != b.segment) return a.segment > b.segment;
    return a.record > b.record;
  };
  std::priority_queue<Item, std::vector<Item>, decltype(later)> heap(later);
  std::size_t next = 0;
  while (next < by_start.size() || !heap.empty()) {
    while (next < by_start.size() && (heap.empty() || selected[by_start[next]]->start_time <= heap.top().log_time)) {
      std::vector<Item> items;
      if (auto s = load(by_start[next], items); !s.ok()) return s;
      for (auto& it : items) heap.push(std::move(it));
      ++next;
    }
    if (heap.empty()) continue;
    Item top = heap.top();
    heap.pop();
    if (!emit(top)) return okStatus();
  }
  return okStatus();
}

Result<std::vector<Message>> McapReader::readMessages(const ReadOptions& options) const {
  std::vector<Message> out;
  auto s = forEachMessage(options, [&](const MessageView& m) {
    out.push_back(Message{m.channel.id, m.sequence, m.log_time_ns, m.publish_time_ns,
                          std::vector<std::uint8_t>(m.data.begin(), m.data.end())});
    return true;
  });
  if (!s.ok()) return s.error();
  return out;
}

}  // namespace farsight::mcap
