// The pace of `pursuit replay` (replay_pacing.hpp).
#include "replay_pacing.hpp"

#include <algorithm>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <thread>

#include "pursuit/cli/process_commands.hpp"

namespace pursuit::cli {

void Controls::push(const std::string& text) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (pending_.size() < 64) pending_.push_back(text);
}

std::deque<std::string> Controls::take() {
  std::lock_guard<std::mutex> lock(mutex_);
  return std::exchange(pending_, {});
}

void Pace::apply(view::Key key) {
  if (key == view::Key::kPause) playing = !playing;
  if (key == view::Key::kStep) ++steps, playing = false;
  if (key == view::Key::kFaster) speed = std::min(speed * 2, 1000.0);
  if (key == view::Key::kSlower) speed = std::max(speed / 2, 0.01);
}

void Pace::apply(const std::string& text) {
  const auto j = nlohmann::json::parse(text, nullptr, false);
  if (!j.is_object() || !j.contains("op") || !j["op"].is_string()) return;
  const std::string op = j["op"];
  if (op == "pause") playing = false;
  if (op == "play") playing = true;
  if (op == "step") ++steps, playing = false;
  if (op == "speed" && j.contains("value") && j["value"].is_number())
    speed = std::clamp(j["value"].get<double>(), 0.01, 1000.0);
}

std::string Pace::text() const {
  char rate[32];
  std::snprintf(rate, sizeof rate, "%g", kTicksPerSecond * speed);
  return (playing ? "playing, " : "paused, ") + std::string(rate) + " ticks/s";
}

std::chrono::nanoseconds Pace::period() const {
  return std::chrono::nanoseconds(static_cast<std::int64_t>(1e9 / (kTicksPerSecond * speed)));
}

int play(ReplaySource& source, ViewFaces& faces, Pace pace, Controls& controls, bool long_lived) {
  source.begin(faces);
  bool ended = false;
  auto next = view::Clock::now();
  while (!stopRequested()) {
    const view::Key key = faces.poll();
    if (key == view::Key::kQuit) return 0;
    pace.apply(key);
    for (const auto& text : controls.take()) pace.apply(text);
    faces.playback(pace.text());
    const auto now = view::Clock::now();
    const bool due = !ended && ((pace.playing && now >= next) || pace.steps > 0);
    if (due && !source.tick(faces)) {
      source.end(faces);
      ended = true;
      if (!long_lived) return 0;
    }
    if (due) {
      pace.steps = std::max(0, pace.steps - 1);
      next = std::max(next + pace.period(), now - pace.period());
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(pace.playing && pace.speed > 50 ? 0 : 5));
  }
  return faces.status() == view::RunStatus::kOver ? 0 : 130;
}

int replayThroughFaces(const ReplayArgs& args, const std::string& where, ReplaySource& source) {
  Controls controls;
  const Face face = defaultFace(args.lines);
  FaceOptions options{
      face, args.serve, true, [&controls](const std::string& text) { controls.push(text); }, {}};
  auto faces = ViewFaces::open(view::SourceKind::kReplay, where, options);
  if (!faces) {
    std::cerr << "pursuit replay: " << faces.error().message << "\n";
    return kUsageError;
  }
  if (auto url = faces.value()->url()) std::cerr << "pursuit replay: the page is at " << *url << std::endl;
  Pace pace;
  pace.playing = !args.paused;
  pace.speed = args.speed;
  const int code =
      play(source, *faces.value(), pace, controls, faces.value()->serving() || face == Face::kTerminal);
  faces.value().reset();
  return code;
}

}  // namespace pursuit::cli
