// farsight::mcap against the published layout (https://mcap.dev/spec):
// round trips over many chunks, byte-level record checks, indexed queries,
// files cut short, corruption and write failures.

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <string>
#include <vector>

#include "common/mcap/mcap_encoding.hpp"
#include "common/mcap/mcap_reader.hpp"
#include "common/mcap/mcap_writer.hpp"

namespace farsight::mcap {
namespace {

namespace fs = std::filesystem;
using Bytes = std::vector<std::uint8_t>;

fs::path tempPath(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("farsight_mcap_test_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir / name;
}

Bytes readFile(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return Bytes(std::istreambuf_iterator<char>(in), {});
}

void writeFile(const fs::path& p, const Bytes& b) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(b.size()));
}

std::uint64_t le64(const Bytes& b, std::size_t at) {
  std::uint64_t v = 0;
  for (int i = 0; i < 8; ++i) v |= static_cast<std::uint64_t>(b[at + static_cast<std::size_t>(i)]) << (8 * i);
  return v;
}
std::uint32_t le32(const Bytes& b, std::size_t at) { return static_cast<std::uint32_t>(le64(b, at) & 0xFFFFFFFFU); }
std::uint16_t le16(const Bytes& b, std::size_t at) {
  return static_cast<std::uint16_t>(b[at] | (b[at + 1] << 8));
}

// What the test wrote: one entry per message, in write order.
struct Written {
  std::uint16_t channel_id;
  std::uint32_t sequence;
  std::uint64_t log_time;
  std::uint64_t publish_time;
  Bytes data;
};

const std::vector<std::string> kTopics = {"/a", "/b", "/camera/image"};

// Three channels, `count` messages, payloads 1..97 bytes with a fixed
// pattern; every fifth message is logged 25 ns early so chunks overlap in time.
std::vector<Written> writeFixture(const fs::path& path, Compression compression, int count,
                                  std::uint64_t chunk_size = 8 * 1024) {
  McapWriter::Options opt;
  opt.compression = compression;
  opt.chunk_size_bytes = chunk_size;
  auto w = McapWriter::open(path.string(), opt);
  EXPECT_TRUE(w.ok()) << (w.ok() ? "" : w.error().message);
  auto msg_schema = (*w)->addSchema("std_msgs/msg/String", "ros2msg", "string data\n");
  auto img_schema = (*w)->addSchema("sensor_msgs/msg/Image", "ros2msg", "uint32 height\nuint32 width\n");
  EXPECT_TRUE(msg_schema.ok() && img_schema.ok());
  std::vector<std::uint16_t> ids;
  for (std::size_t c = 0; c < kTopics.size(); ++c) {
    auto id = (*w)->addChannel(c == 2 ? *img_schema : *msg_schema, kTopics[c], "cdr",
                               {{"offered_qos_profiles", "- history: 1\n  depth: " + std::to_string(c) + "\n"}});
    EXPECT_TRUE(id.ok());
    ids.push_back(*id);
  }
  std::vector<Written> out;
  std::vector<std::uint32_t> seq(kTopics.size(), 0);
  for (int i = 0; i < count; ++i) {
    const std::size_t c = static_cast<std::size_t>(i) % kTopics.size();
    Written m;
    m.channel_id = ids[c];
    m.sequence = ++seq[c];
    m.log_time = 1'000'000 + static_cast<std::uint64_t>(i) * 10 - (i % 5 == 4 ? 25 : 0);
    m.publish_time = m.log_time - 3;
    m.data.resize(static_cast<std::size_t>(i % 97) + 1);
    for (std::size_t k = 0; k < m.data.size(); ++k) m.data[k] = static_cast<std::uint8_t>(i * 7 + k * 13 + c);
    const Status s = (*w)->write(m.channel_id, m.log_time, m.publish_time, m.data);
    EXPECT_TRUE(s.ok()) << (s.ok() ? "" : s.error().message);
    out.push_back(std::move(m));
  }
  const Status closed = (*w)->close();
  EXPECT_TRUE(closed.ok()) << (closed.ok() ? "" : closed.error().message);
  return out;
}

void expectSame(const std::vector<Message>& got, const std::vector<Written>& want) {
  ASSERT_EQ(got.size(), want.size());
  for (std::size_t i = 0; i < got.size(); ++i) {
    ASSERT_EQ(got[i].channel_id, want[i].channel_id) << "message " << i;
    ASSERT_EQ(got[i].sequence, want[i].sequence) << "message " << i;
    ASSERT_EQ(got[i].log_time_ns, want[i].log_time) << "message " << i;
    ASSERT_EQ(got[i].publish_time_ns, want[i].publish_time) << "message " << i;
    ASSERT_EQ(got[i].data, want[i].data) << "message " << i;
  }
}

std::vector<Written> byLogTime(std::vector<Written> v) {
  std::stable_sort(v.begin(), v.end(), [](const Written& a, const Written& b) { return a.log_time < b.log_time; });
  return v;
}

ReadOptions query(ReadOrder order, std::vector<std::string> topics = {}, std::uint64_t t0 = 0,
                  std::uint64_t t1 = std::numeric_limits<std::uint64_t>::max()) {
  ReadOptions o;
  o.order = order;
  o.topics = std::move(topics);
  o.start_time_ns = t0;
  o.end_time_ns = t1;
  return o;
}

std::unique_ptr<McapReader> openOk(const fs::path& p) {
  auto r = McapReader::open(p.string());
  EXPECT_TRUE(r.ok()) << (r.ok() ? "" : r.error().message);
  return r.ok() ? std::move(*r) : nullptr;
}

class McapRoundTrip : public ::testing::TestWithParam<Compression> {};

TEST_P(McapRoundTrip, ThousandsOfMessagesOverManyChunks) {
  const auto path = tempPath(GetParam() == Compression::kZstd ? "rt_zstd.mcap" : "rt_none.mcap");
  const auto written = writeFixture(path, GetParam(), 4000);
  auto r = openOk(path);
  ASSERT_TRUE(r);
  EXPECT_TRUE(r->report().summary_used);
  EXPECT_TRUE(r->report().problems.empty());
  EXPECT_EQ(r->header().profile, "ros2");

  ASSERT_EQ(r->schemas().size(), 2U);
  EXPECT_EQ(r->schemas().at(2).name, "sensor_msgs/msg/Image");
  EXPECT_EQ(r->schemas().at(2).encoding, "ros2msg");
  EXPECT_EQ(r->schemas().at(2).data, "uint32 height\nuint32 width\n");
  ASSERT_EQ(r->channels().size(), 3U);
  EXPECT_EQ(r->channels().at(3).topic, "/camera/image");
  EXPECT_EQ(r->channels().at(3).schema_id, 2);
  EXPECT_EQ(r->channels().at(3).message_encoding, "cdr");
  EXPECT_EQ(r->channels().at(2).metadata.at("offered_qos_profiles"), "- history: 1\n  depth: 1\n");

  const Statistics& st = r->statistics();
  EXPECT_EQ(st.message_count, 4000U);
  EXPECT_EQ(st.channel_message_counts.at(1), 1334U);
  EXPECT_EQ(st.channel_message_counts.at(2), 1333U);
  EXPECT_EQ(st.channel_message_counts.at(3), 1333U);
  EXPECT_EQ(st.message_start_time, 1'000'000U);
  EXPECT_EQ(st.message_end_time, 1'000'000U + 3998 * 10);  // the last message is one logged early
  EXPECT_EQ(st.chunk_count, r->chunks().size());
  ASSERT_GT(r->chunks().size(), 20U);
  for (const auto& c : r->chunks()) {
    EXPECT_EQ(c.compression, GetParam() == Compression::kZstd ? "zstd" : "");
    if (GetParam() == Compression::kZstd) {
      EXPECT_LT(c.compressed_size, c.uncompressed_size);
    } else {
      EXPECT_EQ(c.compressed_size, c.uncompressed_size);
    }
    EXPECT_FALSE(c.message_index_offsets.empty());
  }

  auto file_order = r->readMessages(query(ReadOrder::kFile));
  ASSERT_TRUE(file_order.ok()) << file_order.error().message;
  expectSame(*file_order, written);

  auto time_order = r->readMessages();
  ASSERT_TRUE(time_order.ok()) << time_order.error().message;
  expectSame(*time_order, byLogTime(written));
}

INSTANTIATE_TEST_SUITE_P(Compression, McapRoundTrip, ::testing::Values(Compression::kZstd, Compression::kNone),
                         [](const auto& param_info) { return param_info.param == Compression::kZstd ? "Zstd" : "None"; });

TEST(McapRoundTrip, EmptyFileHasASummaryAndNoMessages) {
  const auto path = tempPath("empty.mcap");
  auto w = McapWriter::open(path.string());
  ASSERT_TRUE(w.ok());
  ASSERT_TRUE((*w)->close().ok());
  auto r = openOk(path);
  ASSERT_TRUE(r);
  EXPECT_TRUE(r->report().summary_used);
  EXPECT_EQ(r->statistics().message_count, 0U);
  auto msgs = r->readMessages();
  ASSERT_TRUE(msgs.ok());
  EXPECT_TRUE(msgs->empty());
}

TEST(McapFormat, Crc32IsTheIeeeOne) {
  const std::string check = "123456789";
  EXPECT_EQ(crc32Update(0, std::span(reinterpret_cast<const std::uint8_t*>(check.data()), check.size())),
            0xCBF43926U);
}

// One uncompressed message, checked byte by byte against the spec's tables.
TEST(McapFormat, MagicHeaderChunkMessageAndFooterFollowTheSpecLayout) {
  const auto path = tempPath("layout.mcap");
  McapWriter::Options opt;
  opt.compression = Compression::kNone;
  opt.library = "lib";
  auto w = McapWriter::open(path.string(), opt);
  ASSERT_TRUE(w.ok());
  auto sid = (*w)->addSchema("pkg/msg/T", "ros2msg", "int8 x");
  ASSERT_TRUE(sid.ok());
  auto cid = (*w)->addChannel(*sid, "/t", "cdr", {{"k", "v"}});
  ASSERT_TRUE(cid.ok());
  const Bytes payload = {0xDE, 0xAD, 0xBE, 0xEF};
  ASSERT_TRUE((*w)->write(*cid, 0x1122334455667788ULL, 0x0102030405060708ULL, payload).ok());
  ASSERT_TRUE((*w)->close().ok());
  const Bytes b = readFile(path);

  const Bytes magic(std::begin(kMagic), std::end(kMagic));
  EXPECT_EQ(Bytes(b.begin(), b.begin() + 8), (Bytes{0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'}));
  EXPECT_EQ(Bytes(b.end() - 8, b.end()), magic);

  // Header: op 0x01, uint64 length, String profile, String library.
  std::size_t p = 8;
  EXPECT_EQ(b[p], 0x01);
  EXPECT_EQ(le64(b, p + 1), 4U + 4 + 4 + 3);
  EXPECT_EQ(le32(b, p + 9), 4U);
  EXPECT_EQ(std::string(b.begin() + 21, b.begin() + 25), "ros2");
  EXPECT_EQ(le32(b, p + 17), 3U);
  p += 9 + le64(b, p + 1);

  // Chunk: start, end, uncompressed_size, uncompressed_crc, compression, records.
  ASSERT_EQ(b[p], 0x06);
  const std::size_t chunk = p;
  EXPECT_EQ(le64(b, p + 9), 0x1122334455667788ULL);
  EXPECT_EQ(le64(b, p + 17), 0x1122334455667788ULL);
  const std::uint64_t usize = le64(b, p + 25);
  const std::uint32_t crc = le32(b, p + 33);
  EXPECT_EQ(le32(b, p + 37), 0U);  // "" = no compression
  EXPECT_EQ(le64(b, p + 41), usize);
  const std::size_t rec = p + 49;
  EXPECT_EQ(crc, crc32Update(0, std::span(b.data() + rec, usize)));

  // Schema inside the chunk: id, name, encoding, data.
  std::size_t q = rec;
  ASSERT_EQ(b[q], 0x03);
  EXPECT_EQ(le16(b, q + 9), 1);
  EXPECT_EQ(le32(b, q + 11), 9U);
  EXPECT_EQ(std::string(b.begin() + static_cast<long>(q) + 15, b.begin() + static_cast<long>(q) + 24), "pkg/msg/T");
  q += 9 + le64(b, q + 1);
  // Channel: id, schema_id, topic, message_encoding, Map<string,string> metadata.
  ASSERT_EQ(b[q], 0x04);
  EXPECT_EQ(le16(b, q + 9), 1);
  EXPECT_EQ(le16(b, q + 11), 1);
  EXPECT_EQ(le32(b, q + 13), 2U);  // "/t"
  EXPECT_EQ(le32(b, q + 19), 3U);  // "cdr"
  EXPECT_EQ(le32(b, q + 26), 4U + 1 + 4 + 1);  // map byte length: "k" and "v" as Strings
  q += 9 + le64(b, q + 1);
  // Message: channel_id, sequence, log_time, publish_time, data (to the record's end).
  ASSERT_EQ(b[q], 0x05);
  EXPECT_EQ(le64(b, q + 1), 2U + 4 + 8 + 8 + payload.size());
  EXPECT_EQ(le16(b, q + 9), 1);
  EXPECT_EQ(le32(b, q + 11), 1U);
  EXPECT_EQ(le64(b, q + 15), 0x1122334455667788ULL);
  EXPECT_EQ(le64(b, q + 23), 0x0102030405060708ULL);
  EXPECT_EQ(Bytes(b.begin() + static_cast<long>(q) + 31, b.begin() + static_cast<long>(q) + 35), payload);
  EXPECT_EQ(q + 35, rec + usize);

  // Message Index after the chunk: channel_id, Array<Tuple<Timestamp, uint64>>.
  std::size_t mi = chunk + 9 + le64(b, chunk + 1);
  ASSERT_EQ(b[mi], 0x07);
  EXPECT_EQ(le16(b, mi + 9), 1);
  EXPECT_EQ(le32(b, mi + 11), 16U);
  EXPECT_EQ(le64(b, mi + 15), 0x1122334455667788ULL);
  EXPECT_EQ(le64(b, mi + 23), q - rec);  // offset into the uncompressed records
  const std::size_t data_end = mi + 9 + le64(b, mi + 1);
  ASSERT_EQ(b[data_end], 0x0F);
  EXPECT_EQ(le32(b, data_end + 9), crc32Update(0, std::span(b.data(), data_end)));

  // Footer: summary_start, summary_offset_start, summary_crc.
  const std::size_t footer = b.size() - 8 - 29;
  ASSERT_EQ(b[footer], 0x02);
  EXPECT_EQ(le64(b, footer + 1), 20U);
  const std::uint64_t summary_start = le64(b, footer + 9);
  const std::uint64_t summary_offset_start = le64(b, footer + 17);
  EXPECT_EQ(summary_start, data_end + 13);
  EXPECT_EQ(b[summary_start], 0x03);       // Schemas first
  EXPECT_EQ(b[summary_offset_start], 0x0E);  // Summary Offset records
  EXPECT_EQ(le32(b, footer + 25),
            crc32Update(0, std::span(b.data() + summary_start, footer + 25 - summary_start)));
}

class McapIndexed : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    path_ = new fs::path(tempPath("indexed.mcap"));
    written_ = new std::vector<Written>(writeFixture(*path_, Compression::kZstd, 3000));
  }
  static void TearDownTestSuite() {
    delete path_;
    delete written_;
  }
  static std::vector<Written> expected(const std::vector<std::uint16_t>& ids, std::uint64_t t0, std::uint64_t t1) {
    std::vector<Written> out;
    for (const auto& m : byLogTime(*written_)) {
      if (std::find(ids.begin(), ids.end(), m.channel_id) != ids.end() && m.log_time >= t0 && m.log_time <= t1) {
        out.push_back(m);
      }
    }
    return out;
  }
  static fs::path* path_;
  static std::vector<Written>* written_;
};
fs::path* McapIndexed::path_ = nullptr;
std::vector<Written>* McapIndexed::written_ = nullptr;

TEST_F(McapIndexed, TopicAndTimeQueriesReturnExactlyTheRightMessages) {
  auto r = openOk(*path_);
  ASSERT_TRUE(r);
  ASSERT_TRUE(r->report().summary_used);
  struct Query {
    std::vector<std::string> topics;
    std::vector<std::uint16_t> ids;
    std::uint64_t t0, t1;
  };
  const std::vector<Query> queries = {
      {{"/b"}, {2}, 0, UINT64_MAX},
      {{"/camera/image"}, {3}, 1'005'000, 1'012'345},
      {{"/a", "/camera/image"}, {1, 3}, 1'020'000, 1'020'000 + 95},  // straddles the early-logged messages
      {{}, {1, 2, 3}, 1'029'960, 1'029'990},                          // the last few
      {{"/b"}, {2}, 2'000'000, 3'000'000},                             // after the end: nothing
      {{"/nope"}, {}, 0, UINT64_MAX},
  };
  for (const auto& q : queries) {
    auto got = r->readMessages(query(ReadOrder::kLogTime, q.topics, q.t0, q.t1));
    ASSERT_TRUE(got.ok()) << got.error().message;
    SCOPED_TRACE("query from " + std::to_string(q.t0) + " to " + std::to_string(q.t1));
    expectSame(*got, expected(q.ids, q.t0, q.t1));
  }
}

TEST_F(McapIndexed, VisitorCanStopEarly) {
  auto r = openOk(*path_);
  ASSERT_TRUE(r);
  int seen = 0;
  ASSERT_TRUE(r->forEachMessage({}, [&](const MessageView&) { return ++seen < 10; }).ok());
  EXPECT_EQ(seen, 10);
}

// A copy of `src` cut to its first `size` bytes.
fs::path truncatedCopy(const Bytes& src, std::size_t size, const std::string& name) {
  const auto p = tempPath(name);
  writeFile(p, Bytes(src.begin(), src.begin() + static_cast<long>(size)));
  return p;
}

TEST(McapTruncated, ReadsUpToTheLastCompleteChunkAndReportsTheRest) {
  const auto path = tempPath("full.mcap");
  const auto written = writeFixture(path, Compression::kZstd, 3000);
  const Bytes full = readFile(path);
  auto ref = openOk(path);
  ASSERT_TRUE(ref);
  const auto chunks = ref->chunks();
  ASSERT_GT(chunks.size(), 10U);
  const std::size_t k = chunks.size() / 2;

  auto countAt = [&](std::size_t size, const std::string& name, std::vector<std::string>* problems) {
    auto r = openOk(truncatedCopy(full, size, name));
    EXPECT_TRUE(r);
    if (!r) return std::size_t{0};
    EXPECT_FALSE(r->report().summary_used);
    if (problems) *problems = r->report().problems;
    auto got = r->readMessages(query(ReadOrder::kFile));
    EXPECT_TRUE(got.ok());
    // Always a prefix of what was written, with the statistics to match.
    EXPECT_LE(got->size(), written.size());
    expectSame(*got, std::vector<Written>(written.begin(), written.begin() + static_cast<long>(got->size())));
    EXPECT_EQ(r->statistics().message_count, got->size());
    EXPECT_EQ(r->report().file_size, size);
    return got->size();
  };

  const std::size_t at_boundary = countAt(chunks[k].chunk_start_offset, "cut_boundary.mcap", nullptr);
  std::vector<std::string> problems;
  // Mid-chunk: chunk k is skipped and reported by offset.
  const std::size_t mid = countAt(chunks[k].chunk_start_offset + chunks[k].chunk_length / 2, "cut_mid.mcap",
                                  &problems);
  EXPECT_EQ(mid, at_boundary);
  ASSERT_FALSE(problems.empty());
  const std::string joined = [&] {
    std::string s;
    for (const auto& p : problems) s += p + "\n";
    return s;
  }();
  EXPECT_NE(joined.find("Chunk (0x06) at offset " + std::to_string(chunks[k].chunk_start_offset)), std::string::npos)
      << joined;
  EXPECT_NE(joined.find("runs past the end of the file"), std::string::npos) << joined;
  EXPECT_NE(joined.find("no Data End"), std::string::npos) << joined;
  {
    auto r = openOk(truncatedCopy(full, chunks[k].chunk_start_offset + chunks[k].chunk_length / 2, "cut_mid2.mcap"));
    ASSERT_TRUE(r);
    EXPECT_EQ(r->report().readable_end, chunks[k].chunk_start_offset);
    EXPECT_EQ(r->report().bytesLost(), chunks[k].chunk_length / 2);
    EXPECT_EQ(r->chunks().size(), k);
  }

  // Right after chunk k's record, before its message indexes: chunk k counts.
  const std::size_t after_chunk = countAt(chunks[k].chunk_start_offset + chunks[k].chunk_length, "cut_after.mcap",
                                          nullptr);
  const std::size_t next_boundary = countAt(chunks[k + 1].chunk_start_offset, "cut_next.mcap", nullptr);
  EXPECT_GT(after_chunk, at_boundary);
  EXPECT_EQ(after_chunk, next_boundary);
  // Inside a message index: the chunk before it still counts.
  EXPECT_EQ(countAt(chunks[k].chunk_start_offset + chunks[k].chunk_length + 5, "cut_index.mcap", nullptr),
            after_chunk);

  // After the last chunk's indexes, before Data End and the summary: everything.
  const auto& last = chunks.back();
  const std::size_t data_end = last.chunk_start_offset + last.chunk_length + last.message_index_length;
  ASSERT_EQ(full[data_end], 0x0F);
  EXPECT_EQ(countAt(data_end, "cut_before_summary.mcap", nullptr), written.size());
  // Inside the summary: Data End was reached, nothing is lost.
  std::vector<std::string> summary_problems;
  EXPECT_EQ(countAt(data_end + 40, "cut_in_summary.mcap", &summary_problems), written.size());
  ASSERT_EQ(summary_problems.size(), 1U);
  EXPECT_NE(summary_problems[0].find("no closing magic"), std::string::npos) << summary_problems[0];

  // Cut inside the Header: an error, not an empty file.
  auto bad = McapReader::open(truncatedCopy(full, 12, "cut_header.mcap").string());
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().message.find("Header"), std::string::npos) << bad.error().message;
}

// Every cut point of a small file: open() either fails with a message or
// yields a prefix of what was written; never a crash.
TEST(McapTruncated, EveryCutPointGivesAPrefixOrAnError) {
  const auto path = tempPath("small.mcap");
  const auto written = writeFixture(path, Compression::kZstd, 120, 512);
  const Bytes full = readFile(path);
  std::size_t previous = 0;
  for (std::size_t size = 0; size <= full.size(); size += 19) {
    const auto cut = truncatedCopy(full, size, "small_cut.mcap");
    auto r = McapReader::open(cut.string());
    if (!r.ok()) {
      EXPECT_FALSE(r.error().message.empty());
      EXPECT_LT(size, 8U + 9 + 8 + 8 + 13 + 1) << "only a cut inside the magic or Header fails: " << r.error().message;
      continue;
    }
    auto got = (*r)->readMessages(query(ReadOrder::kFile));
    ASSERT_TRUE(got.ok()) << "cut at " << size << ": " << got.error().message;
    ASSERT_LE(got->size(), written.size());
    expectSame(*got, std::vector<Written>(written.begin(), written.begin() + static_cast<long>(got->size())));
    EXPECT_GE(got->size(), previous) << "cut at " << size;
    previous = got->size();
  }
  EXPECT_EQ(previous, written.size());
}

// Flipped bytes anywhere: an error or messages, never a crash.
TEST(McapCorrupt, FlippedBytesNeverCrash) {
  const auto path = tempPath("flip_src.mcap");
  writeFixture(path, Compression::kZstd, 120, 512);
  const Bytes full = readFile(path);
  for (std::size_t at = 0; at < full.size(); at += 17) {
    Bytes b = full;
    b[at] ^= 0xA5;
    const auto p = tempPath("flip.mcap");
    writeFile(p, b);
    auto r = McapReader::open(p.string());
    if (!r.ok()) {
      EXPECT_FALSE(r.error().message.empty());
      continue;
    }
    auto got = (*r)->readMessages();
    if (!got.ok()) {
      EXPECT_FALSE(got.error().message.empty());
    }
  }
}

TEST(McapCorrupt, ChunkCrcMismatchIsAnErrorNamingTheChunk) {
  const auto path = tempPath("crc.mcap");
  writeFixture(path, Compression::kNone, 500);
  auto ref = openOk(path);
  ASSERT_TRUE(ref);
  const ChunkIndex c = ref->chunks().at(2);
  Bytes b = readFile(path);
  b[c.chunk_start_offset + c.chunk_length - 3] ^= 0xFF;  // a payload byte of the chunk's last message
  writeFile(path, b);

  auto r = openOk(path);  // the summary is intact
  ASSERT_TRUE(r);
  auto msgs = r->readMessages();
  ASSERT_FALSE(msgs.ok());
  EXPECT_NE(msgs.error().message.find("Chunk (0x06) at offset " + std::to_string(c.chunk_start_offset)),
            std::string::npos)
      << msgs.error().message;
  EXPECT_NE(msgs.error().message.find("CRC mismatch"), std::string::npos) << msgs.error().message;
  // A query that needs only the first chunk still works.
  auto first = r->readMessages(query(ReadOrder::kLogTime, {}, 0, ref->chunks().at(0).message_end_time - 30));
  EXPECT_TRUE(first.ok());

  // A scan (no summary) rejects the file at the same chunk.
  const auto cut = truncatedCopy(b, static_cast<std::size_t>(ref->chunks().back().chunk_start_offset), "crc_cut.mcap");
  auto scanned = McapReader::open(cut.string());
  ASSERT_FALSE(scanned.ok());
  EXPECT_NE(scanned.error().message.find("CRC mismatch"), std::string::npos) << scanned.error().message;
}

TEST(McapCorrupt, SummaryCrcMismatchFallsBackToAScan) {
  const auto path = tempPath("summary_crc.mcap");
  const auto written = writeFixture(path, Compression::kZstd, 800);
  Bytes b = readFile(path);
  const std::size_t footer = b.size() - 8 - 29;
  const std::uint64_t summary_start = le64(b, footer + 9);
  b[summary_start + 20] ^= 0x01;  // inside the first Schema of the summary
  writeFile(path, b);
  auto r = openOk(path);
  ASSERT_TRUE(r);
  EXPECT_FALSE(r->report().summary_used);
  ASSERT_FALSE(r->report().problems.empty());
  EXPECT_NE(r->report().problems[0].find("summary CRC mismatch"), std::string::npos) << r->report().problems[0];
  auto msgs = r->readMessages(query(ReadOrder::kFile));
  ASSERT_TRUE(msgs.ok());
  expectSame(*msgs, written);
}

TEST(McapCorrupt, BadMagicAndUnknownCompressionAreRejected) {
  const auto path = tempPath("magic.mcap");
  writeFixture(path, Compression::kZstd, 300);
  Bytes b = readFile(path);
  Bytes bad_magic = b;
  bad_magic[1] = 'X';
  writeFile(tempPath("bad_magic.mcap"), bad_magic);
  auto r = McapReader::open(tempPath("bad_magic.mcap").string());
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("bad magic at offset 0"), std::string::npos) << r.error().message;

  // Rename the first chunk's compression "zstd" -> "zstx".
  auto ok = openOk(path);
  ASSERT_TRUE(ok);
  const std::uint64_t chunk = ok->chunks().at(0).chunk_start_offset;
  const std::size_t name_at = chunk + 9 + 8 + 8 + 8 + 4 + 4;
  ASSERT_EQ(std::string(b.begin() + static_cast<long>(name_at), b.begin() + static_cast<long>(name_at) + 4), "zstd");
  b[name_at + 3] = 'x';
  writeFile(path, b);
  auto r2 = openOk(path);
  ASSERT_TRUE(r2);
  auto msgs = r2->readMessages();
  ASSERT_FALSE(msgs.ok());
  EXPECT_NE(msgs.error().message.find("unknown compression 'zstx'"), std::string::npos) << msgs.error().message;
  EXPECT_NE(msgs.error().message.find("offset " + std::to_string(chunk)), std::string::npos) << msgs.error().message;
}

TEST(McapWriteErrors, DevFullGivesAClearError) {
  auto w = McapWriter::open("/dev/full");
  ASSERT_FALSE(w.ok());
  EXPECT_NE(w.error().message.find("/dev/full"), std::string::npos) << w.error().message;
  EXPECT_NE(w.error().message.find(std::strerror(ENOSPC)), std::string::npos) << w.error().message;

  auto missing = McapWriter::open("/nonexistent-dir/x.mcap");
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.error().message.find("/nonexistent-dir/x.mcap"), std::string::npos);
}

TEST(McapWriteErrors, FullDiskMidRecordingKeepsTheCompleteChunks) {
  // RLIMIT_FSIZE makes the file "full" at 64 KiB: write() fails with EFBIG.
  const auto path = tempPath("full_disk.mcap");
  rlimit old{};
  ASSERT_EQ(::getrlimit(RLIMIT_FSIZE, &old), 0);
  auto old_handler = ::signal(SIGXFSZ, SIG_IGN);
  rlimit lim = old;
  lim.rlim_cur = 64 * 1024;
  ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &lim), 0);

  McapWriter::Options opt;
  opt.compression = Compression::kNone;
  opt.chunk_size_bytes = 4096;
  auto w = McapWriter::open(path.string(), opt);
  Status failed = okStatus();
  int written = 0;
  if (w.ok()) {
    auto sid = (*w)->addSchema("s", "ros2msg", "");
    auto cid = (*w)->addChannel(*sid, "/x", "cdr");
    const Bytes payload(100, 0x5A);
    for (int i = 0; i < 5000 && failed.ok(); ++i) {
      failed = (*w)->write(*cid, static_cast<std::uint64_t>(i), static_cast<std::uint64_t>(i), payload);
      if (failed.ok()) ++written;
    }
  }
  ::setrlimit(RLIMIT_FSIZE, &old);
  ::signal(SIGXFSZ, old_handler);
  ASSERT_TRUE(w.ok()) << w.error().message;
  ASSERT_FALSE(failed.ok()) << "the limit never hit";
  EXPECT_NE(failed.error().message.find(path.string()), std::string::npos) << failed.error().message;
  EXPECT_NE(failed.error().message.find(std::strerror(EFBIG)), std::string::npos) << failed.error().message;
  // Refuses further work, and close() says the summary is missing.
  EXPECT_FALSE((*w)->write(1, 0, 0, Bytes(1)).ok());
  const Status closed = (*w)->close();
  ASSERT_FALSE(closed.ok());
  EXPECT_NE(closed.error().message.find("without its summary"), std::string::npos) << closed.error().message;

  auto r = openOk(path);
  ASSERT_TRUE(r);
  EXPECT_FALSE(r->report().summary_used);
  auto msgs = r->readMessages(query(ReadOrder::kFile));
  ASSERT_TRUE(msgs.ok()) << msgs.error().message;
  EXPECT_GT(msgs->size(), 100U);
  EXPECT_LE(msgs->size(), static_cast<std::size_t>(written));
  for (std::size_t i = 0; i < msgs->size(); ++i) ASSERT_EQ((*msgs)[i].log_time_ns, i);
}

TEST(McapWriteErrors, UnknownIdsAreRejected) {
  auto w = McapWriter::open(tempPath("ids.mcap").string());
  ASSERT_TRUE(w.ok());
  EXPECT_FALSE((*w)->addChannel(7, "/t", "cdr").ok());
  EXPECT_FALSE((*w)->write(1, 0, 0, Bytes(1)).ok());
  auto cid = (*w)->addChannel(0, "/t", "cdr");  // no schema is allowed
  ASSERT_TRUE(cid.ok());
  EXPECT_TRUE((*w)->write(*cid, 0, 0, Bytes(1)).ok());
  EXPECT_TRUE((*w)->close().ok());
}

}  // namespace
}  // namespace farsight::mcap
