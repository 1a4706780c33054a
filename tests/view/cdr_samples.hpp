// Samples of every IDL type with every member set to something other than its default, and with lengths
// that make the CDR pad (odd string lengths, empty and non-empty sequences before 8-byte members): for the
// codec's tests (cdr_test.cpp) and the comparison with the vendor's type support (cdr_vendor_test.cpp).
#pragma once

#include <string>
#include <vector>

#include "pursuit/protocol/messages.hpp"

namespace pursuit::view::testing {

// Bytes as lower-case hex, two digits each: what a failed comparison prints.
inline std::string hex(const std::string& bytes) {
  static const char* digits = "0123456789abcdef";
  std::string out;
  for (unsigned char c : bytes) {
    out += digits[c >> 4];
    out += digits[c & 15];
  }
  return out;
}

inline std::vector<protocol::Message> cdrSamples() {
  using namespace protocol;  // NOLINT(google-build-using-namespace)
  GridMapMsg map{3,
                 2,
                 {0, 1, 0, 0, 0, 1},
                 "paper",
                 0x1122334455667788u,
                 42,
                 "yamam",
                 "qlearning",
                 0x0102030405060708u,
                 "grid: 3x2\nseed: 42\n",
                 {}};
  WorldStateMsg state{7,
                      123,
                      4,
                      0xdeadbeefcafef00du,
                      {{1, 0, 2, -3, 9}, {9, 1, 0, 1, -1}},
                      77,
                      Phase::kEpisodeOver,
                      {9},
                      {1, 2, 3},
                      120,
                      0.625};
  WorldStateMsg empty_state;  // empty sequences before the 8-byte members
  empty_state.run_id = 5;
  empty_state.omega = -1.5;
  MoveIntentMsg intent{3, 7, 123, 2, 9, 1, 0.375, -0.25, 11};
  SkillAdvertMsg advert{
      4, 1,       3,       5,        6, 0.8, {{9, 2.5}, {10, 3.25}}, {{9, {1, 3}, 0.5}, {10, {}, 0.125}},
      0, 0x1111u, 0x2222u, {1, 2, 3}};
  RoleProposalMsg proposal{4, 2, 3, 0xaaaau, 0xbbbbu, 9, {1, 3, 5}};
  RoleProposalMsg no_group{4, 2, 6, 1, 2, -1, {}};
  RoleCommitMsg commit{4, 2, 3, 0xccccu, 0xddddu, {1, 2, 3, 4}, 1.75, 12};
  AgentStatusMsg status{3,     0,  7,     123, 4, 1, "fastdds", 5, 0x123456789u, AgentStage::kJoined,
                        0x77u, 42, {1, 2}};
  AgentStatusMsg claiming{kClaimKey, 1, 0, 0, 0, 0, "cyclonedds", 0, 9, AgentStage::kClaiming, 1, 0, {}};
  // Maps past the 65536 cells that travel plain: only cells_packed is filled (map_cells.hpp), at the
  // smallest such size, with a last byte only partly used (1023x1025), and at the bound.
  std::vector<Message> out{map,      state,    empty_state, intent, advert,
                           proposal, no_group, commit,      status, claiming};
  for (auto [w, h] : {std::pair{257, 256}, {1023, 1025}, {1024, 1024}}) {
    GridMapMsg big = map;
    big.width = static_cast<std::uint16_t>(w);
    big.height = static_cast<std::uint16_t>(h);
    big.cells.assign(static_cast<std::size_t>(w) * h, 0);
    for (std::size_t i = 0; i < big.cells.size(); ++i) big.cells[i] = (i * 2654435761u >> 9) % 5 == 0;
    big.cells.back() = 1;
    out.push_back(big);
  }
  return out;
}

}  // namespace pursuit::view::testing
