// The page's protocol: what `view --serve` and `replay --serve` send over the WebSocket (/ws), and what
// GET /state.json answers. Every frame is one JSON text message with a "type":
//
//   snapshot  the whole picture, sent first on every connection and again to a page that lost frames:
//             {"type":"snapshot","source":"dds"|"replay","where":"domain 0","controls":bool,
//              "status":{...status frame without type...},"run":RUN|null,"state":STATE|null,
//              "trails":[[id,[[x,y],...]],...],"captures":[CAPTURE...],"losses":[LOSS...],
//              "series":{"capture_times":[[episode,ticks],...],"omega":[[tick,mean],...]},
//              "paper":{"yamam":mean capture time,"agr":mean capture time}}
//   status    {"type":"status","status":"waiting"|"running"|"over"|"refused","text":"..."}
//   run       {"type":"run", RUN}: a new map (a new run); the page forgets the old one
//   state     {"type":"state", STATE, "captures":[CAPTURE...] (the episode's so far),
//              "losses":[LOSS...] (the run's), "trails":[[id,[[x,y],...]],...] (as in the snapshot),
//              "omega_points":[[tick,mean],...] (the points since the last state frame),
//              "capture_time":[episode,ticks]|null (an episode just ended)}
//             A server sends at most one state frame per 1/60 s, of the latest state: a page draws no
//             faster, and states that come quicker are skipped, their points carried by the next frame.
//
//   RUN     = "width":W,"height":H,"obstacles":[runs...] (run lengths over the row-major cells, starting
//             with free cells: free, obstacle, free, ...), "scenario","seed" (decimal string),"coalition",
//             "planner","scenario_digest" (16 hex digits),"run_id" (16 hex digits)
//   STATE   = "episode","tick","task_epoch","digest" (16 hex digits),"phase":"running"|"episode_over"|
//             "run_over"|"refused","agents":[[id,role,x,y,group],...] (role 0 pursuer, 1 evader; group the
//             evader a pursuer pursues, -1 spare or evader),
//             "epoch":{"number","start_tick","decided","tsd","rounds","deliveries","latency_ms"|null},
//             "omega":[[pursuer id, Ω],...]
//   CAPTURE = [evader, x, y, tick];  LOSS = [agent, episode, tick]
//
// A page sends (replay only; a live view ignores them): {"op":"pause"}, {"op":"play"}, {"op":"step"},
// {"op":"speed","value":X}.
//
// GET /state.json: {"source":...,"status":"...","episode","tick","phase","agents":[{"id","role","x","y",
// "group"},...]} of the latest state the stream carried, or {"source":...,"status":"waiting",...} before
// any. Pure functions of the model.
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "pursuit/view/run_model.hpp"

namespace pursuit::view {

std::string snapshotFrame(const RunModel& model, bool controls);
std::string statusFrame(const RunModel& model);
std::string runFrame(const RunModel& model);  // the model has a run
// What the plots gained since the last state frame (the states it stands for).
struct PlotPoints {
  std::vector<std::pair<std::uint32_t, double>> omega;
  std::optional<std::pair<std::uint32_t, std::uint32_t>> capture_time;
  void add(const RunModel& model);  // the points the model's last state added
};

// The model has a state: its frame, with the points given (none for a frame that only brings the panel
// up to date, after a commit).
std::string stateFrame(const RunModel& model, const PlotPoints& points = {});
std::string stateJson(const RunModel& model);  // GET /state.json

}  // namespace pursuit::view
