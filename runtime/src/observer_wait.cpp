#include "observer_wait.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>

namespace pursuit::runtime {

std::size_t ObserverWait::matched(std::size_t agents) const {
  const std::size_t readers =
      std::min(bus_.matchedReaders(protocol::Topic::kMap), bus_.matchedReaders(protocol::Topic::kState));
  return readers > agents ? readers - agents : 0;
}

bool ObserverWait::ready(std::size_t agents) {
  if (wanted_ == 0) return true;
  const std::size_t now = matched(agents);
  if (now >= wanted_) {
    spdlog::info("world: {} observer{} matched", now, now == 1 ? "" : "s");
    return true;
  }
  if (!said_)
    spdlog::info("world: all {} agents present; waiting for {} observer{} (--observers), {} matched", agents,
                 wanted_, wanted_ == 1 ? "" : "s", now);
  said_ = true;
  return false;
}

void ObserverWait::firstStateOut(std::chrono::milliseconds ack) {
  if (wanted_ > 0) bus_.flush(ack);
}

std::string ObserverWait::problem(std::size_t agents) const {
  const std::size_t now = matched(agents);
  if (now >= wanted_) return {};
  return std::to_string(wanted_) + " observer" + (wanted_ == 1 ? "" : "s") + " awaited (--observers), " +
         std::to_string(now) +
         " matched (readers of pursuit/world/map and pursuit/world/state beyond the agents'): start `pursuit "
         "record` or `view` on the same domain and network before the run";
}

}  // namespace pursuit::runtime
