#include "pursuit/runtime/refusal_log.hpp"

#include <spdlog/spdlog.h>

namespace pursuit::runtime {

namespace {
// Distinct (sender, reason) pairs kept apart; past it, every new sender shares one entry, so that a
// stranger who opens participant after participant cannot grow the table without bound either.
constexpr std::size_t kMaxEntries = 4096;
}  // namespace

RefusalLog::RefusalLog(std::string who, std::chrono::milliseconds period)
    : who_(std::move(who)), period_(period) {}

void RefusalLog::refuse(const dds::Sender& from, std::string_view reason, std::string_view detail,
                        dds::Clock::time_point now) {
  ++total_;
  std::string key(reason);
  ++by_reason_[key];
  auto slot = std::make_pair(from, key);
  if (entries_.size() >= kMaxEntries && !entries_.count(slot)) slot.first = dds::Sender{};
  Entry& e = entries_[slot];
  e.detail.assign(detail);
  ++e.since_line;
  if (e.last_line != dds::Clock::time_point{} && now - e.last_line < period_) return;
  e.last_line = now;
  line(slot.first, key, e, e.since_line);
}

void RefusalLog::flush() {
  for (auto& [slot, e] : entries_)
    if (e.since_line > 0) line(slot.first, slot.second, e, e.since_line);
}

void RefusalLog::line(const dds::Sender& from, const std::string& reason, Entry& e, std::uint64_t count) {
  const std::string sender =
      from.known() ? "participant " + from.text() : std::string("an unknown participant");
  if (count == 1)
    spdlog::warn("{}: refused {} from {}: {}", who_, reason, sender, e.detail);
  else
    spdlog::warn("{}: refused {} from {}: {} ({} such samples since the last line)", who_, reason, sender,
                 e.detail, count);
  e.since_line = 0;
  ++lines_;
}

}  // namespace pursuit::runtime
