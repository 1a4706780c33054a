// Refused samples (DESIGN §7: nothing on the wire is trusted), counted and logged without letting a flood
// fill the disk: per sender and reason, the first refusal is logged at once and then at most one line a
// second, each with how many were refused since the line before. The counts by reason go to results.json.
// One thread uses it (its owner's loop).
#pragma once

#include <chrono>
#include <cstdint>
#include <map>
#include <string>
#include <string_view>
#include <utility>

#include "pursuit/dds/bus.hpp"

namespace pursuit::runtime {

class RefusalLog {
 public:
  // `who` starts every line ("world", "agent 3").
  explicit RefusalLog(std::string who, std::chrono::milliseconds period = std::chrono::seconds(1));

  // A sample from `from` refused for `reason` (a fixed phrase: what is counted and rate-limited), with
  // `detail` (this sample's particulars, e.g. the offending value) in the line when one is written.
  void refuse(const dds::Sender& from, std::string_view reason, std::string_view detail,
              dds::Clock::time_point now);
  // Writes a line for every sender and reason refused since its last line (at the end of a run).
  void flush();

  std::uint64_t total() const { return total_; }
  const std::map<std::string, std::uint64_t>& byReason() const { return by_reason_; }
  std::uint64_t linesWritten() const { return lines_; }

 private:
  struct Entry {
    dds::Clock::time_point last_line{};
    std::uint64_t since_line = 0;  // refused since the last line, not yet written
    std::string detail;            // the latest one's
  };
  void line(const dds::Sender& from, const std::string& reason, Entry& e, std::uint64_t count);

  std::string who_;
  std::chrono::milliseconds period_;
  std::map<std::pair<dds::Sender, std::string>, Entry> entries_;
  std::map<std::string, std::uint64_t> by_reason_;
  std::uint64_t total_ = 0;
  std::uint64_t lines_ = 0;
};

}  // namespace pursuit::runtime
