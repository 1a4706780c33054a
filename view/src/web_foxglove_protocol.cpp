// The Foxglove WebSocket protocol's texts (web_foxglove.hpp). nlohmann::json for these: they are rare (one
// serverInfo and one advertise per connection, a status now and then, a client's requests).
#include <nlohmann/json.hpp>
#include <optional>
#include <utility>

#include "pursuit/view/channels.hpp"
#include "web_foxglove.hpp"

#ifndef PURSUIT_VENDOR
#define PURSUIT_VENDOR "unknown"
#endif

namespace pursuit::view::web::foxglove {

namespace {

using nlohmann::json;

// The ops of the spec this server does not serve, with the capability each needs.
constexpr std::pair<std::string_view, std::string_view> kNeedCapability[] = {
    {"advertise", "clientPublish"},
    {"unadvertise", "clientPublish"},
    {"getParameters", "parameters"},
    {"setParameters", "parameters"},
    {"subscribeParameterUpdates", "parametersSubscribe"},
    {"unsubscribeParameterUpdates", "parametersSubscribe"},
    {"subscribeConnectionGraph", "connectionGraph"},
    {"unsubscribeConnectionGraph", "connectionGraph"},
    {"fetchAsset", "assets"},
};

std::optional<std::uint32_t> uint32Of(const json& object, const char* key) {
  const auto it = object.find(key);
  if (it == object.end() || !it->is_number_unsigned()) return std::nullopt;
  const auto value = it->get<std::uint64_t>();
  if (value > UINT32_MAX) return std::nullopt;
  return static_cast<std::uint32_t>(value);
}

void readSubscribe(const json& message, ClientText& out) {
  const auto list = message.find("subscriptions");
  if (list == message.end() || !list->is_array()) {
    out.errors.push_back("subscribe without a \"subscriptions\" array");
    return;
  }
  for (std::size_t i = 0; i < list->size(); ++i) {
    const json& entry = (*list)[i];
    const auto id = entry.is_object() ? uint32Of(entry, "id") : std::nullopt;
    const auto channel = entry.is_object() ? uint32Of(entry, "channelId") : std::nullopt;
    if (id && channel)
      out.subscribe.push_back({*id, *channel});
    else
      out.errors.push_back("subscribe: subscriptions[" + std::to_string(i) +
                           "] has no unsigned 32-bit \"id\" and \"channelId\"");
  }
}

void readUnsubscribe(const json& message, ClientText& out) {
  const auto list = message.find("subscriptionIds");
  if (list == message.end() || !list->is_array()) {
    out.errors.push_back("unsubscribe without a \"subscriptionIds\" array");
    return;
  }
  for (std::size_t i = 0; i < list->size(); ++i) {
    const json& entry = (*list)[i];
    if (entry.is_number_unsigned() && entry.get<std::uint64_t>() <= UINT32_MAX)
      out.unsubscribe.push_back(entry.get<std::uint32_t>());
    else
      out.errors.push_back("unsubscribe: subscriptionIds[" + std::to_string(i) +
                           "] is not an unsigned 32-bit id");
  }
}

std::string makeAdvertise() {
  json list = json::array();
  for (const Channel& c : channels())
    list.push_back({{"id", c.id},
                    {"topic", c.topic},
                    {"encoding", c.encoding},
                    {"schemaName", c.schema_name},
                    {"schema", c.schema},
                    {"schemaEncoding", c.schema_encoding}});
  return json{{"op", "advertise"}, {"channels", std::move(list)}}.dump();
}

}  // namespace

std::string serverInfo(std::string_view session_id) {
  return json{{"op", "serverInfo"},
              {"name", "pursuit view"},
              {"capabilities", json::array()},
              {"supportedEncodings", json::array()},
              {"metadata", {{"vendor", PURSUIT_VENDOR}}},
              {"sessionId", session_id}}
      .dump();
}

const std::string& advertise() {
  static const std::string text = makeAdvertise();
  return text;
}

std::string status(Level level, std::string_view message) {
  // Invalid UTF-8 (a client's bytes quoted back) is replaced, never thrown on.
  return json{{"op", "status"}, {"level", static_cast<int>(level)}, {"message", message}}.dump(
      -1, ' ', false, json::error_handler_t::replace);
}

ClientText parseClientText(std::string_view text) {
  ClientText out;
  const json message = json::parse(text, nullptr, false);
  if (message.is_discarded()) {
    out.errors.push_back("a text message that is not JSON");
    return out;
  }
  const auto op = message.is_object() ? message.find("op") : message.end();
  if (!message.is_object() || op == message.end() || !op->is_string()) {
    out.errors.push_back("a message that is not a JSON object with an \"op\" string");
    return out;
  }
  const auto& full = op->get_ref<const std::string&>();
  const std::string name = full.size() > 64 ? full.substr(0, 64) + "..." : full;  // quoted back
  if (name == "subscribe") {
    out.op = ClientText::Op::kSubscribe;
    readSubscribe(message, out);
  } else if (name == "unsubscribe") {
    out.op = ClientText::Op::kUnsubscribe;
    readUnsubscribe(message, out);
  } else {
    for (const auto& [known, capability] : kNeedCapability)
      if (name == known) {
        out.errors.push_back("op '" + name + "' needs the " + std::string(capability) +
                             " capability, which this server does not offer");
        return out;
      }
    out.errors.push_back("unknown op '" + name + "'");
  }
  return out;
}

DataHeader dataHeader(std::uint32_t subscription, std::uint64_t log_time_ns) {
  DataHeader header{};
  header[0] = 0x01;
  for (int i = 0; i < 4; ++i) header[1 + i] = static_cast<char>((subscription >> (8 * i)) & 0xff);
  for (int i = 0; i < 8; ++i) header[5 + i] = static_cast<char>((log_time_ns >> (8 * i)) & 0xff);
  return header;
}

}  // namespace pursuit::view::web::foxglove
