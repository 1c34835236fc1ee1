#include "common/mcap/mcap_encoding.hpp"

#include <array>

namespace farsight::mcap {

const char* opcodeName(std::uint8_t opcode) {
  switch (static_cast<Opcode>(opcode)) {
    case Opcode::kHeader: return "Header (0x01)";
    case Opcode::kFooter: return "Footer (0x02)";
    case Opcode::kSchema: return "Schema (0x03)";
    case Opcode::kChannel: return "Channel (0x04)";
    case Opcode::kMessage: return "Message (0x05)";
    case Opcode::kChunk: return "Chunk (0x06)";
    case Opcode::kMessageIndex: return "Message Index (0x07)";
    case Opcode::kChunkIndex: return "Chunk Index (0x08)";
    case Opcode::kAttachment: return "Attachment (0x09)";
    case Opcode::kAttachmentIndex: return "Attachment Index (0x0A)";
    case Opcode::kStatistics: return "Statistics (0x0B)";
    case Opcode::kMetadata: return "Metadata (0x0C)";
    case Opcode::kMetadataIndex: return "Metadata Index (0x0D)";
    case Opcode::kSummaryOffset: return "Summary Offset (0x0E)";
    case Opcode::kDataEnd: return "Data End (0x0F)";
  }
  return "unknown record";
}

namespace {
// Reflected polynomial 0xEDB88320, one table built on first use.
const std::array<std::uint32_t, 256>& crcTable() {
  static const std::array<std::uint32_t, 256> table = [] {
    std::array<std::uint32_t, 256> t{};
    for (std::uint32_t i = 0; i < 256; ++i) {
      std::uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = (c & 1U) ? 0xEDB88320U ^ (c >> 1) : c >> 1;
      t[i] = c;
    }
    return t;
  }();
  return table;
}
}  // namespace

std::uint32_t crc32Update(std::uint32_t crc, std::span<const std::uint8_t> data) {
  const auto& t = crcTable();
  std::uint32_t c = crc ^ 0xFFFFFFFFU;
  for (std::uint8_t b : data) c = t[(c ^ b) & 0xFFU] ^ (c >> 8);
  return c ^ 0xFFFFFFFFU;
}

void ByteWriter::bytes(std::string_view s) {
  out_.insert(out_.end(), s.begin(), s.end());
}

void ByteWriter::string(std::string_view s) {
  u32(static_cast<std::uint32_t>(s.size()));
  bytes(s);
}

void ByteWriter::stringMap(const std::map<std::string, std::string>& m) {
  std::size_t len = 0;
  for (const auto& [k, v] : m) len += 8 + k.size() + v.size();
  u32(static_cast<std::uint32_t>(len));
  for (const auto& [k, v] : m) {
    string(k);
    string(v);
  }
}

void ByteWriter::u16u64Map(const std::map<std::uint16_t, std::uint64_t>& m) {
  u32(static_cast<std::uint32_t>(m.size() * 10));
  for (const auto& [k, v] : m) {
    u16(k);
    u64(v);
  }
}

std::size_t ByteWriter::beginRecord(Opcode op) {
  u8(static_cast<std::uint8_t>(op));
  const std::size_t begin = out_.size();
  u64(0);
  return begin;
}

void ByteWriter::endRecord(std::size_t begin) {
  const std::uint64_t len = out_.size() - begin - 8;
  for (int i = 0; i < 8; ++i) out_[begin + static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(len >> (8 * i));
}

std::uint64_t ByteCursor::le(int n) {
  if (failed_ || remaining() < static_cast<std::size_t>(n)) {
    failed_ = true;
    return 0;
  }
  std::uint64_t v = 0;
  for (int i = 0; i < n; ++i) v |= static_cast<std::uint64_t>(data_[pos_ + static_cast<std::size_t>(i)]) << (8 * i);
  pos_ += static_cast<std::size_t>(n);
  return v;
}

std::span<const std::uint8_t> ByteCursor::bytes(std::uint64_t n) {
  if (failed_ || remaining() < n) {
    failed_ = true;
    return {};
  }
  auto out = data_.subspan(pos_, static_cast<std::size_t>(n));
  pos_ += static_cast<std::size_t>(n);
  return out;
}

std::span<const std::uint8_t> ByteCursor::rest() { return bytes(remaining()); }

std::string ByteCursor::string() {
  const std::uint32_t n = u32();
  auto b = bytes(n);
  return std::string(b.begin(), b.end());
}

std::map<std::string, std::string> ByteCursor::stringMap() {
  std::map<std::string, std::string> m;
  ByteCursor inner(bytes(u32()));
  while (!failed_ && inner.remaining() > 0 && !inner.failed()) {
    std::string k = inner.string();
    std::string v = inner.string();
    if (!inner.failed()) m.emplace(std::move(k), std::move(v));
  }
  if (inner.failed()) failed_ = true;
  return m;
}

std::map<std::uint16_t, std::uint64_t> ByteCursor::u16u64Map() {
  std::map<std::uint16_t, std::uint64_t> m;
  ByteCursor inner(bytes(u32()));
  while (!failed_ && inner.remaining() > 0 && !inner.failed()) {
    const std::uint16_t k = inner.u16();
    const std::uint64_t v = inner.u64();
    if (!inner.failed()) m[k] = v;
  }
  if (inner.failed()) failed_ = true;
  return m;
}

std::optional<Header> parseHeader(std::span<const std::uint8_t> content) {
  ByteCursor c(content);
  Header h;
  h.profile = c.string();
  h.library = c.string();
  if (c.failed()) return std::nullopt;
  return h;
}

std::optional<Footer> parseFooter(std::span<const std::uint8_t> content) {
  ByteCursor c(content);
  Footer f;
  f.summary_start = c.u64();
  f.summary_offset_start = c.u64();
  f.summary_crc = c.u32();
  if (c.failed()) return std::nullopt;
  return f;
}

std::optional<Schema> parseSchema(std::span<const std::uint8_t> content) {
  ByteCursor c(content);
  Schema s;
  s.id = c.u16();
  s.name = c.string();
  s.encoding = c.string();
  s.data = c.string();  // uint32-prefixed bytes: the same layout as String
  if (c.failed()) return std::nullopt;
  return s;
}

std::optional<Channel> parseChannel(std::span<const std::uint8_t> content) {
  ByteCursor c(content);
  Channel ch;
  ch.id = c.u16();
  ch.schema_id = c.u16();
  ch.topic = c.string();
  ch.message_encoding = c.string();
  ch.metadata = c.stringMap();
  if (c.failed()) return std::nullopt;
  return ch;
}

std::optional<ChunkIndex> parseChunkIndex(std::span<const std::uint8_t> content) {
  ByteCursor c(content);
  ChunkIndex ci;
  ci.message_start_time = c.u64();
  ci.message_end_time = c.u64();
  ci.chunk_start_offset = c.u64();
  ci.chunk_length = c.u64();
  ci.message_index_offsets = c.u16u64Map();
  ci.message_index_length = c.u64();
  ci.compression = c.string();
  ci.compressed_size = c.u64();
  ci.uncompressed_size = c.u64();
  if (c.failed()) return std::nullopt;
  return ci;
}

std::optional<Statistics> parseStatistics(std::span<const std::uint8_t> content) {
  ByteCursor c(content);
  Statistics s;
  s.message_count = c.u64();
  s.schema_count = c.u16();
  s.channel_count = c.u32();
  s.attachment_count = c.u32();
  s.metadata_count = c.u32();
  s.chunk_count = c.u32();
  s.message_start_time = c.u64();
  s.message_end_time = c.u64();
  s.channel_message_counts = c.u16u64Map();
  if (c.failed()) return std::nullopt;
  return s;
}

void writeSchema(ByteWriter& w, const Schema& s) {
  const auto r = w.beginRecord(Opcode::kSchema);
  w.u16(s.id);
  w.string(s.name);
  w.string(s.encoding);
  w.string(s.data);
  w.endRecord(r);
}

void writeChannel(ByteWriter& w, const Channel& c) {
  const auto r = w.beginRecord(Opcode::kChannel);
  w.u16(c.id);
  w.u16(c.schema_id);
  w.string(c.topic);
  w.string(c.message_encoding);
  w.stringMap(c.metadata);
  w.endRecord(r);
}

void writeChunkIndex(ByteWriter& w, const ChunkIndex& c) {
  const auto r = w.beginRecord(Opcode::kChunkIndex);
  w.u64(c.message_start_time);
  w.u64(c.message_end_time);
  w.u64(c.chunk_start_offset);
  w.u64(c.chunk_length);
  w.u16u64Map(c.message_index_offsets);
  w.u64(c.message_index_length);
  w.string(c.compression);
  w.u64(c.compressed_size);
  w.u64(c.uncompressed_size);
  w.endRecord(r);
}

void writeStatistics(ByteWriter& w, const Statistics& s) {
  const auto r = w.beginRecord(Opcode::kStatistics);
  w.u64(s.message_count);
  w.u16(s.schema_count);
  w.u32(s.channel_count);
  w.u32(s.attachment_count);
  w.u32(s.metadata_count);
  w.u32(s.chunk_count);
  w.u64(s.message_start_time);
  w.u64(s.message_end_time);
  w.u16u64Map(s.channel_message_counts);
  w.endRecord(r);
}

}  // namespace farsight::mcap
