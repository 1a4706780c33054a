// The terminal face's side panel: one function per section, each a few lines of "label value" text that
// the fitting at the end cuts to the panel's size.
#include "terminal_panel.hpp"

#include <algorithm>
#include <cstdio>

namespace pursuit::view::term {

namespace {

using Lines = std::vector<PanelLine>;

template <typename... Args>
std::string format(const char* f, Args... args) {
  char buf[160];
  std::snprintf(buf, sizeof buf, f, args...);
  return buf;
}

const char* phaseName(protocol::Phase p) {
  switch (p) {
    case protocol::Phase::kRunning:
      return "running";
    case protocol::Phase::kEpisodeOver:
      return "episode over";
    case protocol::Phase::kRunOver:
      return "run over";
    case protocol::Phase::kRefused:
      return "refused";
  }
  return "?";
}

// `items` after `label`, `sep` apart, as many a line as `width` allows; the next lines indented.
void pack(Lines& out, const std::string& label, const std::vector<std::string>& items, int width,
          int colour = -1, const std::string& sep = "  ") {
  std::string line = label;
  std::size_t on_line = 0;  // items on this line
  for (const std::string& item : items) {
    if (item.empty()) continue;
    std::string before = on_line > 0 ? sep : (line.empty() ? "" : " ");
    if (on_line > 0 && static_cast<int>(line.size() + before.size() + item.size()) > width) {
      out.push_back({line, colour});
      line = "   ";
      on_line = 0;
      before.clear();
    }
    line += before + item;
    ++on_line;
  }
  out.push_back({line, colour});
}

// The words of `text` in lines of at most `width`, `most` lines at most.
void wrap(Lines& out, const std::string& text, int width, std::size_t most) {
  Lines lines;
  std::string line;
  std::size_t at = 0;
  while (at < text.size()) {
    std::size_t end = text.find(' ', at);
    if (end == std::string::npos) end = text.size();
    const std::string word = text.substr(at, end - at);
    if (!line.empty() && static_cast<int>(line.size() + 1 + word.size()) > width) {
      lines.push_back({line});
      line.clear();
    }
    line += (line.empty() ? "" : " ") + word;
    at = end + 1;
  }
  if (!line.empty()) lines.push_back({line});
  if (lines.size() > most) lines.resize(most);
  out.insert(out.end(), lines.begin(), lines.end());
}

// The source and where: a long where (a run folder's path) keeps its end, which names the run.
void addSource(Lines& out, const RunModel& model, int width) {
  const std::string kind = model.source() == SourceKind::kDds ? "live: " : "replay: ";
  std::string where = model.where();
  const int room = width - static_cast<int>(kind.size());
  if (static_cast<int>(where.size()) > room && room > 3)
    where = "..." + where.substr(where.size() - static_cast<std::size_t>(room - 3));
  out.push_back({kind + where, -1, true});
  wrap(out, "status: " + model.statusText(), width, 3);
}

void addRun(Lines& out, const RunInfo& run, const Layout& l) {
  out.push_back({"scenario " + run.scenario});
  pack(out, "",
       {format("seed %llu", static_cast<unsigned long long>(run.seed)), "coalition " + run.coalition,
        "planner " + run.planner},
       l.panel_w);
  out.push_back({format("digest %016llx", static_cast<unsigned long long>(run.scenario_digest))});
  std::string scale;
  if (l.scaledDown())
    scale = format("1 char = %.1fx%.1f cells", static_cast<double>(l.map_w) / l.blockCols(),
                   static_cast<double>(l.map_h) / l.grid_rows);
  else if (l.cell_w > 1)
    scale = "1 cell = 2 chars";
  pack(out, "", {format("grid %dx%d", run.width, run.height), scale}, l.panel_w);
}

void addState(Lines& out, const DrawnState& s, const EpochView& e, int width) {
  out.push_back({format("episode %u  tick %u  %s", s.episode, s.tick, phaseName(s.phase))});
  out.push_back({format("task epoch %u (from tick %u)", s.task_epoch, e.start_tick)});
  std::vector<std::string> items = {"TSD -", "rounds -", "deliveries -", "latency -"};
  if (e.decided) {
    items = {format("TSD %.3f", e.tsd), format("rounds %u", e.rounds),
             format("deliveries %llu", static_cast<unsigned long long>(e.deliveries)),
             e.latency_ms ? format("latency %.1f ms", *e.latency_ms) : "latency -"};
  }
  pack(out, "", items, width);
}

// Each evader of the episode with its pursuers (captured ones with their tick), then the spare ones.
void addCoalition(Lines& out, const RunModel& model, const Palette& palette, int width) {
  out.push_back({"coalition", -1, true});
  std::vector<std::string> spare;
  for (const Pose& a : model.state()->agents)
    if (a.role == 0 && palette.indexOf(a.group) < 0) spare.push_back(std::to_string(a.id));
  for (std::size_t k = 0; k < palette.evaders().size(); ++k) {
    const std::uint32_t evader = palette.evaders()[k];
    const auto& agents = model.state()->agents;
    const bool on_grid = std::any_of(agents.begin(), agents.end(),
                                     [&](const Pose& a) { return a.role == 1 && a.id == evader; });
    auto capture = std::find_if(model.captures().begin(), model.captures().end(),
                                [&](const Capture& c) { return c.evader == evader; });
    if (!on_grid && capture == model.captures().end()) continue;
    std::vector<std::string> members;
    for (const Pose& a : agents)
      if (a.role == 0 && a.group == static_cast<int>(evader)) members.push_back(std::to_string(a.id));
    if (members.empty()) members.push_back("-");
    std::string label = format(" %c %u", Palette::evaderLetter(static_cast<int>(k)), evader);
    if (capture != model.captures().end()) label += format(" (caught t%u)", capture->tick);
    pack(out, label + ":", members, width, static_cast<int>(k), " ");
  }
  if (!spare.empty()) pack(out, " spare:", spare, width, -1, " ");
}

void addOmegaAndEvents(Lines& out, const RunModel& model, int width) {
  std::vector<std::string> omega;
  for (const auto& [id, value] : model.omegaOf()) omega.push_back(format("%u:%.2f", id, value));
  if (!omega.empty()) pack(out, "omega", omega, width, -1, " ");
  if (const auto& series = model.series().omega; !series.empty())  // a replay has only this one
    out.push_back({format("mean omega %.3f (tick %u)", series.back().second, series.back().first)});
  std::vector<std::string> times;
  const auto& ct = model.series().capture_times;
  for (std::size_t i = ct.size() > 12 ? ct.size() - 12 : 0; i < ct.size(); ++i)
    times.push_back(format("e%u:%u", ct[i].first, ct[i].second));
  if (!times.empty()) pack(out, "capture ticks", times, width, -1, " ");
  std::vector<std::string> lost;
  const auto& losses = model.losses();
  for (std::size_t i = losses.size() > 6 ? losses.size() - 6 : 0; i < losses.size(); ++i)
    lost.push_back(format("%u (e%u t%u)", losses[i].agent, losses[i].episode, losses[i].tick));
  if (lost.empty()) lost.push_back("none");
  pack(out, format("lost %zu:", losses.size()), lost, width);
}

Lines keyLines(const PanelOptions& o, int width) {
  Lines keys;
  if (!o.controls) return {{"keys: q quit"}};
  if (!o.playback.empty()) wrap(keys, "replay: " + o.playback, width, 2);
  pack(keys, "keys:", {"space pause/play", "n/-> step", "+/- speed", "q quit"}, width);
  return keys;
}

// The body cut to the room the keys leave, the keys at the bottom, every line cut to the width.
Lines fit(Lines body, Lines keys, const Layout& l) {
  const std::size_t rows = static_cast<std::size_t>(std::max(0, l.panel_rows));
  if (keys.size() > rows) keys.resize(rows);
  const std::size_t room = rows - keys.size();
  if (body.size() > room) {
    body.resize(room);
    if (room > 0) body.back() = {"...", -1, false};
  }
  // Blank lines between, so that the keys sit at the bottom.
  while (body.size() < room) body.push_back({});
  body.insert(body.end(), keys.begin(), keys.end());
  for (PanelLine& line : body)
    if (static_cast<int>(line.text.size()) > l.panel_w)
      line.text.resize(static_cast<std::size_t>(std::max(0, l.panel_w)));
  return body;
}

}  // namespace

std::vector<PanelLine> panelLines(const RunModel& model, const Palette& palette, const Layout& l,
                                  const PanelOptions& o) {
  Lines body;
  addSource(body, model, l.panel_w);
  if (model.run()) addRun(body, *model.run(), l);
  if (model.state()) {
    addState(body, *model.state(), model.epoch(), l.panel_w);
    addCoalition(body, model, palette, l.panel_w);
  }
  addOmegaAndEvents(body, model, l.panel_w);
  return fit(std::move(body), keyLines(o, l.panel_w), l);
}

std::string legendLine(const Palette& palette, int width) {
  const int n = static_cast<int>(std::min<std::size_t>(palette.evaders().size(), 26));
  const std::string rest = "  p spare  # wall  + part wall  x capture  . trail";
  const char last = Palette::evaderLetter(std::max(n - 1, 0)),
             last_small = Palette::pursuerLetter(std::max(n - 1, 0));
  std::string text = n <= 1 ? "A evader  a its pursuers" + rest
                            : format("A-%c evaders  a-%c their pursuers", last, last_small) + rest;
  if (static_cast<int>(text.size()) > width && n > 1)
    text = format("A-%c evaders  a-%c pursuers", last, last_small) + rest;
  if (static_cast<int>(text.size()) > width) text.resize(static_cast<std::size_t>(std::max(0, width)));
  return text;
}

}  // namespace pursuit::view::term
