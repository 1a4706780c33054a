// The derived channels' JSON (viz_json.hpp).
#include "viz_json.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>

namespace pursuit::view::viz {

namespace {

// An entity's fields around its primitives: the empty arrays of the primitives not drawn are written so
// that a reader need not know they may be missing.
constexpr std::string_view kEntityTail =
    R"(,"arrows":[],"spheres":[],"cylinders":[],"lines":[],"triangles":[],"models":[]})";
constexpr std::string_view kIdentity = R"("orientation":{"x":0,"y":0,"z":0,"w":1}})";

// The groups' colours (an evader and its pursuers), by evader id; spare pursuers are grey.
constexpr std::string_view kPalette[] = {"0.90,\"g\":0.30,\"b\":0.24", "0.20,\"g\":0.60,\"b\":0.86",
                                         "0.18,\"g\":0.80,\"b\":0.44", "0.95,\"g\":0.77,\"b\":0.06",
                                         "0.61,\"g\":0.35,\"b\":0.71", "0.90,\"g\":0.49,\"b\":0.13",
                                         "0.10,\"g\":0.74,\"b\":0.61", "0.91,\"g\":0.30,\"b\":0.60"};
constexpr std::string_view kGrey = "0.55,\"g\":0.55,\"b\":0.55";
constexpr std::string_view kObstacleColor = "0.30,\"g\":0.30,\"b\":0.36";

std::string_view colorOf(const Pose& a) {
  const std::int64_t group = a.role == 1 ? static_cast<std::int64_t>(a.id) : a.group;
  return group < 0 ? kGrey : kPalette[group % std::size(kPalette)];
}

// Which of two agents on one cell the grid shows: an evader over a pursuer in a group over a spare one.
int rankOf(std::uint8_t cell) { return cell == kEvader ? 3 : cell == kGrouped ? 2 : cell == kSpare ? 1 : 0; }

// {"pose":{...} of a primitive centred at (x, y) (multiples of 0.5: written as such, not by to_chars) at
// height `z` (written), unrotated; the caller closes the object.
void appendCentre(std::string& out, double x, double y, std::string_view z) {
  out += R"({"pose":{"position":{"x":)";
  appendNumber(out, x);
  out += R"(,"y":)";
  appendNumber(out, y);
  out += R"(,"z":)";
  out += z;
  out += "},";
  out += kIdentity;
}

// A cube at (x, y, z) of `size` (written: "x":..,"y":..,"z":..) in `rgb` with `alpha`.
void appendCube(std::string& out, double x, double y, std::string_view z, std::string_view size,
                std::string_view rgb, std::string_view alpha) {
  appendCentre(out, x, y, z);
  out += R"(,"size":{)";
  out += size;
  out += R"(},"color":{"r":)";
  out += rgb;
  out += R"(,"a":)";
  out += alpha;
  out += "}}";
}

void beginEntity(std::string& out, std::string_view id, std::uint64_t ns) {
  out += R"({"timestamp":)";
  appendTime(out, ns);
  out += R"(,"frame_id":"grid","id":")";
  out += id;
  out += R"(","lifetime":{"sec":0,"nsec":0},"frame_locked":false,"metadata":[],"cubes":[)";
}

void appendAgents(std::string& out, const DrawnState& state, std::uint64_t ns) {
  beginEntity(out, "agents", ns);
  bool first = true;
  for (const Pose& a : state.agents) {
    if (!std::exchange(first, false)) out += ',';
    if (a.role == 1)
      appendCube(out, a.x + 0.5, a.y + 0.5, "0.4", R"("x":0.8,"y":0.8,"z":0.8)", colorOf(a), "1");
    else
      appendCube(out, a.x + 0.5, a.y + 0.5, "0.3", R"("x":0.6,"y":0.6,"z":0.6)", colorOf(a), "1");
  }
  out += R"(],"texts":[)";
  first = true;
  for (const Pose& a : state.agents) {
    if (!std::exchange(first, false)) out += ',';
    appendCentre(out, a.x + 0.5, a.y + 0.5, "1.2");
    out +=
        R"(,"billboard":true,"font_size":14,"scale_invariant":true,"color":{"r":1,"g":1,"b":1,"a":1},"text":")";
    out += a.role == 1 ? 'E' : 'P';
    appendInt(out, a.id);
    out += "\"}";
  }
  out += ']';
  out += kEntityTail;
}

void appendSlots(std::string& out, const RunInfo& run, const DrawnState& state, std::uint64_t ns) {
  beginEntity(out, "capture_slots", ns);
  bool first = true;
  for (const Pose& e : state.agents) {
    if (e.role != 1) continue;
    constexpr int kSteps[4][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
    for (const auto& step : kSteps) {
      const int x = e.x + step[0], y = e.y + step[1];
      if (x < 0 || y < 0 || x >= run.width || y >= run.height) continue;
      if (run.cells[static_cast<std::size_t>(y) * run.width + x] != 0) continue;
      if (!std::exchange(first, false)) out += ',';
      appendCube(out, x + 0.5, y + 0.5, "0.025", R"("x":0.9,"y":0.9,"z":0.05)", colorOf(e), "0.35");
    }
  }
  out += R"(],"texts":[])";
  out += kEntityTail;
}

}  // namespace

void appendInt(std::string& out, std::int64_t value) {
  char buffer[24];
  const auto end = std::to_chars(buffer, buffer + sizeof buffer, value).ptr;
  out.append(buffer, end);
}

void appendNumber(std::string& out, double value) {
  if (!std::isfinite(value)) {
    out += "null";
    return;
  }
  const double twice = value * 2;
  if (std::abs(twice) < 1e9 && twice == std::floor(twice)) {  // a cell's corner or centre: fast
    const auto halves = static_cast<std::int64_t>(twice);
    if (halves < 0 && halves % 2 != 0 && halves / 2 == 0) out += '-';  // -0.5
    appendInt(out, halves / 2);
    if (halves % 2 != 0) out += ".5";
    return;
  }
  char buffer[32];
  const auto end = std::to_chars(buffer, buffer + sizeof buffer, value).ptr;
  out.append(buffer, end);
}

void appendQuoted(std::string& out, std::string_view text) {
  out += '"';
  for (const char c : text) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char escaped[8];
      std::snprintf(escaped, sizeof escaped, "\\u%04x", static_cast<unsigned>(c));
      out += escaped;
    } else {
      out += c;
    }
  }
  out += '"';
}

void appendTime(std::string& out, std::uint64_t ns) {
  out += R"({"sec":)";
  appendInt(out, static_cast<std::int64_t>(ns / 1'000'000'000));
  out += R"(,"nsec":)";
  appendInt(out, static_cast<std::int64_t>(ns % 1'000'000'000));
  out += '}';
}

void appendBase64(std::string& out, const std::uint8_t* data, std::size_t size) {
  static constexpr char kDigits[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  const std::size_t start = out.size();
  out.resize(start + (size + 2) / 3 * 4);
  char* to = out.data() + start;
  std::size_t i = 0;
  for (; i + 3 <= size; i += 3, to += 4) {
    const unsigned v = (data[i] << 16) | (data[i + 1] << 8) | data[i + 2];
    to[0] = kDigits[v >> 18];
    to[1] = kDigits[(v >> 12) & 63];
    to[2] = kDigits[(v >> 6) & 63];
    to[3] = kDigits[v & 63];
  }
  if (i < size) {
    const unsigned v = (data[i] << 16) | (i + 1 < size ? data[i + 1] << 8 : 0);
    to[0] = kDigits[v >> 18];
    to[1] = kDigits[(v >> 12) & 63];
    to[2] = i + 1 < size ? kDigits[(v >> 6) & 63] : '=';
    to[3] = '=';
  }
}

void gridCells(const RunInfo& run, const DrawnState& state, std::vector<std::uint8_t>& cells) {
  cells.assign(run.cells.begin(), run.cells.end());
  for (std::uint8_t& c : cells) c = c != 0 ? kObstacle : kFree;
  for (const Pose& a : state.agents) {
    if (a.x < 0 || a.y < 0 || a.x >= run.width || a.y >= run.height) continue;
    const Cell code = a.role == 1 ? kEvader : a.group >= 0 ? kGrouped : kSpare;
    std::uint8_t& cell = cells[static_cast<std::size_t>(a.y) * run.width + a.x];
    if (rankOf(code) > rankOf(cell)) cell = code;
  }
}

void appendGrid(std::string& out, const RunInfo& run, const std::vector<std::uint8_t>& cells,
                std::uint64_t ns) {
  out += R"({"timestamp":)";
  appendTime(out, ns);
  out += R"(,"frame_id":"grid","pose":{"position":{"x":0,"y":0,"z":0},)";
  out += kIdentity;
  out += R"(,"column_count":)";
  appendInt(out, run.width);
  out += R"(,"cell_size":{"x":1,"y":1},"row_stride":)";
  appendInt(out, run.width);
  out += R"(,"cell_stride":1,"fields":[{"name":"cell","offset":0,"type":1}],"data":")";
  appendBase64(out, cells.data(), cells.size());
  out += "\"}";
}

std::size_t obstacleRuns(const RunInfo& run) {
  std::size_t runs = 0;
  for (int y = 0; y < run.height; ++y) {
    const auto row = static_cast<std::size_t>(y) * run.width;
    for (int x = 0; x < run.width; ++x)
      runs += run.cells[row + x] != 0 && (x == 0 || run.cells[row + x - 1] == 0);
  }
  return runs;
}

std::string obstaclesEntity(const RunInfo& run, std::uint64_t ns, bool cubes) {
  std::string out;
  beginEntity(out, "obstacles", ns);
  bool first = true;
  for (int y = 0; y < run.height && cubes; ++y)
    for (int x = 0; x < run.width;) {
      const auto row = static_cast<std::size_t>(y) * run.width;
      if (run.cells[row + x] == 0) {
        ++x;
        continue;
      }
      int end = x;
      while (end < run.width && run.cells[row + end] != 0) ++end;
      if (!std::exchange(first, false)) out += ',';
      const std::string size = R"("x":)" + std::to_string(end - x) + R"(,"y":1,"z":1)";
      appendCube(out, (x + end) / 2.0, y + 0.5, "0.5", size, kObstacleColor, "1");
      x = end;
    }
  out += R"(],"texts":[])";
  out += kEntityTail;
  return out;
}

void appendScene(std::string& out, const RunInfo& run, const DrawnState& state, std::uint64_t ns,
                 std::string_view also) {
  out += R"({"deletions":[],"entities":[)";
  appendAgents(out, state, ns);
  out += ',';
  appendSlots(out, run, state, ns);
  if (!also.empty()) {
    out += ',';
    out += also;
  }
  out += "]}";
}

void appendSceneOf(std::string& out, std::string_view entities, std::uint64_t ns, bool delete_all) {
  out += R"({"deletions":[)";
  if (delete_all) {
    out += R"({"timestamp":)";
    appendTime(out, ns);
    out += R"(,"type":1,"id":""})";
  }
  out += R"(],"entities":[)";
  out += entities;
  out += "]}";
}

void appendMetrics(std::string& out, const DrawnState& state, double omega, const EpochView& epoch,
                   std::size_t captured) {
  out += R"({"episode":)";
  appendInt(out, state.episode);
  out += R"(,"tick":)";
  appendInt(out, state.tick);
  out += R"(,"task_epoch":)";
  appendInt(out, state.task_epoch);
  out += R"(,"omega":)";
  appendNumber(out, omega);
  out += R"(,"tsd":)";
  appendNumber(out, epoch.tsd);
  out += R"(,"rounds":)";
  appendInt(out, epoch.rounds);
  out += R"(,"deliveries":)";
  appendInt(out, static_cast<std::int64_t>(epoch.deliveries));
  out += R"(,"agreement_latency_ms":)";
  if (epoch.latency_ms)
    appendNumber(out, *epoch.latency_ms);
  else
    out += "null";
  out += R"(,"agents":)";
  appendInt(out, static_cast<std::int64_t>(state.agents.size()));
  out += R"(,"captured":)";
  appendInt(out, static_cast<std::int64_t>(captured));
  out += '}';
}

void appendLog(std::string& out, std::uint64_t ns, LogLevel level, std::string_view message) {
  out += R"({"timestamp":)";
  appendTime(out, ns);
  out += R"(,"level":)";
  appendInt(out, static_cast<int>(level));
  out += R"(,"message":)";
  appendQuoted(out, message);
  out += R"(,"name":"pursuit view","file":"","line":0})";
}

}  // namespace pursuit::view::viz
