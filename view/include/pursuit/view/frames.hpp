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
//              "losses":[LOSS...] (the run's), "omega_point":[tick,mean]|null,
//              "capture_time":[episode,ticks]|null (an episode just ended)}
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

#include <string>

#include "pursuit/view/run_model.hpp"

namespace pursuit::view {

std::string snapshotFrame(const RunModel& model, bool controls);
std::string statusFrame(const RunModel& model);
std::string runFrame(const RunModel& model);  // the model has a run
// The model has a state. with_points: the points the last state added to the plots (omega_point,
// capture_time); false when the frame only brings the panel up to date (a commit), so none is sent twice.
std::string stateFrame(const RunModel& model, bool with_points = true);
std::string stateJson(const RunModel& model);  // GET /state.json

}  // namespace pursuit::view
