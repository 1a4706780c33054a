#include "pursuit/protocol/messages.hpp"

namespace pursuit::protocol {

std::string_view topicName(Topic t) {
  switch (t) {
    case Topic::kMap:
      return "pursuit/world/map";
    case Topic::kState:
      return "pursuit/world/state";
    case Topic::kIntent:
      return "pursuit/agent/intent";
    case Topic::kAdvert:
      return "pursuit/coalition/advert";
    case Topic::kProposal:
      return "pursuit/coalition/proposal";
    case Topic::kCommit:
      return "pursuit/coalition/commit";
    case Topic::kStatus:
      return "pursuit/agent/status";
  }
  return "?";
}

std::uint32_t keyOf(const Message& m) {
  return std::visit(
      [](const auto& x) -> std::uint32_t {
        if constexpr (requires { x.agent_id; })
          return x.agent_id;
        else
          return 0;
      },
      m);
}

}  // namespace pursuit::protocol
