// libFuzzer target: the scenario loader (world::parseScenario) on arbitrary bytes. A bad scenario must come
// back as an Error naming the source; a good one must describe itself (what the world announces on the wire).
#include <cassert>
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "pursuit/world/scenario.hpp"
#include "pursuit/world/scenario_description.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace w = pursuit::world;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const auto scenario = w::parseScenario(text, "fuzz.yaml");
  if (!scenario) {
    assert(scenario.error().message.starts_with("fuzz.yaml"));
    return 0;
  }
  const w::Scenario& s = scenario.value();
  assert(s.grid.width() * s.grid.height() <= w::kMaxGridCells);
  assert(s.pursuers.size() + s.evaders.size() <= static_cast<std::size_t>(w::kMaxAgents));
  // The description is what another process compares with its own copy: it must not differ from itself.
  const std::string description = w::scenarioText(s);
  assert(w::scenarioDigest(s) == w::scenarioDigest(description));
  assert(w::scenarioDifferences(s, description, "fuzz").empty());
  return 0;
}
