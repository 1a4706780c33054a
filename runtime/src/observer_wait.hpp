// The observers a world waits for before its first tick (WorldOptions::observers): `pursuit record` or
// `view` started before the run, or any other tool reading the world's topics, so that they see the run
// from its first state. The world's state writer keeps one sample for its readers and waits for none
// (DESIGN §7): a reader that discovery matches after the run began never gets the states before. An
// observer counts once DDS has matched it to both the map and the state writer beyond the agents' own
// readers (each agent reads both; another world reads the map only). Private to the runtime.
#pragma once

#include <chrono>
#include <cstdint>
#include <string>

#include "pursuit/dds/bus.hpp"

namespace pursuit::runtime {

class ObserverWait {
 public:
  ObserverWait(dds::Bus& bus, std::uint32_t wanted) : bus_(bus), wanted_(wanted) {}

  // The observers matched now, beyond `agents` readers of the agents (0 when fewer are matched).
  std::size_t matched(std::size_t agents) const;
  // Every observer wanted is matched. Logs, once, that the agents are in and the run waits for observers.
  bool ready(std::size_t agents);
  // After the run's first state went out: waits (at most `ack`) until every matched reader acknowledged
  // it. A writer matches a reader before that reader may have matched the writer, and until it has, the
  // samples it is sent are dropped; the first state, kept until acknowledged, reaches it whole, and the
  // reliable writer delivers the next ones in turn. Nothing when no observer is wanted.
  void firstStateOut(std::chrono::milliseconds ack);
  // What is missing, for the refusal at the start-up deadline; empty when nothing is.
  std::string problem(std::size_t agents) const;

 private:
  dds::Bus& bus_;
  const std::uint32_t wanted_;
  bool said_ = false;  // the wait was logged
};

}  // namespace pursuit::runtime
