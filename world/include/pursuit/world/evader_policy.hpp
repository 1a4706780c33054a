// Evader policies (DESIGN §3): random, flee, flee:p. Deterministic given the evader's Rng.
// Called from the evader's own loop; not thread-safe (uses the caller's Rng and distance cache).
#pragma once

#include <string>
#include <string_view>

#include "pursuit/core/result.hpp"
#include "pursuit/world/game.hpp"
#include "pursuit/world/geodesic.hpp"
#include "pursuit/world/rng.hpp"

namespace pursuit::world {

struct EvaderPolicy {
  enum class Kind { kRandom, kFlee };
  Kind kind = Kind::kFlee;
  double flee_probability = 1.0;  // flee:p — flee with probability p, random otherwise
};

// "random", "flee" or "flee:p" with p in [0, 1].
Result<EvaderPolicy> parseEvaderPolicy(std::string_view text);
std::string formatEvaderPolicy(const EvaderPolicy& policy);

// The action of the evader at agents()[self] for the current state of `game`.
Action chooseEvaderAction(const Game& game, int self, const EvaderPolicy& policy, Rng& rng,
                          GeodesicDistances& distances);

}  // namespace pursuit::world
