// The pace of `pursuit replay`, shared by its two sources (a run folder's trace, an MCAP recording): ticks
// at 10 a second × --speed, paused, stepped and sped up from the page's controls and the terminal's keys.
// The replay's thread only, but for Controls::push (the server's thread).
#pragma once

#include <chrono>
#include <deque>
#include <mutex>
#include <string>

#include "pursuit/cli/process_commands.hpp"
#include "view_faces.hpp"

namespace pursuit::cli {

inline constexpr double kTicksPerSecond = 10;  // at --speed 1

// The page's controls, from the server's thread to the replay's.
class Controls {
 public:
  void push(const std::string& text);
  std::deque<std::string> take();

 private:
  std::mutex mutex_;
  std::deque<std::string> pending_;
};

// The replay's pace: playing or paused, the speed, and the steps asked for.
struct Pace {
  bool playing = true;
  double speed = 1;
  int steps = 0;

  void apply(view::Key key);
  void apply(const std::string& text);  // {"op":"pause"|"play"|"step"|"speed","value":X}
  std::string text() const;
  std::chrono::nanoseconds period() const;
};

// What a replay plays, one tick at a time.
class ReplaySource {
 public:
  virtual ~ReplaySource() = default;
  // Before the first tick (the map).
  virtual void begin(ViewFaces& faces) = 0;
  // Feeds the next tick (and what comes with it) into `faces`; false when no tick is left.
  virtual bool tick(ViewFaces& faces) = 0;
  // After the last tick: the run's end, where the source does not hold it.
  virtual void end(ViewFaces& faces) = 0;
};

// Plays every tick, then the run's end; then, for a long-lived face, waits for q or a signal. The exit code.
int play(ReplaySource& source, ViewFaces& faces, Pace pace, Controls& controls, bool long_lived);

// `replay` of either source: opens the faces of `args` (their controls, --serve, --paused, --speed), plays
// `source` through them and closes them. `where` names the source on the faces ("run out/demo"). The exit
// code; 2 when the faces cannot be opened (the message says why).
int replayThroughFaces(const ReplayArgs& args, const std::string& where, ReplaySource& source);

}  // namespace pursuit::cli
