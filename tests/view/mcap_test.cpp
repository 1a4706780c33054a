// MCAP recordings (view/mcap.hpp): what is written is read back, a file cut at any byte reads to its last
// complete record, and what is not MCAP, or breaks it, is refused with the file's name.
#include "pursuit/view/mcap.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <thread>

namespace pursuit::view {
namespace {

namespace fs = std::filesystem;

class Mcap : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("pursuit_mcap_test_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string file(const std::string& name) const { return (dir_ / name).string(); }

  fs::path dir_;
};

std::vector<ChannelMessage> someMessages() {
  std::vector<ChannelMessage> out;
  for (std::uint16_t i = 0; i < 12; ++i) {
    const auto channel = static_cast<std::uint16_t>(1 + i % channels().size());
    out.push_back({channel, 1'000'000'000ull + i * 10, 1'000'000'000ull + i * 10 - 3,
                   std::string(i * 7 % 23, static_cast<char>('a' + i))});
  }
  out.push_back({channelOf(Derived::kGrid), 2'000'000'000ull, 2'000'000'000ull, std::string("\0\1{}", 4)});
  return out;
}

void record(const std::string& path, const std::vector<ChannelMessage>& messages) {
  auto writer = McapWriter::create(path);
  ASSERT_TRUE(writer) << writer.error().message;
  for (const ChannelMessage& m : messages) ASSERT_TRUE(writer.value()->write(m));
  EXPECT_EQ(writer.value()->messages(), messages.size());
  ASSERT_TRUE(writer.value()->close());
}

std::string contentOf(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// Every message of `path`, or the first error.
Result<std::vector<ChannelMessage>> readAll(const std::string& path, bool* truncated = nullptr) {
  auto reader = McapReader::open(path);
  if (!reader) return reader.error();
  std::vector<ChannelMessage> out;
  while (true) {
    auto next = reader.value()->next();
    if (!next) return next.error();
    if (!next.value()) break;
    out.push_back(*next.value());
  }
  if (truncated) *truncated = reader.value()->truncated();
  return out;
}

void expectSame(const std::vector<ChannelMessage>& got, const std::vector<ChannelMessage>& want,
                std::size_t n) {
  ASSERT_EQ(got.size(), n);
  for (std::size_t i = 0; i < n; ++i) {
    EXPECT_EQ(got[i].channel, want[i].channel) << i;
    EXPECT_EQ(got[i].log_time_ns, want[i].log_time_ns) << i;
    EXPECT_EQ(got[i].publish_time_ns, want[i].publish_time_ns) << i;
    EXPECT_EQ(got[i].data, want[i].data) << i;
  }
}

// Where each record of an MCAP file ends (opcode, then its end), from its prefixes.
std::vector<std::pair<int, std::size_t>> recordEnds(const std::string& bytes) {
  std::vector<std::pair<int, std::size_t>> out;
  for (std::size_t at = 8; at + 9 <= bytes.size() - 8;) {
    std::uint64_t length = 0;
    std::memcpy(&length, bytes.data() + at + 1, 8);
    out.emplace_back(static_cast<unsigned char>(bytes[at]), at + 9 + length);
    at += 9 + length;
  }
  return out;
}

TEST_F(Mcap, WhatIsWrittenIsReadBack) {
  const auto messages = someMessages();
  record(file("run.mcap"), messages);
  bool truncated = true;
  auto got = readAll(file("run.mcap"), &truncated);
  ASSERT_TRUE(got) << got.error().message;
  expectSame(got.value(), messages, messages.size());
  EXPECT_FALSE(truncated);
  auto reader = McapReader::open(file("run.mcap"));
  ASSERT_TRUE(reader);
  for (const Channel& c : channels()) EXPECT_TRUE(reader.value()->hasChannel(c.id)) << c.topic;
  const std::string bytes = contentOf(file("run.mcap"));
  EXPECT_EQ(bytes.substr(0, 8), std::string("\x89MCAP0\r\n"));
  EXPECT_EQ(bytes.substr(bytes.size() - 8), std::string("\x89MCAP0\r\n"));
  EXPECT_NE(bytes.find("pursuit "), std::string::npos);  // the Header's library
  // The records: Header, 11 Schemas, 11 Channels, the messages, DataEnd, the summary, 3 Summary Offsets,
  // the Footer.
  const auto ends = recordEnds(bytes);
  ASSERT_EQ(ends.size(), 1 + 22 + messages.size() + 1 + 23 + 3 + 1);
  EXPECT_EQ(ends.front().first, 0x01);
  EXPECT_EQ(ends[23].first, 0x05);
  EXPECT_EQ(ends[23 + messages.size()].first, 0x0f);
  EXPECT_EQ(ends.back().first, 0x02);
}

TEST_F(Mcap, AFileCutAtAnyByteReadsToItsLastCompleteRecord) {
  const auto messages = someMessages();
  record(file("run.mcap"), messages);
  const std::string bytes = contentOf(file("run.mcap"));
  const auto ends = recordEnds(bytes);
  fs::copy_file(file("run.mcap"), file("cut.mcap"));
  for (std::size_t n = bytes.size(); n-- > 0;) {  // shorter and shorter
    fs::resize_file(file("cut.mcap"), n);
    bool truncated = false;
    auto got = readAll(file("cut.mcap"), &truncated);
    if (n < 8) {
      ASSERT_FALSE(got) << n;
      continue;
    }
    ASSERT_TRUE(got) << "cut at " << n << ": " << got.error().message;
    std::size_t complete = 0;
    for (const auto& [op, end] : ends) complete += op == 0x05 && end <= n;
    expectSame(got.value(), messages, complete);
    EXPECT_TRUE(truncated) << n;
  }
}

TEST_F(Mcap, WhatIsNotMcapIsRefused) {
  std::ofstream(file("trace.jsonl")) << "{\"tick\": 0}\n{\"tick\": 1}\n";
  std::ofstream(file("empty.mcap")).flush();
  for (const std::string& path : {file("trace.jsonl"), file("empty.mcap"), dir_.string()}) {
    auto reader = McapReader::open(path);
    ASSERT_FALSE(reader) << path;
    EXPECT_NE(reader.error().message.find(path + " is not an MCAP file"), std::string::npos)
        << reader.error().message;
  }
  auto missing = McapReader::open(file("missing.mcap"));
  ASSERT_FALSE(missing);
  EXPECT_NE(missing.error().message.find("missing.mcap: No such file"), std::string::npos);
}

TEST_F(Mcap, ABrokenRecordIsAnError) {
  const auto messages = someMessages();
  record(file("run.mcap"), messages);
  std::string bytes = contentOf(file("run.mcap"));
  const auto ends = recordEnds(bytes);
  const std::size_t message_at = ends[22].second;  // after the header, the schemas and the channels
  ASSERT_EQ(bytes[message_at], 0x05);
  const std::uint64_t three = 3;  // a Message record too short for its channel, sequence and times
  std::memcpy(bytes.data() + message_at + 1, &three, 8);
  std::ofstream(file("broken.mcap"), std::ios::binary).write(bytes.data(), static_cast<long>(bytes.size()));
  auto got = readAll(file("broken.mcap"));
  ASSERT_FALSE(got);
  EXPECT_NE(got.error().message.find("broken.mcap: broken MCAP at byte " + std::to_string(message_at)),
            std::string::npos)
      << got.error().message;
}

TEST_F(Mcap, WriteErrorsNameTheFileAndWhy) {
  auto nowhere = McapWriter::create(file("no/such/dir.mcap"));
  ASSERT_FALSE(nowhere);
  EXPECT_NE(nowhere.error().message.find("no/such/dir.mcap: No such file or directory"), std::string::npos)
      << nowhere.error().message;
  auto full = McapWriter::create("/dev/full");
  if (!full) GTEST_SKIP() << "no /dev/full: " << full.error().message;
  // The flusher writes within kFlushPeriod; the writes after it fail with its error.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  Status written;
  while (written && std::chrono::steady_clock::now() < deadline) {
    written = full.value()->write({1, 1, 1, std::string(1000, 'x')});
    if (written) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  ASSERT_FALSE(written) << "no error from /dev/full within 10 s";
  EXPECT_NE(written.error().message.find("/dev/full: No space left on device"), std::string::npos)
      << written.error().message;
  Status closed = full.value()->close();
  ASSERT_FALSE(closed);
  EXPECT_NE(closed.error().message.find("/dev/full"), std::string::npos);
}

}  // namespace
}  // namespace pursuit::view
