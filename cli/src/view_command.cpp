// `pursuit view`: a read-only observer of a running domain, through the faces of view_faces.hpp (lines,
// the terminal, the page of --serve).
#include <deque>
#include <iostream>
#include <map>
#include <optional>
#include <set>
#include <thread>
#include <vector>

#include "pursuit/cli/process_commands.hpp"
#include "pursuit/dds/dds_bus.hpp"
#include "pursuit/dds/validate.hpp"
#include "pursuit/runtime/refusal_log.hpp"
#include "view_faces.hpp"

namespace pursuit::cli {

namespace {

// Follows the run's world: the writer of the first well-formed map (as for the agents). Map and state
// samples of any other participant are refused, logged a line a second at most; states that come before the
// map wait for it, in order. The pursuers' adverts and commits (the panel's Ω and agreement) are taken for
// the agents of the world's latest state. A long-lived view (the terminal, --serve) follows the next run once
// this one is over.
class ViewFollower {
 public:
  using TickOf = std::pair<std::uint32_t, std::uint32_t>;  // (episode, tick)
  ViewFollower(const ViewArgs& args, ViewFaces& faces, bool long_lived)
      : args_(args), faces_(faces), long_lived_(long_lived) {}
  bool haveMap() const { return have_map_; }
  // World states of the run never received: ticks missing between two states of one episode, and before
  // the first state seen of each episode after the first one seen.
  std::uint64_t skipped() const { return skipped_; }
  // The (episode, tick) of the first state received of the run followed, when it is not the run's first:
  // the observer came late (or was matched late), and what came before never reached it.
  std::optional<TickOf> lateStart() const {
    if (first_ && (first_->first > 1 || first_->second > 0)) return first_;
    return std::nullopt;
  }

  // One delivery; an exit code when it ends the view.
  std::optional<int> take(const dds::Delivery& d) {
    const protocol::Message& m = d.message;
    const view::Clock::time_point at = view::Clock::now();
    if (Status valid = dds::wellFormed(m); !valid) {
      refusals_.refuse(d.sender,
                       "a malformed " + std::string(protocol::topicName(protocol::topicOf(m))) + " sample",
                       valid.error().message, dds::Clock::now());
      return std::nullopt;
    }
    const bool world_topic =
        std::holds_alternative<protocol::GridMapMsg>(m) || std::holds_alternative<protocol::WorldStateMsg>(m);
    if (!world_topic) return takeAgentSample(d, at);
    if (std::holds_alternative<protocol::GridMapMsg>(m) && (!world_ || (over_ && d.sender != *world_)))
      newRun(d.sender);
    if (!world_ || d.sender != *world_) return stranger(d);  // no map yet, or another world's
    if (auto* map = std::get_if<protocol::GridMapMsg>(&m)) return onMap(*map);
    auto& st = std::get<protocol::WorldStateMsg>(m);  // the map first, then the states
    if (!have_map_) {
      keepEarly(d.sender, st);
      return std::nullopt;
    }
    return onState(st, at);
  }

 private:
  void newRun(const dds::Sender& world) {
    if (world_) faces_.reset();
    world_ = world;
    have_map_ = over_ = false;
    agents_.clear();
    last_.reset();
    first_.reset();
  }
  std::optional<int> takeAgentSample(const dds::Delivery& d, view::Clock::time_point at) {
    if (!have_map_ || agents_.count(protocol::keyOf(d.message)) == 0) return std::nullopt;
    if (auto* a = std::get_if<protocol::SkillAdvertMsg>(&*d.message))
      faces_.advert(*a, at);
    else if (auto* c = std::get_if<protocol::RoleCommitMsg>(&*d.message))
      faces_.commit(*c, at);
    else
      faces_.other(d.message);
    return std::nullopt;
  }
  std::optional<int> stranger(const dds::Delivery& d) {
    if (have_map_ || std::holds_alternative<protocol::GridMapMsg>(*d.message))
      refusals_.refuse(d.sender, "a sample of a participant that is not the run's world",
                       "the view follows participant " + world_->text(), dds::Clock::now());
    else if (auto* early = std::get_if<protocol::WorldStateMsg>(&*d.message))
      keepEarly(d.sender, *early);
    return std::nullopt;
  }
  // A state that came before the map, kept in order for when it comes: the map is transient-local history,
  // which a reader matched late is sent after a heartbeat, while the states are sent live, so the first
  // states can arrive before it. At most kEarlyStates a writer, the oldest dropped (then missed).
  void keepEarly(const dds::Sender& writer, const protocol::WorldStateMsg& st) {
    auto& early = before_map_[writer];
    if (early.size() == kEarlyStates) early.pop_front();
    early.push_back(st);
  }
  std::optional<int> onMap(const protocol::GridMapMsg& map) {
    if (have_map_) return std::nullopt;  // the same map again (a second reader's copy)
    faces_.map(map);
    have_map_ = true;
    if (args_.once) return 0;
    std::optional<int> code;
    if (auto early = before_map_.find(*world_); early != before_map_.end())
      for (const protocol::WorldStateMsg& st : early->second)
        if ((code = onState(st, view::Clock::now()))) break;
    before_map_.clear();
    return code;
  }
  std::optional<int> onState(const protocol::WorldStateMsg& st, view::Clock::time_point at) {
    if (st.phase != protocol::Phase::kRefused) {
      if (!first_)
        first_ = TickOf{st.episode, st.tick};
      else if (last_->first != st.episode)
        skipped_ += st.tick;  // a new episode: its ticks before this one
      else if (st.tick > last_->second + 1)
        skipped_ += st.tick - last_->second - 1;
      last_ = TickOf{st.episode, st.tick};
    }
    faces_.state(st, at);
    agents_.clear();
    for (const auto& a : st.agents) agents_.insert(a.agent_id);
    if (st.phase == protocol::Phase::kRefused)
      std::cerr << "pursuit view: the world refused to start the run (its log says which agents cannot reach "
                   "which)\n";
    over_ = st.phase == protocol::Phase::kRunOver || st.phase == protocol::Phase::kRefused;
    if (!over_ || long_lived_) return std::nullopt;
    return st.phase == protocol::Phase::kRunOver && !args_.once ? 0 : 1;
  }

  const ViewArgs& args_;
  ViewFaces& faces_;
  const bool long_lived_;
  std::optional<dds::Sender> world_;
  bool have_map_ = false, over_ = false;
  std::set<std::uint32_t> agents_;  // on the grid in the world's latest state
  static constexpr std::size_t kEarlyStates = 1024;
  std::map<dds::Sender, std::deque<protocol::WorldStateMsg>>
      before_map_;               // each writer's states before the map
  std::optional<TickOf> first_;  // of the first state of the run followed
  std::optional<TickOf> last_;   // of the latest state
  std::uint64_t skipped_ = 0;
  runtime::RefusalLog refusals_{"view"};
};

// Why the view ends with nothing more to show, on stderr.
void sayNothingCame(const ViewArgs& args, bool have_map) {
  std::cerr << "pursuit " << args.command << ": "
            << (have_map ? "timeout" : "no map received on domain " + std::to_string(args.domain))
            << " after " << args.timeout_s << " s"
            << (have_map              ? ""
                : args.secure.empty() ? " (a secure run shows nothing to a viewer without --secure)"
                                      : " (with --secure: or the run's participants refused this viewer's "
                                        "certificate; docs/security.md)")
            << "\n";
}

// The map, the states, the adverts and the commits; every topic when the channels are wanted (a Foxglove
// client, a recording).
Result<std::unique_ptr<dds::Bus>> openObserver(const ViewArgs& args, const dds::NetworkConfig& network,
                                               const dds::SecurityFiles& security, bool every_topic) {
  dds::DdsOptions options{args.domain, "pursuit view", {}, network, security};
  options.topics.add(protocol::Topic::kMap)
      .add(protocol::Topic::kState)
      .add(protocol::Topic::kAdvert)
      .add(protocol::Topic::kCommit);
  if (every_topic)
    options.topics.add(protocol::Topic::kIntent)
        .add(protocol::Topic::kProposal)
        .add(protocol::Topic::kStatus);
  options.writes = {};  // an observer writes nothing
  return dds::makeDdsBus(options);
}

// The samples are taken in batches, the loop woken at most once per kBatchPeriod: an observer woken for
// every sample (11 intents a tick at 1,200 ticks/s, with a recording) costs the run it watches more than
// the samples do. The vendors' listeners queue them meanwhile (dds/src/inbox.hpp), so nothing is lost; 10 ms
// is less than any face shows (a page's frame is 16 ms apart, the terminal redraws every 40 ms).
constexpr auto kBatchPeriod = std::chrono::milliseconds(10);

// Until the view ends: the exit code.
int followWith(const ViewArgs& args, Face face, dds::Bus& bus, ViewFaces& faces, ViewFollower& view) {
  const auto deadline =
      dds::Clock::now() + std::chrono::seconds(args.timeout_s == 0 ? 1u << 30 : args.timeout_s);
  const bool long_lived = faces.serving() || face == Face::kTerminal;
  const auto step = std::chrono::milliseconds(face == Face::kTerminal ? 40 : 100);
  std::vector<dds::Delivery> batch;
  while (!stopRequested() && dds::Clock::now() < deadline) {
    if (faces.poll() == view::Key::kQuit) return 0;
    const auto wait = faces.statePending() ? ViewFaces::kFramePeriod : step;
    batch.clear();
    bus.receiveAll(std::min(deadline, dds::Clock::now() + wait), batch);
    const auto woke = dds::Clock::now();
    for (const dds::Delivery& d : batch) {
      if (auto code = view.take(d)) return *code;
      if (auto error = faces.recordError()) {
        std::cerr << "pursuit " << args.command << ": " << error->message << "\n";
        return 1;
      }
    }
    if (!batch.empty()) std::this_thread::sleep_until(std::min(deadline, woke + kBatchPeriod));
  }
  // A long-lived face stopped after the run it showed was over: it did what it was asked.
  const bool shown = long_lived && faces.status() == view::RunStatus::kOver;
  if (stopRequested()) return shown ? 0 : 130;
  if (shown) return 0;
  sayNothingCame(args, view.haveMap());
  return 1;
}

// followWith, and a recording told which states it lacks: the world's state writer keeps one sample and
// waits for no observer, so an observer kept off the CPU longer than a tick skips states, and one that
// discovery matched after the run began lacks its start.
int follow(const ViewArgs& args, Face face, dds::Bus& bus, ViewFaces& faces) {
  ViewFollower view(args, faces, faces.serving() || face == Face::kTerminal);
  const int code = followWith(args, face, bus, faces, view);
  if (args.record.empty()) return code;
  const std::string said = "pursuit " + args.command + ": ";
  if (auto late = view.lateStart())
    std::cerr << said << "the recording begins at episode " << late->first << " tick " << late->second
              << ": the run's states before it never reached this process (it was matched to the world "
                 "after the run began; `launch --observers 1` or `world --observers 1` makes the run wait "
                 "for it)\n";
  if (view.skipped() > 0)
    std::cerr << said << view.skipped()
              << " world states of the run never reached this process and are not in " << args.record
              << " (the world keeps only its latest state for readers; a run paced with --min-tick-ms is "
                 "recorded whole)\n";
  return code;
}

// The recording closed (its summary and footer); a file that could not be finished makes the exit 1.
int closeRecording(const ViewArgs& args, ViewFaces& faces, int code) {
  if (args.record.empty() || faces.recordError()) return code;
  if (Status closed = faces.closeRecording(); !closed) {
    std::cerr << "pursuit " << args.command << ": " << closed.error().message << "\n";
    return 1;
  }
  std::cerr << "pursuit " << args.command << ": recorded to " << args.record << "\n";
  return code;
}

}  // namespace

int runView(const ViewArgs& args) {
  const char* command = args.command.c_str();
  auto network = resolveNetworkOrSay(args.network, command);
  if (!network) return kUsageError;
  auto security = securityOrSay(args.secure, "view", command);
  if (!security) return kUsageError;
  const Face face = args.faceless ? Face::kNone : defaultFace(args.lines);
  FaceOptions face_options{face, args.serve, false, {}, args.record};
  auto faces = ViewFaces::open(view::SourceKind::kDds, "domain " + std::to_string(args.domain), face_options);
  if (!faces) {
    std::cerr << "pursuit " << command << ": " << faces.error().message << "\n";
    return kUsageError;
  }
  if (auto url = faces.value()->url())
    std::cerr << "pursuit view: the page is at " << *url << " (following domain " << args.domain << ")"
              << std::endl;
  auto bus = openObserver(args, *network, *security, faces.value()->wantsChannels());
  if (!bus) {
    faces.value().reset();
    std::cerr << "pursuit " << command << ": " << bus.error().message << "\n";
    return 1;
  }
  int code = follow(args, face, *bus.value(), *faces.value());
  code = closeRecording(args, *faces.value(), code);
  faces.value().reset();  // the terminal back before the last words
  return code;
}

}  // namespace pursuit::cli
