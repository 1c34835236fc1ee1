#pragma once
// Little-endian serialization of the spec's field types (uint16/32/64,
// String, Bytes, Map, Array) and the CRC-32 MCAP uses (IEEE 802.3, the one
// zlib computes). Used by the writer and the reader; not thread safe per
// object, no shared state.

#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "common/mcap/mcap_records.hpp"

namespace farsight::mcap {

// CRC-32 of `data`, continuing from `crc` (0 to start).
std::uint32_t crc32Update(std::uint32_t crc, std::span<const std::uint8_t> data);

// Appends fields to a growing byte buffer.
class ByteWriter {
 public:
  explicit ByteWriter(std::vector<std::uint8_t>& out) : out_(out) {}
  void u8(std::uint8_t v) { out_.push_back(v); }
  void u16(std::uint16_t v) { le(v, 2); }
  void u32(std::uint32_t v) { le(v, 4); }
  void u64(std::uint64_t v) { le(v, 8); }
  void bytes(std::span<const std::uint8_t> b) { out_.insert(out_.end(), b.begin(), b.end()); }
  void bytes(std::string_view s);
  void string(std::string_view s);  // uint32 length + bytes
  void stringMap(const std::map<std::string, std::string>& m);
  void u16u64Map(const std::map<std::uint16_t, std::uint64_t>& m);
  // Starts a record: its opcode and a zero length that endRecord() fills in; returns the position to pass it.
  std::size_t beginRecord(Opcode op);
  void endRecord(std::size_t begin);  // fills in the content length
  std::size_t size() const { return out_.size(); }

 private:
  void le(std::uint64_t v, int n) {
    for (int i = 0; i < n; ++i) out_.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
  }
  std::vector<std::uint8_t>& out_;
};

// Reads fields from a byte span; every read checks bounds and a failed read
// sets `failed()` (later reads return zeros), so a parser checks once at the end.
class ByteCursor {
 public:
  explicit ByteCursor(std::span<const std::uint8_t> data) : data_(data) {}
  std::uint8_t u8() { return static_cast<std::uint8_t>(le(1)); }
  std::uint16_t u16() { return static_cast<std::uint16_t>(le(2)); }
  std::uint32_t u32() { return static_cast<std::uint32_t>(le(4)); }
  std::uint64_t u64() { return le(8); }
  std::string string();
  std::span<const std::uint8_t> bytes(std::uint64_t n);
  std::map<std::string, std::string> stringMap();
  std::map<std::uint16_t, std::uint64_t> u16u64Map();
  std::span<const std::uint8_t> rest();
  std::size_t position() const { return pos_; }
  std::size_t remaining() const { return data_.size() - pos_; }
  bool failed() const { return failed_; }

 private:
  std::uint64_t le(int n);
  std::span<const std::uint8_t> data_;
  std::size_t pos_ = 0;
  bool failed_ = false;
};

// Record content parsers: nullopt when the content is shorter than the
// spec's fields (extra trailing fields are ignored, as the spec asks).
std::optional<Header> parseHeader(std::span<const std::uint8_t> content);
std::optional<Footer> parseFooter(std::span<const std::uint8_t> content);
std::optional<Schema> parseSchema(std::span<const std::uint8_t> content);
std::optional<Channel> parseChannel(std::span<const std::uint8_t> content);
std::optional<ChunkIndex> parseChunkIndex(std::span<const std::uint8_t> content);
std::optional<Statistics> parseStatistics(std::span<const std::uint8_t> content);

// Serializers, each a whole record (opcode, length, content).
void writeSchema(ByteWriter& w, const Schema& s);
void writeChannel(ByteWriter& w, const Channel& c);
void writeChunkIndex(ByteWriter& w, const ChunkIndex& c);
void writeStatistics(ByteWriter& w, const Statistics& s);

}  // namespace farsight::mcap
