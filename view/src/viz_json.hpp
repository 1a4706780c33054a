// The derived channels' JSON, written by appending to a string (internal to pursuit::view): no JSON DOM,
// no per-field allocation, because a grid, a scene and the metrics are written for most world states of a
// run of a thousand ticks a second. Each function appends one whole message, or one part of one.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "pursuit/view/run_model.hpp"

namespace pursuit::view::viz {

enum class LogLevel : int { kInfo = 2, kWarning = 3, kError = 4 };  // foxglove.LogLevel

// The codes of the grid's "cell" field.
enum Cell : std::uint8_t { kFree = 0, kObstacle = 1, kEvader = 2, kGrouped = 3, kSpare = 4 };

void appendInt(std::string& out, std::int64_t value);
void appendNumber(std::string& out, double value);  // shortest round-trip form; null when not finite
void appendQuoted(std::string& out, std::string_view text);
void appendTime(std::string& out, std::uint64_t ns);  // {"sec":S,"nsec":N}
void appendBase64(std::string& out, const std::uint8_t* data, std::size_t size);

// The cells as the grid draws them: the map's, then each agent's code on its cell (an evader over a
// pursuer over a spare, should two share one). `cells` is the caller's buffer, resized.
void gridCells(const RunInfo& run, const DrawnState& state, std::vector<std::uint8_t>& cells);
// foxglove.Grid of `cells` (gridCells) in frame "grid", cell (x, y) at [x, x+1) × [y, y+1).
void appendGrid(std::string& out, const RunInfo& run, const std::vector<std::uint8_t>& cells,
                std::uint64_t ns);

// The runs of obstacle cells along the rows: the cubes obstaclesEntity would draw.
std::size_t obstacleRuns(const RunInfo& run);
// The obstacles as one scene entity ("obstacles"): a cube per run of obstacle cells along a row; with
// `cubes` false, none (a map too big for the scene: /viz/grid shows it).
std::string obstaclesEntity(const RunInfo& run, std::uint64_t ns, bool cubes = true);
// foxglove.SceneUpdate with the agents (a cube and a label each, coloured by group) and the capture slots
// (each evader's free 4-neighbours, flat and translucent in its colour), then `also` (entities, or empty).
void appendScene(std::string& out, const RunInfo& run, const DrawnState& state, std::uint64_t ns,
                 std::string_view also);
// foxglove.SceneUpdate of `entities`; `delete_all`: it first deletes every entity shown before (a new map).
void appendSceneOf(std::string& out, std::string_view entities, std::uint64_t ns, bool delete_all);

// pursuit.Metrics of the state just taken.
void appendMetrics(std::string& out, const DrawnState& state, double omega, const EpochView& epoch,
                   std::size_t captured);
// foxglove.Log from "pursuit view".
void appendLog(std::string& out, std::uint64_t ns, LogLevel level, std::string_view message);

}  // namespace pursuit::view::viz
