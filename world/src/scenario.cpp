#include "pursuit/world/scenario.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

namespace pursuit::world {
namespace {

// Thrown inside this file only; parseScenario turns it into an Error.
struct Invalid {
  std::string message;
};

class Reader {
 public:
  explicit Reader(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void fail(const std::string& key, const std::string& what) const {
    throw Invalid{source_ + ": key '" + key + "': " + what};
  }

  static std::string show(const YAML::Node& node) {
    if (node.IsScalar()) return "'" + node.Scalar() + "'";
    std::ostringstream out;
    out << YAML::Dump(node);
    return out.str();
  }

  void requireMap(const YAML::Node& node, const std::string& key) const {
    if (!node.IsMap()) fail(key, "expected a mapping, got " + show(node));
  }

  // Refuses keys outside `allowed`: a typo must not silently fall back to a default.
  void onlyKeys(const YAML::Node& node, const std::string& key, std::initializer_list<const char*> allowed) {
    requireMap(node, key);
    for (const auto& item : node) {
      const std::string name = item.first.as<std::string>();
      if (std::none_of(allowed.begin(), allowed.end(), [&](const char* a) { return name == a; })) {
        std::string list;
        for (const char* a : allowed) list += std::string(list.empty() ? "" : ", ") + a;
        fail(join(key, name), "unknown key (expected one of: " + list + ")");
      }
    }
  }

  static std::string join(const std::string& parent, const std::string& child) {
    return parent.empty() ? child : parent + "." + child;
  }

  long long integer(const YAML::Node& node, const std::string& key, long long lo, long long hi) const {
    if (!node.IsScalar()) fail(key, "expected an integer, got " + show(node));
    long long value = 0;
    try {
      std::size_t used = 0;
      value = std::stoll(node.Scalar(), &used, 10);
      if (used != node.Scalar().size()) throw std::invalid_argument("trailing");
    } catch (const std::exception&) {
      fail(key, "expected an integer, got " + show(node));
    }
    if (value < lo || value > hi)
      fail(key, show(node) + " is out of range [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
    return value;
  }

  double real(const YAML::Node& node, const std::string& key, double lo, double hi) const {
    if (!node.IsScalar()) fail(key, "expected a number, got " + show(node));
    double value = 0;
    try {
      std::size_t used = 0;
      value = std::stod(node.Scalar(), &used);
      if (used != node.Scalar().size() || !std::isfinite(value)) throw std::invalid_argument("bad");
    } catch (const std::exception&) {
      fail(key, "expected a number, got " + show(node));
    }
    if (value < lo || value > hi) {
      std::ostringstream range;
      range << "[" << lo << ", " << hi << "]";
      fail(key, show(node) + " is out of range " + range.str());
    }
    return value;
  }

  std::string text(const YAML::Node& node, const std::string& key) const {
    if (!node.IsScalar()) fail(key, "expected a string, got " + show(node));
    return node.Scalar();
  }

  std::string choice(const YAML::Node& node, const std::string& key,
                     std::initializer_list<const char*> choices) const {
    const std::string value = text(node, key);
    std::string list;
    for (const char* c : choices) {
      if (value == c) return value;
      list += std::string(list.empty() ? "" : ", ") + c;
    }
    fail(key, "'" + value + "' is not one of: " + list);
  }

  void optionalReal(const YAML::Node& parent, const char* name, const std::string& key, double lo, double hi,
                    double& out) const {
    if (parent[name]) out = real(parent[name], join(key, name), lo, hi);
  }

 private:
  std::string source_;
};

Grid readGrid(Reader& r, const YAML::Node& node) {
  r.onlyKeys(node, "grid", {"width", "height", "map", "obstacles"});
  if (!node["width"]) r.fail("grid.width", "missing");
  if (!node["height"]) r.fail("grid.height", "missing");
  const int width = static_cast<int>(r.integer(node["width"], "grid.width", 1, kMaxGridSide));
  const int height = static_cast<int>(r.integer(node["height"], "grid.height", 1, kMaxGridSide));
  if (static_cast<long long>(width) * height > kMaxGridCells)
    r.fail("grid", std::to_string(width) + "x" + std::to_string(height) + " has more than " +
                       std::to_string(kMaxGridCells) + " cells, the largest map the wire carries");
  Grid grid(width, height);
  if (const YAML::Node map = node["map"]) {
    std::istringstream rows(r.text(map, "grid.map"));
    std::string row;
    int y = 0;
    while (std::getline(rows, row)) {
      if (!row.empty() && row.back() == '\r') row.pop_back();
      if (row.empty()) continue;
      const std::string key = "grid.map row " + std::to_string(y);
      if (y >= height) r.fail("grid.map", "more than " + std::to_string(height) + " rows (grid.height)");
      if (static_cast<int>(row.size()) != width)
        r.fail(key, "has " + std::to_string(row.size()) + " cells, grid.width is " + std::to_string(width));
      for (int x = 0; x < width; ++x) {
        if (row[x] == '#')
          grid.setObstacle({x, y}, true);
        else if (row[x] != '.')
          r.fail(key, std::string("character '") + row[x] + "' at column " + std::to_string(x) +
                          " is neither '.' (free) nor '#' (obstacle)");
      }
      ++y;
    }
    if (y != height)
      r.fail("grid.map", "has " + std::to_string(y) + " rows, grid.height is " + std::to_string(height));
  }
  if (const YAML::Node rects = node["obstacles"]) {
    if (!rects.IsSequence()) r.fail("grid.obstacles", "expected a list of {x, y, w, h}");
    for (std::size_t i = 0; i < rects.size(); ++i) {
      const std::string key = "grid.obstacles[" + std::to_string(i) + "]";
      r.onlyKeys(rects[i], key, {"x", "y", "w", "h"});
      for (const char* k : {"x", "y", "w", "h"})
        if (!rects[i][k]) r.fail(key + "." + k, "missing");
      const int x = static_cast<int>(r.integer(rects[i]["x"], key + ".x", 0, width - 1));
      const int y = static_cast<int>(r.integer(rects[i]["y"], key + ".y", 0, height - 1));
      const int w = static_cast<int>(r.integer(rects[i]["w"], key + ".w", 1, width - x));
      const int h = static_cast<int>(r.integer(rects[i]["h"], key + ".h", 1, height - y));
      for (int yy = y; yy < y + h; ++yy)
        for (int xx = x; xx < x + w; ++xx) grid.setObstacle({xx, yy}, true);
    }
  }
  return grid;
}

Cell readPosition(Reader& r, const YAML::Node& node, const std::string& key, const Grid& grid) {
  if (!node["x"]) r.fail(key + ".x", "missing");
  if (!node["y"]) r.fail(key + ".y", "missing");
  const Cell c{static_cast<int>(r.integer(node["x"], key + ".x", 0, grid.width() - 1)),
               static_cast<int>(r.integer(node["y"], key + ".y", 0, grid.height() - 1))};
  if (grid.isObstacle(c))
    r.fail(key, "start (" + std::to_string(c.x) + ", " + std::to_string(c.y) + ") is an obstacle");
  return c;
}

void readAgents(Reader& r, const YAML::Node& root, Scenario& s) {
  std::set<std::uint32_t> ids;
  std::set<int> cells;
  auto common = [&](const YAML::Node& node, const std::string& key, std::uint32_t& id, Cell& start) {
    if (!node["id"]) r.fail(key + ".id", "missing (every agent has an explicit id)");
    id = static_cast<std::uint32_t>(r.integer(node["id"], key + ".id", 0, 0xFFFFFFFELL));
    if (!ids.insert(id).second) r.fail(key + ".id", std::to_string(id) + " is used by another agent");
    start = readPosition(r, node, key, s.grid);
    if (!cells.insert(s.grid.index(start)).second)
      r.fail(key, "start (" + std::to_string(start.x) + ", " + std::to_string(start.y) +
                      ") is taken by another agent");
  };
  for (const char* role : {"pursuers", "evaders"}) {
    const YAML::Node list = root[role];
    if (!list) r.fail(role, "missing");
    if (!list.IsSequence() || list.size() == 0) r.fail(role, "expected a non-empty list of agents");
    for (std::size_t i = 0; i < list.size(); ++i) {
      const std::string key = std::string(role) + "[" + std::to_string(i) + "]";
      if (role[0] == 'p') {
        r.onlyKeys(list[i], key, {"id", "x", "y"});
        PursuerSpec p;
        common(list[i], key, p.id, p.start);
        s.pursuers.push_back(p);
      } else {
        r.onlyKeys(list[i], key, {"id", "x", "y", "required", "policy"});
        EvaderSpec e;
        common(list[i], key, e.id, e.start);
        if (list[i]["required"])
          e.required =
              static_cast<std::uint32_t>(r.integer(list[i]["required"], key + ".required", 1, kMaxAgents));
        if (list[i]["policy"]) {
          auto policy = parseEvaderPolicy(r.text(list[i]["policy"], key + ".policy"));
          if (!policy) r.fail(key + ".policy", policy.error().message);
          e.policy = policy.value();
        }
        s.evaders.push_back(e);
      }
    }
  }
  if (ids.size() > static_cast<std::size_t>(kMaxAgents))
    r.fail("pursuers", "more than " + std::to_string(kMaxAgents) + " agents in all");
  std::sort(s.pursuers.begin(), s.pursuers.end(), [](auto& a, auto& b) { return a.id < b.id; });
  std::sort(s.evaders.begin(), s.evaders.end(), [](auto& a, auto& b) { return a.id < b.id; });
}

void readCoalition(Reader& r, const YAML::Node& node, CoalitionSettings& c) {
  r.onlyKeys(node, "coalition", {"method", "solver", "weights", "tying"});
  if (node["method"]) c.method = r.choice(node["method"], "coalition.method", {"yamam", "agr"});
  if (node["solver"]) c.solver = r.choice(node["solver"], "coalition.solver", {"exact", "enumerate"});
  if (const YAML::Node w = node["weights"]) {
    r.onlyKeys(w, "coalition.weights", {"omega", "dist", "tying"});
    r.optionalReal(w, "omega", "coalition.weights", 0.0, 1e6, c.weight_omega);
    r.optionalReal(w, "dist", "coalition.weights", 0.0, 1e6, c.weight_dist);
    r.optionalReal(w, "tying", "coalition.weights", 0.0, 1e6, c.weight_tying);
    if (c.weight_omega + c.weight_dist + c.weight_tying <= 0.0)
      r.fail("coalition.weights", "at least one weight must be positive");
  }
  if (const YAML::Node t = node["tying"]) {
    r.onlyKeys(t, "coalition.tying", {"y1", "y2"});
    r.optionalReal(t, "y1", "coalition.tying", 0.0, 1.0, c.tying_step);
    r.optionalReal(t, "y2", "coalition.tying", 0.0, 1.0, c.tying_first);
  }
}

void readPlanner(Reader& r, const YAML::Node& node, PlannerSettings& p) {
  r.onlyKeys(node, "planner",
             {"kind", "alpha", "gamma", "initial_q", "start", "experience", "epsilon", "rewards"});
  if (node["kind"]) p.kind = r.choice(node["kind"], "planner.kind", {"qlearning", "shortest", "greedy"});
  if (node["start"]) p.start = r.choice(node["start"], "planner.start", {"shortest", "flat"});
  if (node["experience"]) p.experience = r.choice(node["experience"], "planner.experience", {"peers", "own"});
  r.optionalReal(node, "alpha", "planner", 1e-9, 1.0, p.alpha);
  r.optionalReal(node, "gamma", "planner", 0.0, 1.0, p.gamma);
  r.optionalReal(node, "initial_q", "planner", -1e6, 1e6, p.initial_q);
  if (const YAML::Node e = node["epsilon"]) {
    r.onlyKeys(e, "planner.epsilon", {"start", "end", "decay"});
    r.optionalReal(e, "start", "planner.epsilon", 0.0, 1.0, p.epsilon_start);
    r.optionalReal(e, "end", "planner.epsilon", 0.0, 1.0, p.epsilon_end);
    r.optionalReal(e, "decay", "planner.epsilon", 0.0, 1.0, p.epsilon_decay);
    if (p.epsilon_end > p.epsilon_start)
      r.fail("planner.epsilon.end", "is larger than planner.epsilon.start");
  }
  if (const YAML::Node w = node["rewards"]) {
    r.onlyKeys(w, "planner.rewards", {"tick", "refused", "capture"});
    r.optionalReal(w, "tick", "planner.rewards", -1e6, 1e6, p.reward_tick);
    r.optionalReal(w, "refused", "planner.rewards", -1e6, 1e6, p.reward_refused);
    r.optionalReal(w, "capture", "planner.rewards", -1e6, 1e6, p.reward_capture);
  }
}

void readEpisodes(Reader& r, const YAML::Node& node, EpisodeSettings& e) {
  r.onlyKeys(node, "episodes", {"max_ticks", "life"});
  if (node["max_ticks"])
    e.max_ticks =
        static_cast<std::uint32_t>(r.integer(node["max_ticks"], "episodes.max_ticks", 1, 100000000));
  if (node["life"])
    e.life = static_cast<std::uint32_t>(r.integer(node["life"], "episodes.life", 1, 100000000));
}

}  // namespace

Result<Scenario> parseScenario(std::string_view yaml, const std::string& source) {
  Reader r(source);
  try {
    const YAML::Node root = YAML::Load(std::string(yaml));
    if (!root.IsMap()) return Error{source + ": expected a YAML mapping at the top level"};
    r.onlyKeys(root, "", {"name", "seed", "grid", "pursuers", "evaders", "coalition", "planner", "episodes"});
    Scenario s;
    s.source = source;
    s.name = root["name"] ? r.text(root["name"], "name") : "scenario";
    if (root["seed"]) s.seed = static_cast<std::uint64_t>(r.integer(root["seed"], "seed", 0, INT64_MAX));
    if (!root["grid"]) r.fail("grid", "missing");
    s.grid = readGrid(r, root["grid"]);
    readAgents(r, root, s);
    if (root["coalition"]) readCoalition(r, root["coalition"], s.coalition);
    if (root["planner"]) readPlanner(r, root["planner"], s.planner);
    if (root["episodes"]) readEpisodes(r, root["episodes"], s.episodes);
    return s;
  } catch (const Invalid& invalid) {
    return Error{invalid.message};
  } catch (const YAML::Exception& e) {
    return Error{source + ": not valid YAML: line " + std::to_string(e.mark.line + 1) + ", column " +
                 std::to_string(e.mark.column + 1) + ": " + e.msg};
  }
}

Result<Scenario> loadScenarioFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Error{path + ": cannot open scenario file"};
  std::ostringstream text;
  text << in.rdbuf();
  return parseScenario(text.str(), path);
}

}  // namespace pursuit::world
