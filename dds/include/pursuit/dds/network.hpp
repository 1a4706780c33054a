// How a process reaches its peers (README "Run across machines"): the options every DDS command takes
// (`--dds-profile`, `--peers`, `--interface`, `--discovery-server`), checked before DDS starts and turned
// into the built vendor's configuration inside dds/, so that no user needs to know CYCLONEDDS_URI or
// FASTRTPS_DEFAULT_PROFILES_FILE (both still apply, beneath these options). Pure functions; any thread.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "pursuit/core/result.hpp"

namespace pursuit::dds {

// As given on the command line.
struct NetworkOptions {
  std::string profile;             // an XML file of the built vendor (config/<vendor>/*.xml)
  std::vector<std::string> peers;  // host names or IPv4 addresses: unicast discovery, no multicast
  std::string interface_name;      // an interface name or one of its IPv4 addresses
  std::string discovery_server;    // HOST:PORT of a Fast DDS discovery server (server id 0)

  bool empty() const {
    return profile.empty() && peers.empty() && interface_name.empty() && discovery_server.empty();
  }
  // The same options as command-line arguments, for a child process (`launch`).
  std::vector<std::string> arguments() const;
};

// What the vendor configuration is made of, every name resolved.
struct NetworkConfig {
  std::string profile;                      // absolute path, or empty
  std::vector<std::string> peer_addresses;  // dotted IPv4
  std::string interface_name;               // empty: the vendor's choice
  std::string interface_address;            // its IPv4 address
  std::string server_address;               // dotted IPv4, or empty
  std::uint16_t server_port = 0;
};

// Checks and resolves the options for the vendor this program is built on. Errors name the option and
// the bad value: an unreadable profile or one of the other vendor, a host that does not resolve, an
// interface this machine lacks, a port out of range, and what the vendor cannot do (a discovery server
// on Cyclone DDS).
Result<NetworkConfig> resolveNetwork(const NetworkOptions& options);

// The highest number of processes one address may hold under unicast discovery (`--peers`): the
// participant ports probed per peer (Cyclone MaxAutoParticipantIndex + 1, Fast DDS maxInitialPeersRange).
inline constexpr int kParticipantsPerAddress = 128;

}  // namespace pursuit::dds
