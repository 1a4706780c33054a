// The DDS bus of the vendor chosen at build time (PURSUIT_DDS): one participant on `domain`, the topics,
// types and QoS of DESIGN §7. The same header for every vendor; the implementation is in dds/<vendor>/.
#pragma once

#include <memory>
#include <string>

#include "pursuit/core/result.hpp"
#include "pursuit/dds/bus.hpp"
#include "pursuit/dds/network.hpp"
#include "pursuit/dds/security.hpp"

namespace pursuit::dds {

struct DdsOptions {
  int domain = 0;
  std::string name;  // the participant's name, as external tools show it ("pursuit world", "pursuit agent 3")
  TopicSet topics;   // what this endpoint reads
  NetworkConfig network;   // resolveNetwork() of the command's options
  SecurityFiles security;  // resolveSecurity() of `--secure DIR`; empty: no DDS Security
  // What this endpoint writes: a writer per topic here and none elsewhere (under DDS Security a writer
  // the permissions do not grant is refused). Default: every topic.
  TopicSet writes{(1u << protocol::kTopicCount) - 1};
  // publish() refuses samples that break the IDL's bounds or enums (wellFormed). Off only in the tests'
  // hostile participant, which must be able to write what any stranger's type support can.
  bool check_writes = true;
};

// The participant with its readers and writers, or an error that names what the vendor refused.
Result<std::unique_ptr<Bus>> makeDdsBus(const DdsOptions& options);
// "fastdds 2.9.1" or "cyclonedds 0.10.2".
std::string ddsVendor();

}  // namespace pursuit::dds
