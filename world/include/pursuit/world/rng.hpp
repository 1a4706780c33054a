// Deterministic random numbers, identical on every platform and compiler (no std distributions):
// xoshiro256** seeded through SplitMix64. One Rng per agent; not thread-safe.
#pragma once

#include <cstdint>

namespace pursuit::world {

std::uint64_t splitMix64(std::uint64_t& state);
// A seed for stream `stream` (agent id, episode, ...) of a run seeded with `seed`.
std::uint64_t deriveSeed(std::uint64_t seed, std::uint64_t stream);

class Rng {
 public:
  explicit Rng(std::uint64_t seed);
  std::uint64_t next();
  // Uniform in [0, n); n >= 1. Unbiased (rejection).
  std::uint32_t below(std::uint32_t n);
  // Uniform in [0, 1), 53 bits.
  double uniform();

 private:
  std::uint64_t s_[4];
};

}  // namespace pursuit::world
