// How the world sends its states (DESIGN §7): the state last published and its intent deadline; that state
// sent again every intent_timeout / 4 while intents are missing (a keep-last reader can lose it under a
// flood of other writers' samples, and its agent would never answer it); and the pacing (min_tick) that
// holds the next state until its time. Private to the runtime; owned by the world's thread.
#pragma once

#include <chrono>
#include <cstdint>
#include <optional>

#include "pursuit/dds/bus.hpp"

namespace pursuit::runtime {

class StateSender {
 public:
  StateSender(dds::Bus& bus, std::chrono::milliseconds intent_timeout, std::chrono::milliseconds min_tick);

  // Publishes `m` now and starts its intent deadline; a held state is held no more.
  void publish(protocol::WorldStateMsg m, dds::Clock::time_point now);
  // A next state is ready at `now`: true when it must wait (min_tick after the previous), false when it
  // may go out at once. While held, heldUntil() says until when.
  bool hold(dds::Clock::time_point now);
  const std::optional<dds::Clock::time_point>& heldUntil() const { return held_until_; }
  // Sends the last state again when it is due and its deadline has not passed: true when sent.
  bool resendIfDue(dds::Clock::time_point now);

  dds::Clock::time_point deadline() const { return deadline_; }  // of the intents of the last state
  dds::Clock::time_point nextResend() const { return next_resend_; }

 private:
  dds::Bus& bus_;
  std::chrono::milliseconds intent_timeout_;
  std::chrono::milliseconds min_tick_;
  protocol::WorldStateMsg last_;
  dds::Clock::time_point deadline_{};
  dds::Clock::time_point last_publish_{};
  dds::Clock::time_point next_resend_{};
  std::optional<dds::Clock::time_point> held_until_;
};

}  // namespace pursuit::runtime
