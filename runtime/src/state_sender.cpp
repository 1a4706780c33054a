// The world's states as sent: deadline, re-sending, pacing (see state_sender.hpp).
#include "state_sender.hpp"

namespace pursuit::runtime {

using dds::Clock;

StateSender::StateSender(dds::Bus& bus, std::chrono::milliseconds intent_timeout,
                         std::chrono::milliseconds min_tick)
    : bus_(bus), intent_timeout_(intent_timeout), min_tick_(min_tick) {}

void StateSender::publish(protocol::WorldStateMsg m, Clock::time_point now) {
  (void)bus_.publish(m);
  deadline_ = now + intent_timeout_;
  last_publish_ = now;
  next_resend_ = now + intent_timeout_ / 4;
  last_ = std::move(m);
  held_until_.reset();
}

bool StateSender::hold(Clock::time_point now) {
  if (min_tick_.count() <= 0 || now >= last_publish_ + min_tick_) return false;
  held_until_ = last_publish_ + min_tick_;
  return true;
}

bool StateSender::resendIfDue(Clock::time_point now) {
  if (now < next_resend_ || now >= deadline_) return false;
  (void)bus_.publish(last_);  // the agents that answered ignore it; one that never read it answers now
  next_resend_ = now + intent_timeout_ / 4;
  return true;
}

}  // namespace pursuit::runtime
