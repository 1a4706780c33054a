// The Foxglove WebSocket protocol's texts (internal to pursuit::view): what the server says (serverInfo,
// advertise, status) and what it reads of a client's text messages (subscribe, unsubscribe), each wrong
// part of one named in a sentence for a status message. The spec is foxglove/ws-protocol's docs/spec.md;
// this server has no capability, so every other op a client may send is refused by name.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace pursuit::view::web::foxglove {

enum class Level : int { kInfo = 0, kWarning = 1, kError = 2 };

// {"op":"serverInfo",...}: name "pursuit view", no capabilities, the vendor built in as metadata.
std::string serverInfo(std::string_view session_id);
// {"op":"advertise","channels":[...]}: every channel of channels(), computed once.
const std::string& advertise();
// {"op":"status","level":...,"message":...}
std::string status(Level level, std::string_view message);

struct Subscribe {
  std::uint32_t id = 0;
  std::uint32_t channel = 0;
};

// A client's text message as read: an op this server serves, with its arguments, and a sentence for each
// part that is wrong (the whole message when it is not JSON or has no op; an entry of a list otherwise).
struct ClientText {
  enum class Op { kNone, kSubscribe, kUnsubscribe } op = Op::kNone;
  std::vector<Subscribe> subscribe;
  std::vector<std::uint32_t> unsubscribe;
  std::vector<std::string> errors;
};
ClientText parseClientText(std::string_view text);

// A Message Data frame's header: opcode 0x01, the subscription id (uint32 LE), the log time (uint64 LE).
using DataHeader = std::array<char, 13>;
DataHeader dataHeader(std::uint32_t subscription, std::uint64_t log_time_ns);

}  // namespace pursuit::view::web::foxglove
