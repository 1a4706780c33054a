// The faces of `view` and `replay` (see view_faces.hpp).
#include "view_faces.hpp"

#include <spdlog/sinks/ringbuffer_sink.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <iostream>

#include "pursuit/view/frames.hpp"
#include "pursuit/view/page.hpp"

namespace pursuit::cli {

namespace {

// The lines of the line face: the map, then one line per world state. Scripts read them: unchanged.
void printMap(const protocol::GridMapMsg& map) {
  int obstacles = 0;
  for (auto c : map.cells) obstacles += c;
  std::cout << "map " << map.width << "x" << map.height << " scenario '" << map.scenario << "' obstacles "
            << obstacles << std::endl;
  std::cout << "run seed " << map.seed << " coalition " << map.coalition << " scenario digest " << std::hex
            << map.scenario_digest << std::dec << std::endl;
}
void printState(const protocol::WorldStateMsg& st) {
  std::cout << "episode " << st.episode << " tick " << st.tick << " task_epoch " << st.task_epoch
            << " agents " << st.agents.size() << " phase " << static_cast<int>(st.phase) << std::endl;
}

// The default logger's lines held in memory from now until destroyed, then written to stderr.
class HeldLog {
 public:
  HeldLog() : logger_(spdlog::default_logger()), saved_(logger_->sinks()) { logger_->sinks() = {held_}; }
  ~HeldLog() {
    logger_->sinks() = saved_;
    for (const std::string& line : held_->last_formatted()) std::cerr << line;
  }
  HeldLog(const HeldLog&) = delete;
  HeldLog& operator=(const HeldLog&) = delete;

 private:
  std::shared_ptr<spdlog::logger> logger_;
  std::vector<spdlog::sink_ptr> saved_;
  std::shared_ptr<spdlog::sinks::ringbuffer_sink_mt> held_ =
      std::make_shared<spdlog::sinks::ringbuffer_sink_mt>(1000);
};

}  // namespace

Face defaultFace(bool lines) { return lines || isatty(STDOUT_FILENO) == 0 ? Face::kLines : Face::kTerminal; }

ViewFaces::ViewFaces(view::SourceKind source, std::string where, Face face, bool controls)
    : model_(source, std::move(where)), face_(face), controls_(controls) {}

ViewFaces::~ViewFaces() {
  if (recorder_)
    if (Status closed = recorder_->close(); !closed)
      std::cerr << "pursuit: " << closed.error().message << "\n";
  server_.reset();  // its threads read the model: stopped first
  terminal_.reset();
  held_log_.reset();  // after the terminal is given back
}

Result<std::unique_ptr<ViewFaces>> ViewFaces::open(view::SourceKind source, std::string where,
                                                   const FaceOptions& options) {
  std::unique_ptr<ViewFaces> faces(new ViewFaces(source, std::move(where), options.face, options.controls));
  if (!options.serve.empty()) {
    auto at = view::parseEndpoint(options.serve);
    if (!at) return at.error();
    ViewFaces* self = faces.get();
    view::WebServer::Hooks hooks{
        [self] {
          return self->model_.with(
              [&](const view::RunModel& m) { return snapshotFrame(m, self->controls_); });
        },
        [self] { return self->model_.with([](const view::RunModel& m) { return view::stateJson(m); }); },
        options.on_control};
    auto server = view::WebServer::start(at.value(), view::pageHtml(), std::move(hooks));
    if (!server) return server.error();
    faces->server_ = std::move(server).value();
  }
  if (!options.record.empty()) {
    auto recorder = view::McapWriter::create(options.record);
    if (!recorder) return recorder.error();
    faces->recorder_ = std::move(recorder).value();
  }
  if (options.face == Face::kTerminal) {
    auto terminal = view::TerminalView::open(options.controls);
    if (!terminal) return Error{"the terminal view: " + terminal.error().message + " (--lines prints lines)"};
    faces->terminal_ = std::move(terminal).value();
    faces->held_log_ = std::make_shared<HeldLog>();
  }
  return faces;
}

std::optional<std::string> ViewFaces::url() const {
  if (!server_) return std::nullopt;
  return "http://" + server_->bound().text() + "/";
}

view::RunStatus ViewFaces::status() {
  return model_.with([](const view::RunModel& m) { return m.status(); });
}

// A state for the page: its points join the pending ones; the frame goes when due (or `now`: an episode's
// end, the run's, a status that changed). Nobody connected: nothing to send, the snapshot has it all.
void ViewFaces::publishState(bool with_points, bool now) {
  if (!server_) return;
  if (with_points) model_.with([&](const view::RunModel& m) { pending_points_.add(m); });
  state_pending_ = true;
  flushState(now);
}

void ViewFaces::flushState(bool now) {
  const auto at = view::Clock::now();
  if (!state_pending_ || (!now && at - last_frame_ < kFramePeriod)) return;
  if (server_->connections() > 0)
    server_->publish(
        model_.with([&](const view::RunModel& m) { return view::stateFrame(m, pending_points_); }));
  pending_points_ = {};
  state_pending_ = false;
  last_frame_ = at;
}

void ViewFaces::map(const protocol::GridMapMsg& map) {
  if (face_ == Face::kLines) printMap(map);
  if (!server_) {
    model_.with([&](view::RunModel& m) { m.onMap(map); });
    return emit(map);
  }
  auto [run, status] = model_.with([&](view::RunModel& m) {
    m.onMap(map);
    return std::pair{view::runFrame(m), view::statusFrame(m)};
  });
  server_->publish(std::move(run));
  server_->publish(std::move(status));
  emit(map);
}

// A state into the model (`update` feeds it), then to the faces: the line, a status frame when the status
// text changed, and the state frame (at once at an episode's end, the run's, or a new status).
template <typename Update>
void ViewFaces::takeState(const protocol::WorldStateMsg& state, Update update) {
  if (face_ == Face::kLines) printState(state);
  const auto [before, after] = model_.with([&](view::RunModel& m) {
    std::string was = m.statusText();
    update(m);
    return std::pair{std::move(was), m.statusText()};
  });
  if (server_ && before != after)
    server_->publish(model_.with([](const view::RunModel& m) { return view::statusFrame(m); }));
  publishState(true, before != after || state.phase != protocol::Phase::kRunning);
  emit(state);
}

void ViewFaces::state(const protocol::WorldStateMsg& state, view::Clock::time_point at) {
  takeState(state, [&](view::RunModel& m) { m.onState(state, at); });
}

void ViewFaces::replayedTick(const protocol::WorldStateMsg& state, double mean_omega) {
  takeState(state, [&](view::RunModel& m) { m.onReplayedTick(state, mean_omega); });
}

void ViewFaces::playback(const std::string& text) {
  if (terminal_) terminal_->showPlayback(text);
}

void ViewFaces::epochRecord(std::uint32_t number, double tsd, std::uint32_t rounds, std::uint64_t deliveries,
                            std::optional<double> latency_ms) {
  model_.with([&](view::RunModel& m) { m.onEpochRecord(number, tsd, rounds, deliveries, latency_ms); });
}

void ViewFaces::advert(const protocol::SkillAdvertMsg& advert, view::Clock::time_point at) {
  model_.with([&](view::RunModel& m) { m.onAdvert(advert, at); });
  emit(advert);
}

void ViewFaces::commit(const protocol::RoleCommitMsg& commit, view::Clock::time_point at) {
  model_.with([&](view::RunModel& m) { m.onCommit(commit, at); });
  publishState(false, false);  // the panel's epoch changed
  emit(commit);
}

void ViewFaces::other(const protocol::Message& sample) { emit(sample); }

// The sample on its channel and the derived channels' messages it causes, to the Foxglove clients and the
// recording. A recording that cannot be written stops: recordError() says why.
void ViewFaces::emit(const protocol::Message& sample) {
  if (!wantsChannels()) return;
  emitted_.clear();
  model_.with([&](const view::RunModel& m) { feed_.take(m, sample, view::nowNs(), emitted_); });
  for (const view::ChannelMessage& message : emitted_) {
    if (server_) server_->publishMessage(message);
    if (!recorder_) continue;
    if (Status written = recorder_->write(message); !written) {
      record_error_ = written.error();
      recorder_.reset();
    }
  }
}

Status ViewFaces::closeRecording() {
  if (!recorder_) return {};
  Status closed = recorder_->close();
  recorder_.reset();
  return closed;
}

void ViewFaces::reset() {
  model_.with([](view::RunModel& m) { m.reset(); });
  feed_.reset();
  if (server_)
    server_->publish(model_.with([&](const view::RunModel& m) { return snapshotFrame(m, controls_); }));
}

view::Key ViewFaces::poll() {
  flushState(false);
  if (!terminal_) return view::Key::kNone;
  model_.with([&](const view::RunModel& m) { terminal_->draw(m); });
  return terminal_->poll();
}

}  // namespace pursuit::cli
