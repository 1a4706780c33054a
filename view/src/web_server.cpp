// Placeholder until the server lands (development skeleton; replaced before anything ships).
#include "pursuit/view/web_server.hpp"

namespace pursuit::view {

std::string Endpoint::text() const { return host + ":" + std::to_string(port); }
Result<Endpoint> parseEndpoint(std::string_view) { return Error{"not built yet"}; }
Result<std::unique_ptr<WebServer>> WebServer::start(const Endpoint&, std::string_view, Hooks) {
  return Error{"not built yet"};
}

}  // namespace pursuit::view
