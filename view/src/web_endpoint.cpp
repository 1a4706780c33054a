// The address `--serve [HOST:]PORT` names, and why one could not be listened on, in plain words.
#include <boost/asio/ip/address.hpp>
#include <boost/system/error_code.hpp>
#include <optional>

#include "pursuit/view/web_server.hpp"
#include "web_core.hpp"

namespace pursuit::view {

namespace {

std::string named(std::string_view text) { return "--serve '" + std::string(text) + "'"; }

std::optional<std::uint16_t> parsePort(std::string_view digits) {
  if (digits.empty() || digits.size() > 5) return std::nullopt;
  unsigned value = 0;
  for (char c : digits) {
    if (c < '0' || c > '9') return std::nullopt;
    value = value * 10 + static_cast<unsigned>(c - '0');
  }
  if (value > 65535) return std::nullopt;
  return static_cast<std::uint16_t>(value);
}

// The host as the socket layer writes it ("::0001" becomes "::1"); "localhost" is 127.0.0.1. Names are
// not looked up: the server listens on an address of this machine, which is known by number.
Result<std::string> parseHost(std::string_view host, bool bracketed) {
  boost::system::error_code error;
  const std::string text(host);
  if (bracketed) {
    auto v6 = boost::asio::ip::make_address_v6(text, error);
    if (!error) return v6.to_string();
    boost::asio::ip::make_address_v4(text, error);
    if (!error) return Error{"'" + text + "' is IPv4: brackets are for IPv6 addresses only"};
    return Error{"'" + text + "' is not an IPv6 address"};
  }
  if (text == "localhost") return std::string("127.0.0.1");
  auto v4 = boost::asio::ip::make_address_v4(text, error);
  if (!error) return v4.to_string();
  return Error{"'" + text + "' is not an IPv4 or IPv6 address"};
}

}  // namespace

std::string Endpoint::text() const {
  if (fd >= 0) return "fd:" + std::to_string(fd);
  const std::string port_text = std::to_string(port);
  if (host.find(':') != std::string::npos) return "[" + host + "]:" + port_text;
  return host + ":" + port_text;
}

Result<Endpoint> parseEndpoint(std::string_view text) {
  if (text.substr(0, 3) == "fd:") {
    const auto number = parsePort(text.substr(3));
    if (!number || *number > 1023)
      return Error{named(text) + ": fd:N needs a descriptor number from 0 to 1023"};
    Endpoint inherited;
    inherited.fd = *number;
    return inherited;
  }
  std::string_view host;
  std::string_view port = text;
  const bool bracketed = !text.empty() && text.front() == '[';
  if (bracketed) {
    const auto close = text.find(']');
    if (close == std::string_view::npos) return Error{named(text) + ": the IPv6 address has no closing ']'"};
    host = text.substr(1, close - 1);
    const auto rest = text.substr(close + 1);
    if (rest.empty() || rest.front() != ':')
      return Error{named(text) + ": a port must follow the address, as in [::1]:8080"};
    port = rest.substr(1);
  } else if (const auto colon = text.rfind(':'); colon != std::string_view::npos) {
    host = text.substr(0, colon);
    port = text.substr(colon + 1);
    if (host.find(':') != std::string_view::npos)
      return Error{named(text) + ": an IPv6 address goes in brackets, as in [::1]:8080"};
    if (host.empty()) return Error{named(text) + ": no host before ':' (leave out the ':' for 127.0.0.1)"};
  }
  const auto number = parsePort(port);
  if (!number) return Error{named(text) + ": the port must be a number from 0 to 65535"};
  Endpoint endpoint;
  endpoint.port = *number;
  if (host.empty() && !bracketed) return endpoint;
  auto address = parseHost(host, bracketed);
  if (!address) return Error{named(text) + ": " + address.error().message};
  endpoint.host = std::move(address).value();
  return endpoint;
}

namespace web {

std::string describeListenError(const Endpoint& at, const boost::system::error_code& error) {
  namespace errc = boost::system::errc;
  const std::string where = at.text();
  if (error == errc::address_in_use) return where + " is in use by another program";
  if (error == errc::permission_denied || error == errc::operation_not_permitted) {
    if (at.port != 0 && at.port < 1024)
      return where + ": permission denied (ports below 1024 need privileges)";
    return where + ": permission denied";
  }
  if (error == errc::address_not_available) return where + ": not an address of this machine";
  if (error == errc::address_family_not_supported) return where + ": IPv6 is not available on this machine";
  return where + ": cannot listen there (" + error.message() + ")";
}

}  // namespace web

}  // namespace pursuit::view
