// `pursuit replay FILE.mcap`: a recording of `pursuit record` (or `view --record`) through the faces of
// `view`, at the pace of a trace replay (replay_pacing.hpp): each tick is every message up to the next
// world state. The map, states, adverts and commits go into the model; the other topics to the channels
// (the Foxglove clients of --serve). The derived channels are not read: the faces derive them again.
#include <iostream>

#include "pursuit/cli/process_commands.hpp"
#include "pursuit/view/cdr.hpp"
#include "pursuit/view/mcap.hpp"
#include "replay_pacing.hpp"
#include "view_faces.hpp"

namespace pursuit::cli {

namespace {

class RecordingSource final : public ReplaySource {
 public:
  RecordingSource(std::string path, view::McapReader& reader) : path_(std::move(path)), reader_(reader) {}
  const std::optional<Error>& error() const { return error_; }

  void begin(ViewFaces&) override {}
  bool tick(ViewFaces& faces) override {
    while (!error_) {
      auto next = reader_.next();
      if (!next) error_ = next.error();
      if (!next || !next.value()) return false;
      const view::ChannelMessage& m = *next.value();
      const auto topic = view::topicOfChannel(m.channel);
      if (!topic) continue;  // a derived channel
      auto sample = view::decodeCdr(*topic, m.data);
      if (!sample) {
        error_ = Error{path_ + ": " + sample.error().message};
        return false;
      }
      if (feed(faces, sample.value())) return true;
    }
    return false;
  }
  void end(ViewFaces&) override {
    if (!error_ && reader_.truncated())
      std::cerr << "pursuit replay: " << path_
                << " ends without its footer (cut short while recording): played to its last complete "
                   "record\n";
  }

 private:
  // One sample into the faces; true for a world state (a tick).
  bool feed(ViewFaces& faces, const protocol::Message& sample) {
    const auto at = view::Clock::now();
    if (auto* map = std::get_if<protocol::GridMapMsg>(&sample)) {
      if (have_map_) faces.reset();  // a recording of several runs: the next one
      faces.map(*map);
      have_map_ = true;
      return false;
    }
    if (!have_map_) return false;  // nothing is drawn before the map
    if (auto* state = std::get_if<protocol::WorldStateMsg>(&sample)) {
      faces.state(*state, at);
      return true;
    }
    if (auto* advert = std::get_if<protocol::SkillAdvertMsg>(&sample))
      faces.advert(*advert, at);
    else if (auto* commit = std::get_if<protocol::RoleCommitMsg>(&sample))
      faces.commit(*commit, at);
    else
      faces.other(sample);
    return false;
  }

  const std::string path_;
  view::McapReader& reader_;
  std::optional<Error> error_;
  bool have_map_ = false;
};

}  // namespace

int runReplayRecording(const ReplayArgs& args) {
  auto reader = view::McapReader::open(args.recording);
  if (!reader) {
    std::cerr << "pursuit replay: " << reader.error().message << "\n";
    return kUsageError;
  }
  if (!reader.value()->hasChannel(view::channelOf(protocol::Topic::kMap))) {
    std::cerr << "pursuit replay: " << args.recording << " has no "
              << protocol::topicName(protocol::Topic::kMap)
              << " channel (not a recording of pursuit record)\n";
    return kUsageError;
  }
  RecordingSource source(args.recording, *reader.value());
  const int code = replayThroughFaces(args, "recording " + args.recording, source);
  if (source.error()) {
    std::cerr << "pursuit replay: " << source.error()->message << "\n";
    return kUsageError;
  }
  return code;
}

}  // namespace pursuit::cli
