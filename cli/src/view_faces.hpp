// The faces of `view` and `replay` over one model of the run (view::RunModel): lines on stdout, the
// terminal (ncurses), and the page of `--serve` (view::WebServer). A sample goes into the model once; each
// face draws from it: the lines print it, the server publishes its frame, the terminal redraws on poll().
// The feeding thread only; the server's threads read the model under its lock. While the terminal is drawn
// the log's lines are held (the last 1000) and written to stderr once it is given back.
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "pursuit/core/result.hpp"
#include "pursuit/protocol/messages.hpp"
#include "pursuit/view/channels.hpp"
#include "pursuit/view/frames.hpp"
#include "pursuit/view/mcap.hpp"
#include "pursuit/view/run_model.hpp"
#include "pursuit/view/terminal.hpp"
#include "pursuit/view/web_server.hpp"

namespace pursuit::cli {

enum class Face { kLines, kTerminal, kNone };

struct FaceOptions {
  Face face = Face::kLines;
  std::string serve;      // --serve [HOST:]PORT, as given; empty: no server
  bool controls = false;  // a replay: pause, step and speed from the page and the keys
  // A page's control message ({"op":...}), on the server's thread.
  std::function<void(const std::string&)> on_control;
  std::string record;  // --record FILE.mcap: every channel (channels.hpp) recorded; empty: none
};

// Which face stdout gets: --lines forces lines; otherwise the terminal when stdout is one.
Face defaultFace(bool lines);

class ViewFaces {
 public:
  // Opens the terminal and starts the server; the error says which could not be (a bad --serve, bad TERM,
  // port in use).
  static Result<std::unique_ptr<ViewFaces>> open(view::SourceKind source, std::string where,
                                                 const FaceOptions& options);
  ~ViewFaces();

  void map(const protocol::GridMapMsg& map);
  void state(const protocol::WorldStateMsg& state, view::Clock::time_point at);
  void replayedTick(const protocol::WorldStateMsg& state, double mean_omega);
  void epochRecord(std::uint32_t number, double tsd, std::uint32_t rounds, std::uint64_t deliveries,
                   std::optional<double> latency_ms);
  void playback(const std::string& text);  // a replay's pace, beside the terminal's keys
  void advert(const protocol::SkillAdvertMsg& advert, view::Clock::time_point at);
  void commit(const protocol::RoleCommitMsg& commit, view::Clock::time_point at);
  // A sample of the run on a topic the model does not draw (intents, proposals, heartbeats): for the
  // channels of the Foxglove clients and the recording only.
  void other(const protocol::Message& sample);
  void reset();  // a new run follows: the faces forget this one
  // Why the recording stopped (its file could not be written), once; the view then ends non-zero.
  std::optional<Error> recordError() const { return record_error_; }
  // Ends the recording (its summary and footer); the error names the file. Nothing without one.
  Status closeRecording();
  // Whether the channels are wanted (a Foxglove client may subscribe, or a recording): the view reads
  // every topic then.
  bool wantsChannels() const { return server_ != nullptr || recorder_ != nullptr; }

  // Sends the page's pending state frame when due, draws the terminal and reads its keys (kNone without
  // one). Never waits.
  view::Key poll();
  // A state frame waits for its time (at most one per kFramePeriod): poll() again within that.
  bool statePending() const { return state_pending_; }
  static constexpr std::chrono::milliseconds kFramePeriod{16};
  std::optional<std::string> url() const;  // the page's address, with --serve
  bool serving() const { return server_ != nullptr; }
  view::RunStatus status();

 private:
  ViewFaces(view::SourceKind source, std::string where, Face face, bool controls);
  template <typename Update>
  void takeState(const protocol::WorldStateMsg& state, Update update);
  void publishState(bool with_points, bool now);
  void flushState(bool now);
  void emit(const protocol::Message& sample);  // to the channels

  view::LockedModel model_;
  Face face_;
  bool controls_;
  std::unique_ptr<view::TerminalView> terminal_;
  std::shared_ptr<void> held_log_;
  // The page's state frames, at most one per kFramePeriod: the points of the states in between.
  view::PlotPoints pending_points_;
  bool state_pending_ = false;
  view::Clock::time_point last_frame_{};  // while the terminal is drawn, the log waits for it to close
  std::unique_ptr<view::WebServer> server_;
  std::unique_ptr<view::McapWriter> recorder_;
  std::optional<Error> record_error_;
  view::ChannelFeed feed_;
  std::vector<view::ChannelMessage> emitted_;  // reused by emit()
};

}  // namespace pursuit::cli
