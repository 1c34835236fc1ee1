// An MCAP file from farsight::mcap, read by an independent implementation:
// @mcap/core's indexed reader (npm, installed in tests/mcap_js by `make deps`).
// Skips only when node or those modules are absent.

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "common/mcap/mcap_writer.hpp"

namespace farsight::mcap {
namespace {

namespace fs = std::filesystem;

struct CommandRun {
  int exit_code = -1;
  std::string output;
};

CommandRun runCommand(const std::string& cmd) {
  CommandRun r;
  FILE* p = ::popen((cmd + " 2>&1").c_str(), "r");
  if (!p) return r;
  char buf[4096];
  std::size_t n = 0;
  while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) r.output.append(buf, n);
  const int status = ::pclose(p);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

std::string hex(const std::vector<std::uint8_t>& b) {
  static const char* digits = "0123456789abcdef";
  std::string s;
  for (auto v : b) {
    s += digits[v >> 4];
    s += digits[v & 15];
  }
  return s;
}

TEST(McapJsReader, McapCoreIndexedReaderReadsOurFile) {
  const fs::path js_dir = FARSIGHT_MCAP_JS_DIR;
  if (runCommand("node --version").exit_code != 0) GTEST_SKIP() << "node is not installed";
  if (!fs::exists(js_dir / "node_modules/@mcap/core/package.json") ||
      !fs::exists(js_dir / "node_modules/@foxglove/wasm-zstd/package.json")) {
    GTEST_SKIP() << "npm modules missing in " << js_dir.string() << "/node_modules (run `make deps`; npm unreachable?)";
  }

  const fs::path dir = fs::temp_directory_path() / ("farsight_mcap_js_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path file = dir / "recording.mcap";

  struct Topic {
    std::string name, schema;
  };
  const std::vector<Topic> topics = {{"/stereo/points", "sensor_msgs/msg/PointCloud2"},
                                     {"/camera/left/image_raw", "sensor_msgs/msg/Image"},
                                     {"/map", "nav_msgs/msg/OccupancyGrid"}};
  McapWriter::Options opt;
  opt.chunk_size_bytes = 16 * 1024;
  auto w = McapWriter::open(file.string(), opt);
  ASSERT_TRUE(w.ok()) << w.error().message;
  std::vector<std::uint16_t> ids;
  for (const auto& t : topics) {
    auto sid = (*w)->addSchema(t.schema, "ros2msg", "# " + t.schema + "\n");
    ASSERT_TRUE(sid.ok());
    auto cid = (*w)->addChannel(*sid, t.name, "cdr", {{"offered_qos_profiles", ""}});
    ASSERT_TRUE(cid.ok());
    ids.push_back(*cid);
  }
  const int count = 1500;
  std::vector<std::vector<std::vector<std::uint8_t>>> payloads(topics.size());
  for (int i = 0; i < count; ++i) {
    const std::size_t c = static_cast<std::size_t>(i) % topics.size();
    std::vector<std::uint8_t> data(static_cast<std::size_t>(40 + i % 61));
    for (std::size_t k = 0; k < data.size(); ++k) data[k] = static_cast<std::uint8_t>(i * 11 + k * 3 + c);
    const std::uint64_t t = 5'000'000'000ULL + static_cast<std::uint64_t>(i) * 1'000'000;
    ASSERT_TRUE((*w)->write(ids[c], t, t, data).ok());
    payloads[c].push_back(std::move(data));
  }
  ASSERT_TRUE((*w)->close().ok());

  // The window [5.1 s, 5.2 s] covers i = 100..200; count those on the image topic.
  int in_window = 0;
  for (int i = 100; i <= 200; ++i) in_window += (i % 3 == 1) ? 1 : 0;
  std::ostringstream json;
  json << R"({"profile": "ros2", "messageCount": )" << count << R"(, "channels": [)";
  for (std::size_t c = 0; c < topics.size(); ++c) {
    json << (c ? ", " : "") << R"({"topic": ")" << topics[c].name << R"(", "schemaName": ")" << topics[c].schema
         << R"(", "schemaEncoding": "ros2msg", "messageEncoding": "cdr", "count": )" << payloads[c].size() << "}";
  }
  json << R"(], "payloads": [)";
  json << R"({"topic": ")" << topics[0].name << R"(", "index": 0, "hex": ")" << hex(payloads[0][0]) << R"("}, )";
  json << R"({"topic": ")" << topics[1].name << R"(", "index": 321, "hex": ")" << hex(payloads[1][321]) << R"("}, )";
  json << R"({"topic": ")" << topics[2].name << R"(", "index": 499, "hex": ")" << hex(payloads[2][499]) << R"("}], )";
  json << R"("windows": [{"topic": ")" << topics[1].name
       << R"(", "startTime": "5100000000", "endTime": "5200000000", "count": )" << in_window << "}]}";
  const fs::path expect = dir / "expect.json";
  std::ofstream(expect) << json.str();

  const CommandRun run = runCommand("node " + (js_dir / "check_mcap.js").string() + " " + file.string() + " " +
                             expect.string());
  std::printf("%s", run.output.c_str());
  EXPECT_EQ(run.exit_code, 0) << run.output;
  EXPECT_NE(run.output.find("all checks passed"), std::string::npos);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace farsight::mcap
