// The progress of a run on stderr (`sim`, `world`; `launch` through its world): on a terminal one line
// redrawn in place, at most five times a second ("world: episode 12/40, tick 310, 2400 ticks/s, 0:05
// left"); when stderr is not a terminal a plain line every `interval` and one at the end, so that a log
// file gets a few lines, not a line per tick; nothing at all when quiet. One thread.
#pragma once

#include <chrono>
#include <cstdint>
#include <iosfwd>
#include <optional>
#include <string>

namespace pursuit::cli {

class Progress {
 public:
  using Clock = std::chrono::steady_clock;
  struct Options {
    bool quiet = false;
    bool terminal = false;                      // see stderrIsTerminal()
    std::chrono::milliseconds interval{10000};  // between plain lines, off a terminal
  };

  // `label` opens every line ("world", "sim yamam"); `episodes` is the run's total.
  Progress(std::string label, std::uint32_t episodes, std::ostream& out, Options options,
           Clock::time_point now);

  // `episode` being played (1-based; 0 while the run has not begun), `done` episodes finished, `tick` of
  // the episode, `ticks` played in the whole run so far.
  void update(std::uint32_t episode, std::uint32_t done, std::uint32_t tick, std::uint64_t ticks,
              Clock::time_point now);
  // The last line (on a terminal, it ends the line redrawn so far).
  void finish(std::uint32_t done, std::uint64_t ticks, Clock::time_point now);

  // "label: episode E/N, tick T, D done, R ticks/s, M:SS left" (no rate before 0.2 s of play, no time left
  // before an episode is done). Pure.
  static std::string line(const std::string& label, std::uint32_t episode, std::uint32_t episodes,
                          std::uint32_t done, std::uint32_t tick, std::optional<double> ticks_per_second,
                          std::optional<double> seconds_left);

 private:
  void print(const std::string& text, bool final);

  std::string label_;
  std::uint32_t episodes_;
  std::ostream& out_;
  Options options_;
  Clock::time_point began_, last_print_, rate_since_;
  std::uint64_t ticks_at_rate_ = 0;
  std::optional<double> rate_;
  std::size_t width_ = 0;  // of the line drawn last, on a terminal
};

// Whether stderr is a terminal (isatty), for Progress::Options::terminal.
bool stderrIsTerminal();

}  // namespace pursuit::cli
