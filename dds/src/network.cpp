#include "pursuit/dds/network.hpp"

#include <arpa/inet.h>
#include <ifaddrs.h>
#include <net/if.h>
#include <netdb.h>
#include <netinet/in.h>
#include <unistd.h>

#include <cctype>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>

#include "pursuit/dds/dds_bus.hpp"

namespace pursuit::dds {
namespace {

bool builtOnCyclone() { return ddsVendor().rfind("cyclonedds", 0) == 0; }

// The IPv4 address of `host` (a name or a dotted address), or an error naming the option.
Result<std::string> resolveHost(const std::string& host, const std::string& option) {
  if (host.empty()) return Error{option + ": an empty host name"};
  addrinfo hints{};
  hints.ai_family = AF_INET;
  hints.ai_socktype = SOCK_DGRAM;
  addrinfo* found = nullptr;
  const int rc = getaddrinfo(host.c_str(), nullptr, &hints, &found);
  if (rc != 0 || !found)
    return Error{option + ": cannot resolve host '" + host + "' to an IPv4 address: " + gai_strerror(rc)};
  char text[INET_ADDRSTRLEN] = {};
  inet_ntop(AF_INET, &reinterpret_cast<sockaddr_in*>(found->ai_addr)->sin_addr, text, sizeof text);
  freeaddrinfo(found);
  return std::string(text);
}

// The root element of an XML file ("CycloneDDS", "profiles", "dds"), skipping the declaration and comments.
std::string rootElement(const std::string& xml) {
  std::size_t i = 0;
  while ((i = xml.find('<', i)) != std::string::npos) {
    if (xml.compare(i, 4, "<!--") == 0) {
      i = xml.find("-->", i);
      if (i == std::string::npos) return "";
      continue;
    }
    if (xml.compare(i, 2, "<?") == 0 || xml.compare(i, 2, "<!") == 0) {
      ++i;
      continue;
    }
    std::size_t end = i + 1;
    while (end < xml.size() &&
           (std::isalnum(static_cast<unsigned char>(xml[end])) || xml[end] == '_' || xml[end] == ':'))
      ++end;
    return xml.substr(i + 1, end - i - 1);
  }
  return "";
}

Result<std::string> checkProfile(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) return Error{"--dds-profile " + path + ": no such file"};
  std::ifstream in(path);
  if (!in) return Error{"--dds-profile " + path + ": cannot be read"};
  std::stringstream text;
  text << in.rdbuf();
  const std::string root = rootElement(text.str());
  const bool cyclone_file = root == "CycloneDDS" || root == "cyclonedds" || root == "Domain";
  const bool fastdds_file = root == "profiles" || root == "dds";
  if (!cyclone_file && !fastdds_file)
    return Error{"--dds-profile " + path + ": not a DDS XML profile (root element <" + root + ">)"};
  if (builtOnCyclone() && !cyclone_file)
    return Error{"--dds-profile " + path + ": a Fast DDS profile (<" + root +
                 ">), but this pursuit is built on " + ddsVendor() + ": use a file of config/cyclonedds/"};
  if (!builtOnCyclone() && !fastdds_file)
    return Error{"--dds-profile " + path + ": a Cyclone DDS configuration (<" + root +
                 ">), but this pursuit is built on " + ddsVendor() + ": use a file of config/fastdds/"};
  return std::filesystem::absolute(path, ec).lexically_normal().string();
}

// The interface named `wanted`, or the one holding the IPv4 address `wanted`: its name and address.
Result<std::pair<std::string, std::string>> findInterface(const std::string& wanted) {
  ifaddrs* list = nullptr;
  if (getifaddrs(&list) != 0)
    return Error{"--interface " + wanted + ": cannot list this machine's interfaces"};
  std::optional<std::pair<std::string, std::string>> match;
  bool down = false;
  std::string have;
  for (ifaddrs* i = list; i; i = i->ifa_next) {
    if (!i->ifa_addr || i->ifa_addr->sa_family != AF_INET) continue;
    char text[INET_ADDRSTRLEN] = {};
    inet_ntop(AF_INET, &reinterpret_cast<sockaddr_in*>(i->ifa_addr)->sin_addr, text, sizeof text);
    have += std::string(have.empty() ? "" : ", ") + i->ifa_name + " " + text;
    if (match || (wanted != i->ifa_name && wanted != text)) continue;
    if (!(i->ifa_flags & IFF_UP)) {
      down = true;
      continue;
    }
    match = std::make_pair(std::string(i->ifa_name), std::string(text));
  }
  freeifaddrs(list);
  if (match) return *match;
  if (down) return Error{"--interface " + wanted + ": the interface is down"};
  return Error{"--interface " + wanted +
               ": no interface of that name or IPv4 address on this machine (it has: " +
               (have.empty() ? std::string("none") : have) + ")"};
}

}  // namespace

std::vector<std::string> NetworkOptions::arguments() const {
  std::vector<std::string> args;
  if (!profile.empty()) args.insert(args.end(), {"--dds-profile", profile});
  if (!peers.empty()) {
    std::string list;
    for (const auto& p : peers) list += (list.empty() ? "" : ",") + p;
    args.insert(args.end(), {"--peers", list});
  }
  if (!interface_name.empty()) args.insert(args.end(), {"--interface", interface_name});
  if (!discovery_server.empty()) args.insert(args.end(), {"--discovery-server", discovery_server});
  return args;
}

Result<NetworkConfig> resolveNetwork(const NetworkOptions& options) {
  NetworkConfig config;
  if (!options.profile.empty()) {
    auto path = checkProfile(options.profile);
    if (!path) return path.error();
    config.profile = path.value();
  }
  for (const std::string& peer : options.peers) {
    auto address = resolveHost(peer, "--peers");
    if (!address) return address.error();
    config.peer_addresses.push_back(address.value());
  }
  if (!options.interface_name.empty()) {
    auto found = findInterface(options.interface_name);
    if (!found) return found.error();
    config.interface_name = found.value().first;
    config.interface_address = found.value().second;
  }
  if (!options.discovery_server.empty()) {
    const std::string& spec = options.discovery_server;
    if (builtOnCyclone())
      return Error{"--discovery-server " + spec +
                   ": Cyclone DDS has no discovery server (a Fast DDS feature); this "
                   "pursuit is built on " +
                   ddsVendor() + ": use --peers HOST,HOST for unicast discovery"};
    if (!options.peers.empty())
      return Error{
          "--discovery-server and --peers exclude each other: a discovery-server client finds its peers "
          "through the server"};
    const auto colon = spec.rfind(':');
    if (colon == std::string::npos || colon == 0 || colon + 1 == spec.size())
      return Error{"--discovery-server " + spec + ": expected HOST:PORT (e.g. 10.0.0.1:11811)"};
    const std::string port = spec.substr(colon + 1);
    if (port.find_first_not_of("0123456789") != std::string::npos || port.size() > 5 ||
        std::stoul(port) == 0 || std::stoul(port) > 65535)
      return Error{"--discovery-server " + spec + ": port '" + port + "' is not in 1..65535"};
    auto address = resolveHost(spec.substr(0, colon), "--discovery-server");
    if (!address) return address.error();
    config.server_address = address.value();
    config.server_port = static_cast<std::uint16_t>(std::stoul(port));
  }
  return config;
}

}  // namespace pursuit::dds
