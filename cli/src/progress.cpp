#include "pursuit/cli/progress.hpp"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <ostream>

namespace pursuit::cli {

namespace {
constexpr auto kTerminalPeriod = std::chrono::milliseconds(200);
constexpr auto kRateWindow = std::chrono::seconds(1);

double secondsBetween(Progress::Clock::time_point a, Progress::Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}
}  // namespace

bool stderrIsTerminal() { return isatty(STDERR_FILENO) == 1; }

Progress::Progress(std::string label, std::uint32_t episodes, std::ostream& out, Options options,
                   Clock::time_point now)
    : label_(std::move(label)),
      episodes_(episodes),
      out_(out),
      options_(options),
      began_(now),
      last_print_(now),
      rate_since_(now) {}

std::string Progress::line(const std::string& label, std::uint32_t episode, std::uint32_t episodes,
                           std::uint32_t done, std::uint32_t tick, std::optional<double> ticks_per_second,
                           std::optional<double> seconds_left) {
  std::string text = label + ": ";
  if (episode == 0) {
    text += "waiting for the agents, 0/" + std::to_string(episodes) + " episodes";
    return text;
  }
  text += "episode " + std::to_string(episode) + "/" + std::to_string(episodes) + ", tick " +
          std::to_string(tick) + ", " + std::to_string(done) + " done";
  if (ticks_per_second)
    text += ", " + std::to_string(static_cast<long long>(std::llround(*ticks_per_second))) + " ticks/s";
  if (seconds_left) {
    const long long s = std::llround(*seconds_left);
    char left[32];
    std::snprintf(left, sizeof left, ", %lld:%02lld left", s / 60, s % 60);
    text += left;
  }
  return text;
}

void Progress::update(std::uint32_t episode, std::uint32_t done, std::uint32_t tick, std::uint64_t ticks,
                      Clock::time_point now) {
  if (options_.quiet) return;
  const auto period = options_.terminal
                          ? std::chrono::duration_cast<std::chrono::milliseconds>(kTerminalPeriod)
                          : options_.interval;
  if (now - last_print_ < period) return;
  last_print_ = now;
  // The rate over the ticks since the window began (at least 0.2 s of them); a new window each second.
  if (now - rate_since_ >= kTerminalPeriod) {
    rate_ = static_cast<double>(ticks - ticks_at_rate_) / secondsBetween(rate_since_, now);
    if (now - rate_since_ >= kRateWindow) {
      rate_since_ = now;
      ticks_at_rate_ = ticks;
    }
  }
  std::optional<double> left;
  if (done > 0 && done <= episodes_)
    left = secondsBetween(began_, now) / done * static_cast<double>(episodes_ - done);
  print(line(label_, episode, episodes_, done, tick, rate_, left), false);
}

void Progress::finish(std::uint32_t done, std::uint64_t ticks, Clock::time_point now) {
  if (options_.quiet) return;
  const double seconds = secondsBetween(began_, now);
  char text[160];
  std::snprintf(text, sizeof text, "%s: %u/%u episodes, %llu ticks in %.1f s", label_.c_str(), done,
                episodes_, static_cast<unsigned long long>(ticks), seconds);
  print(text, true);
}

void Progress::print(const std::string& text, bool final) {
  if (!options_.terminal) {
    out_ << text << "\n" << std::flush;
    return;
  }
  // Redrawn in place: back to the start of the line, the text, spaces over what the last one left.
  out_ << '\r' << text;
  if (text.size() < width_) out_ << std::string(width_ - text.size(), ' ');
  width_ = text.size();
  if (final) out_ << "\n";
  out_ << std::flush;
}

}  // namespace pursuit::cli
