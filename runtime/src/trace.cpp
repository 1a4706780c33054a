// The trace schema: one tick as a JSON line, written and read back (see trace.hpp).
#include "pursuit/runtime/trace.hpp"

#include <nlohmann/json.hpp>
#include <ostream>
#include <sstream>

namespace pursuit::runtime {

void writeTraceLine(std::ostream& out, const TraceTick& t) {
  std::ostringstream line;  // its own formatting, whatever `out`'s flags
  line << "{\"episode\":" << t.episode << ",\"tick\":" << t.tick << ",\"task_epoch\":" << t.task_epoch
       << ",\"omega\":" << t.omega << ",\"reward\":" << t.reward << ",\"evader_utility\":" << t.evader_utility
       << ",\"agents\":[";
  bool first = true;
  for (const TracePose& a : t.agents) {
    line << (first ? "" : ",") << "[" << a.id << "," << a.role << "," << a.x << "," << a.y << "," << a.group
         << "]";
    first = false;
  }
  line << "]}\n";
  out << line.str();
}

Result<TraceTick> parseTraceLine(std::string_view line, std::optional<std::uint32_t> agents_of) {
  using nlohmann::json;
  try {
    const json j = json::parse(line);
    TraceTick t;
    t.episode = j.at("episode").get<std::uint32_t>();
    t.tick = j.at("tick").get<std::uint32_t>();
    t.omega = j.at("omega").get<double>();
    t.reward = j.value("reward", 0.0);
    t.evader_utility = j.value("evader_utility", 0.0);
    if (auto epoch = j.find("task_epoch"); epoch != j.end() && epoch->is_number_unsigned())
      t.task_epoch = epoch->get<std::uint32_t>();
    if (agents_of && t.episode != *agents_of) return t;
    for (const json& a : j.at("agents"))
      t.agents.push_back({a.at(0).get<std::uint32_t>(), a.at(1).get<int>(), a.at(2).get<int>(),
                          a.at(3).get<int>(), a.at(4).get<int>()});
    return t;
  } catch (const std::exception& e) {  // json::exception: not JSON, a key missing, a value of the wrong type
    return Error{e.what()};
  }
}

}  // namespace pursuit::runtime
