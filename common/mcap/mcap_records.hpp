#pragma once
// MCAP record types as the published specification lays them out
// (https://mcap.dev/spec, major version 0). Plain values, no I/O: the writer
// serializes them, the reader fills them. Times are nanoseconds on the
// recording's clock ([ns]); offsets and lengths are bytes from the start of
// the file.

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace farsight::mcap {

// The 8 bytes that open and close every MCAP file: 0x89 "MCAP" '0' "\r\n".
inline constexpr std::uint8_t kMagic[8] = {0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'};

enum class Opcode : std::uint8_t {
  kHeader = 0x01,
  kFooter = 0x02,
  kSchema = 0x03,
  kChannel = 0x04,
  kMessage = 0x05,
  kChunk = 0x06,
  kMessageIndex = 0x07,
  kChunkIndex = 0x08,
  kAttachment = 0x09,
  kAttachmentIndex = 0x0A,
  kStatistics = 0x0B,
  kMetadata = 0x0C,
  kMetadataIndex = 0x0D,
  kSummaryOffset = 0x0E,
  kDataEnd = 0x0F,
};

// "Schema (0x03) at offset 1234" style name for error messages.
const char* opcodeName(std::uint8_t opcode);

struct Header {
  std::string profile;  // "ros2" for FarSight recordings
  std::string library;
};

struct Schema {
  std::uint16_t id = 0;  // never 0 in a valid file
  std::string name;      // e.g. "sensor_msgs/msg/Image"
  std::string encoding;  // "ros2msg", "ros2idl", "omgidl", ...
  std::string data;      // schema text (bytes)
};

struct Channel {
  std::uint16_t id = 0;
  std::uint16_t schema_id = 0;  // 0: no schema
  std::string topic;
  std::string message_encoding;  // "cdr"
  std::map<std::string, std::string> metadata;
};

// Where a chunk is and what it holds; also what `record info` prints.
struct ChunkIndex {
  std::uint64_t message_start_time = 0;  // [ns], 0 if the chunk has no messages
  std::uint64_t message_end_time = 0;    // [ns]
  std::uint64_t chunk_start_offset = 0;  // offset of the chunk record's opcode
  std::uint64_t chunk_length = 0;        // whole record, opcode and length included
  std::map<std::uint16_t, std::uint64_t> message_index_offsets;  // channel id -> offset
  std::uint64_t message_index_length = 0;
  std::string compression;  // "zstd" or "" (none)
  std::uint64_t compressed_size = 0;
  std::uint64_t uncompressed_size = 0;
};

struct Statistics {
  std::uint64_t message_count = 0;
  std::uint16_t schema_count = 0;
  std::uint32_t channel_count = 0;
  std::uint32_t attachment_count = 0;
  std::uint32_t metadata_count = 0;
  std::uint32_t chunk_count = 0;
  std::uint64_t message_start_time = 0;  // [ns], 0 if the file has no messages
  std::uint64_t message_end_time = 0;    // [ns]
  std::map<std::uint16_t, std::uint64_t> channel_message_counts;
};

struct Footer {
  std::uint64_t summary_start = 0;
  std::uint64_t summary_offset_start = 0;
  std::uint32_t summary_crc = 0;
};

struct SummaryOffset {
  std::uint8_t group_opcode = 0;
  std::uint64_t group_start = 0;
  std::uint64_t group_length = 0;
};

// Sizes of fixed parts, from the spec's tables.
inline constexpr std::uint64_t kRecordPrefixSize = 1 + 8;   // opcode + content length
inline constexpr std::uint64_t kFooterContentSize = 8 + 8 + 4;
inline constexpr std::uint64_t kMessageFixedSize = 2 + 4 + 8 + 8;

}  // namespace farsight::mcap
