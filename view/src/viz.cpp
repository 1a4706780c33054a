// The channel feed (channels.hpp). Placeholder: the sample's own channel only; the derived ones follow.
#include "pursuit/view/cdr.hpp"
#include "pursuit/view/channels.hpp"

namespace pursuit::view {

struct ChannelFeed::Told {};

void ChannelFeed::take(const RunModel&, const protocol::Message& sample, std::uint64_t log_time_ns,
                       std::vector<ChannelMessage>& out) {
  out.push_back({channelOf(protocol::topicOf(sample)), log_time_ns, log_time_ns, encodeCdr(sample)});
}

void ChannelFeed::reset() {
  told_.reset();
  last_drawn_ns_ = 0;
  drawn_pending_ = false;
}

}  // namespace pursuit::view
