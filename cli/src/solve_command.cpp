#include "pursuit/cli/solve_command.hpp"

#include <chrono>
#include <fstream>
#include <iostream>
#include <limits>
#include <sstream>

#include "pursuit/world/scenario.hpp"

namespace pursuit::cli {
namespace {

using nlohmann::json;

struct Bad {
  std::string message;
};

const json& field(const json& object, const char* key, const std::string& at) {
  if (!object.is_object()) throw Bad{at + ": expected an object"};
  auto it = object.find(key);
  if (it == object.end()) throw Bad{(at.empty() ? "" : at + ".") + key + ": missing"};
  return *it;
}

std::string path(const std::string& at, const char* key) { return (at.empty() ? "" : at + ".") + key; }

long long integer(const json& object, const char* key, const std::string& at, long long lo, long long hi) {
  const json& v = field(object, key, at);
  if (!v.is_number_integer()) throw Bad{path(at, key) + ": expected an integer, got " + v.dump()};
  const long long x = v.get<long long>();
  if (v.is_number_unsigned() && v.get<unsigned long long>() > static_cast<unsigned long long>(hi))
    throw Bad{path(at, key) + ": " + v.dump() + " is out of range"};
  if (x < lo) throw Bad{path(at, key) + ": " + v.dump() + (lo == 0 ? " is negative" : " is out of range")};
  if (x > hi) throw Bad{path(at, key) + ": " + v.dump() + " is out of range"};
  return x;
}

double number(const json& object, const char* key, const std::string& at) {
  const json& v = field(object, key, at);
  if (!v.is_number()) throw Bad{path(at, key) + ": expected a number, got " + v.dump()};
  return v.get<double>();
}

const json& list(const json& object, const char* key) {
  const json& v = field(object, key, "");
  if (!v.is_array()) throw Bad{std::string(key) + ": expected a list"};
  return v;
}

}  // namespace

namespace {

coordinator::PursuerInput pursuerOf(const json& j, const std::string& at) {
  coordinator::PursuerInput q;
  q.id = static_cast<std::uint32_t>(integer(j, "id", at, 0, 0xFFFFFFFFLL));
  q.pos = {static_cast<int>(integer(j, "x", at, INT32_MIN, INT32_MAX)),
           static_cast<int>(integer(j, "y", at, INT32_MIN, INT32_MAX))};
  q.tasks_achieved = static_cast<std::uint32_t>(integer(j, "tasks_achieved", at, 0, 0xFFFFFFFFLL));
  q.tasks_affected = static_cast<std::uint32_t>(integer(j, "tasks_affected", at, 0, 0xFFFFFFFFLL));
  return q;
}

coordinator::EvaderInput evaderOf(const json& j, const std::string& at) {
  coordinator::EvaderInput e;
  e.id = static_cast<std::uint32_t>(integer(j, "id", at, 0, 0xFFFFFFFFLL));
  e.pos = {static_cast<int>(integer(j, "x", at, INT32_MIN, INT32_MAX)),
           static_cast<int>(integer(j, "y", at, INT32_MIN, INT32_MAX))};
  e.required = static_cast<std::uint32_t>(integer(j, "required", at, 1, 0xFFFFFFFFLL));
  return e;
}

coordinator::TyingEntry tyingOf(const json& j, const std::string& at) {
  coordinator::TyingEntry t;
  t.evader = static_cast<std::uint32_t>(integer(j, "evader", at, 0, 0xFFFFFFFFLL));
  const json& members = field(j, "pursuers", at);
  if (!members.is_array()) throw Bad{at + ".pursuers: expected a list of pursuer ids"};
  for (const json& m : members) {
    if (!m.is_number_unsigned()) throw Bad{at + ".pursuers: " + m.dump() + " is not a pursuer id"};
    t.pursuers.push_back(m.get<std::uint32_t>());
  }
  t.value = number(j, "value", at);
  return t;
}

// Every element of the list `key` of `doc`, read by `read` with its place ("pursuers[3]") for the errors.
template <typename T, typename Read>
std::vector<T> listOf(const json& doc, const char* key, Read read) {
  const json& items = list(doc, key);
  std::vector<T> out;
  for (std::size_t i = 0; i < items.size(); ++i)
    out.push_back(read(items[i], std::string(key) + "[" + std::to_string(i) + "]"));
  return out;
}

}  // namespace

Result<coordinator::CoalitionProblem> parseCoalitionProblem(const std::string& text) {
  json doc;
  try {
    doc = json::parse(text);
  } catch (const json::exception& e) {  // parse_error, and out_of_range for a number too large for a double
    return Error{std::string("input is not JSON: ") + e.what()};
  }
  try {  // the readers throw Bad, which names the key and the value, and stops the parse here
    if (!doc.is_object()) throw Bad{"input: expected a JSON object"};
    coordinator::CoalitionProblem p;
    const json& grid = field(doc, "grid", "");
    // The grid bound of scenarios (world/scenario.hpp: the largest map the wire carries).
    p.width = static_cast<int>(integer(grid, "width", "grid", 1, world::kMaxGridSide));
    p.height = static_cast<int>(integer(grid, "height", "grid", 1, world::kMaxGridSide));
    if (static_cast<long long>(p.width) * p.height > world::kMaxGridCells)
      throw Bad{"grid: " + std::to_string(p.width) + "x" + std::to_string(p.height) + " has more than " +
                std::to_string(world::kMaxGridCells) + " cells"};
    if (doc.contains("weights")) {
      const json& w = doc["weights"];
      if (!w.is_object()) throw Bad{"weights: expected an object"};
      if (w.contains("omega")) p.weights.omega = number(w, "omega", "weights");
      if (w.contains("dist")) p.weights.dist = number(w, "dist", "weights");
      if (w.contains("tying")) p.weights.tying = number(w, "tying", "weights");
    }
    p.pursuers = listOf<coordinator::PursuerInput>(doc, "pursuers", pursuerOf);
    p.evaders = listOf<coordinator::EvaderInput>(doc, "evaders", evaderOf);
    if (doc.contains("tying")) p.tying = listOf<coordinator::TyingEntry>(doc, "tying", tyingOf);
    if (const Status valid = coordinator::validateProblem(p); !valid) throw Bad{valid.error().message};
    return p;
  } catch (const Bad& bad) {
    return Error{bad.message};
  }
}

int runSolveCommand(const SolveOptions& options) {
  std::string text;
  if (options.input == "-") {
    std::ostringstream in;
    in << std::cin.rdbuf();
    text = in.str();
  } else {
    std::ifstream in(options.input, std::ios::binary);
    if (!in) {
      std::cerr << "pursuit solve: cannot open input file '" << options.input << "'\n";
      return 2;
    }
    std::ostringstream content;
    content << in.rdbuf();
    text = content.str();
  }
  auto problem = parseCoalitionProblem(text);
  if (!problem) {
    std::cerr << "pursuit solve: invalid instance: " << problem.error().message << "\n";
    return 2;
  }
  auto solver = coordinator::makeCoalitionSolver(options.solver);
  const auto selected = coordinator::selectEvaders(problem.value());
  std::vector<std::uint32_t> required;
  for (const auto& e : selected) required.push_back(e.required);
  const auto count = coordinator::coalitionCount(problem.value().pursuers.size(), required);
  if (options.solver == "enumerate" &&
      count.log10 > std::log10(std::max(1.0, options.max_coalitions)) + 1e-12) {
    std::cerr << "pursuit solve: enumerate would visit " << count.value
              << " coalitions, more than --max-coalitions " << options.max_coalitions
              << "; use --solver exact\n";
    return 2;
  }
  coordinator::Solution solution;
  const auto start = std::chrono::steady_clock::now();
  for (unsigned k = 0; k < options.repeat; ++k) solution = solver->solve(problem.value());
  const double elapsed_us =
      std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count();
  json groups = json::array();
  for (const auto& g : solution.coalition.groups)
    groups.push_back({{"evader", g.evader}, {"pursuers", g.pursuers}});
  json out = {{"solver", options.solver},
              {"tsd", solution.coalition.tsd},
              {"groups", groups},
              {"coalitions", solution.coalitions.fits_uint64            ? json(solution.coalitions.exact)
                             : std::isfinite(solution.coalitions.value) ? json(solution.coalitions.value)
                                                                        : json(nullptr)},
              {"coalitions_log10", solution.coalitions.log10},
              {"visited", solution.visited},
              {"mean_solve_us", elapsed_us / options.repeat}};
  std::cout << out.dump() << "\n";
  return 0;
}

}  // namespace pursuit::cli
