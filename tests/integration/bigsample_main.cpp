// pursuit_bigsample: the largest world state the IDL allows (4096 agents, 4096 captured, 4096 refused) over
// real DDS, so that the vendors' limits (message size, fragmentation, history) are tried with it. --write
// publishes it (reliable, transient-local: a reader that comes later still gets it) and stays for S
// seconds; --read waits at most S seconds for it, checks every member against the pattern the writer
// uses, prints one line and exits 0, or exits 1 naming what was wrong or missing.
// usage: pursuit_bigsample --domain D (--write | --read) --seconds S
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <string>
#include <thread>

#include "pursuit/dds/dds_bus.hpp"
#include "pursuit/dds/validate.hpp"

namespace proto = pursuit::protocol;
namespace d = pursuit::dds;

namespace {

constexpr std::uint32_t kAgents = proto::bounds::kAgentIds;

proto::WorldStateMsg biggest() {
  proto::WorldStateMsg m;
  m.episode = 3;
  m.tick = 77;
  m.run_id = 0xb16b16;
  for (std::uint32_t i = 0; i < kAgents; ++i) {
    const auto group = static_cast<std::int32_t>(i % 7 == 0 ? -1 : i % 97);
    m.agents.push_back({i, static_cast<std::uint8_t>(i % 2), static_cast<std::int16_t>(i % 1024),
                        static_cast<std::int16_t>(i / 4), group});
    m.captured.push_back(i * 3);
    m.refused.push_back(i * 5);
  }
  m.omega = 0.5;
  return m;
}

bool sameAsWritten(const proto::WorldStateMsg& got) {
  const proto::WorldStateMsg want = biggest();
  if (got.agents.size() != want.agents.size()) return false;
  for (std::size_t i = 0; i < want.agents.size(); ++i) {
    const auto &a = got.agents[i], &b = want.agents[i];
    if (a.agent_id != b.agent_id || a.role != b.role || a.x != b.x || a.y != b.y || a.group != b.group)
      return false;
  }
  return got.captured == want.captured && got.refused == want.refused && got.run_id == want.run_id &&
         got.tick == want.tick && got.omega == want.omega;
}

int read(d::Bus& bus, int seconds) {
  const auto deadline = d::Clock::now() + std::chrono::seconds(seconds);
  while (auto got = bus.receive(deadline)) {
    const auto* state = std::get_if<proto::WorldStateMsg>(&*got->message);
    if (!state) continue;
    if (pursuit::Status valid = d::wellFormed(got->message); !valid) {
      std::cerr << "pursuit_bigsample: a malformed state: " << valid.error().message << "\n";
      return 1;
    }
    if (!sameAsWritten(*state)) {
      std::cerr << "pursuit_bigsample: a state of " << state->agents.size()
                << " agents, not the one written\n";
      return 1;
    }
    std::cout << "state agents " << state->agents.size() << " captured " << state->captured.size()
              << " refused " << state->refused.size() << " as written\n";
    return 0;
  }
  std::cerr << "pursuit_bigsample: no world state within " << seconds << " s\n";
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  int domain = -1, seconds = 0;
  std::string mode;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--write" || arg == "--read")
      mode = arg.substr(2);
    else if (arg == "--domain" && i + 1 < argc)
      domain = std::atoi(argv[++i]);
    else if (arg == "--seconds" && i + 1 < argc)
      seconds = std::atoi(argv[++i]);
    else {
      std::cerr << "pursuit_bigsample: unknown argument '" << arg << "'\n";
      return 2;
    }
  }
  if (domain < 0 || seconds <= 0 || mode.empty()) {
    std::cerr << "usage: pursuit_bigsample --domain D (--write | --read) --seconds S\n";
    return 2;
  }
  d::DdsOptions options;
  options.domain = domain;
  options.name = "pursuit bigsample " + mode;
  options.topics.add(proto::Topic::kState);
  auto bus = d::makeDdsBus(options);
  if (!bus) {
    std::cerr << "pursuit_bigsample: " << bus.error().message << "\n";
    return 1;
  }
  if (mode == "read") return read(*bus.value(), seconds);
  const proto::WorldStateMsg state = biggest();
  if (pursuit::Status sent = bus.value()->publish(state); !sent) {
    std::cerr << "pursuit_bigsample: " << sent.error().message << "\n";
    return 1;
  }
  std::cout << "pursuit_bigsample: wrote a state of " << state.agents.size() << " agents on domain " << domain
            << std::endl;
  std::this_thread::sleep_for(std::chrono::seconds(seconds));  // a writer's lifetime, not a test's wait
  return 0;
}
