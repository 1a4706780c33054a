// The IDL's CDR (cdr.hpp). One description of each type's members in IDL order (fields() below), walked by
// a writer to encode and by a reader to decode, so that the two cannot disagree on the layout.
#include "pursuit/view/cdr.hpp"

#include <algorithm>
#include <bit>
#include <cstring>
#include <optional>
#include <type_traits>
#include <variant>

#include "pursuit/protocol/map_cells.hpp"

namespace pursuit::view {

namespace {
using namespace protocol;  // NOLINT(google-build-using-namespace): the messages this codec carries

static_assert(std::endian::native == std::endian::little,
              "the codec copies little-endian values as they are");

constexpr char kHeader[4] = {0x00, 0x01, 0x00, 0x00};  // CDR_LE, no options
constexpr std::size_t kHeaderSize = sizeof kHeader;

// Appends the CDR of each member to `out`, aligned from the end of the header.
class Writer {
 public:
  explicit Writer(std::string& out) : out_(out) { out_.append(kHeader, kHeaderSize); }

  template <typename T>
  void value(const T& v) {
    static_assert(std::is_arithmetic_v<T>);
    align(sizeof(T));
    out_.append(reinterpret_cast<const char*>(&v), sizeof(T));
  }
  template <typename E>
  void enumeration(const E& e) {
    value(static_cast<std::uint8_t>(e));
  }
  void text(const char*, const std::string& s, std::size_t) {
    value(static_cast<std::uint32_t>(s.size() + 1));
    out_.append(s);
    out_.push_back('\0');
  }
  // A sequence of arithmetic elements: the count, then the elements as they lie in memory.
  template <typename T>
  void values(const char*, const std::vector<T>& v, std::size_t) {
    value(static_cast<std::uint32_t>(v.size()));
    if (v.empty()) return;
    align(sizeof(T));
    out_.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
  }
  void bytes(const char*, const std::string& v, std::size_t) {  // sequence<uint8> held as a string
    value(static_cast<std::uint32_t>(v.size()));
    out_.append(v);
  }
  template <typename T, typename Each>
  void sequence(const char*, const std::vector<T>& v, std::size_t, Each each) {
    value(static_cast<std::uint32_t>(v.size()));
    for (const T& element : v) each(element);
  }

 private:
  void align(std::size_t n) {
    const std::size_t offset = out_.size() - kHeaderSize;
    out_.append((n - offset % n) % n, '\0');
  }
  std::string& out_;
};

// Reads the members back; the first problem stops it and is kept in error_ (the later reads do nothing).
class Reader {
 public:
  Reader(std::string_view in, std::string_view type) : in_(in), type_(type) {}

  const std::optional<std::string>& error() const { return error_; }
  std::size_t left() const { return in_.size() - at_; }

  template <typename T>
  void value(T& v) {
    static_assert(std::is_arithmetic_v<T>);
    if (!align(sizeof(T)) || !need(sizeof(T))) return;
    std::memcpy(&v, in_.data() + at_, sizeof(T));
    at_ += sizeof(T);
  }
  template <typename E>
  void enumeration(E& e) {
    std::uint8_t raw = 0;
    value(raw);
    e = static_cast<E>(raw);
  }
  void text(const char* field, std::string& s, std::size_t bound) {
    std::uint32_t length = 0;  // with the NUL
    value(length);
    if (error_) return;
    if (length == 0 || length - 1 > bound)
      return fail(std::string(field) + " has a length of " + std::to_string(length) + " with its NUL, past " +
                  "the bound of " + std::to_string(bound));
    if (!need(length)) return;
    if (in_[at_ + length - 1] != '\0') return fail(std::string(field) + " does not end with a NUL");
    s.assign(in_.data() + at_, length - 1);
    at_ += length;
  }
  template <typename T>
  void values(const char* field, std::vector<T>& v, std::size_t bound) {
    const std::uint32_t count = countOf(field, bound);
    if (error_ || count == 0) return;
    if (!align(sizeof(T)) || !need(std::size_t{count} * sizeof(T))) return;
    v.resize(count);
    std::memcpy(v.data(), in_.data() + at_, std::size_t{count} * sizeof(T));
    at_ += std::size_t{count} * sizeof(T);
  }
  void bytes(const char* field, std::string& v, std::size_t bound) {
    const std::uint32_t count = countOf(field, bound);
    if (error_ || !need(count)) return;
    v.assign(in_.data() + at_, count);
    at_ += count;
  }
  template <typename T, typename Each>
  void sequence(const char* field, std::vector<T>& v, std::size_t bound, Each each) {
    const std::uint32_t count = countOf(field, bound);
    if (error_) return;
    v.reserve(std::min<std::size_t>(count, left()));  // an element takes a byte at least
    for (std::uint32_t i = 0; i < count && !error_; ++i) each(v.emplace_back());
  }

 private:
  std::uint32_t countOf(const char* field, std::size_t bound) {
    std::uint32_t count = 0;
    value(count);
    if (!error_ && count > bound)
      fail(std::string(field) + " has " + std::to_string(count) + " elements, past its bound of " +
           std::to_string(bound));
    return error_ ? 0 : count;
  }
  bool align(std::size_t n) {
    const std::size_t pad = (n - at_ % n) % n;
    if (!need(pad)) return false;
    at_ += pad;
    return true;
  }
  bool need(std::size_t n) {
    if (error_) return false;
    if (left() >= n) return true;
    fail("too short: " + std::to_string(n) + " bytes wanted at byte " + std::to_string(at_ + kHeaderSize) +
         " of " + std::to_string(in_.size() + kHeaderSize));
    return false;
  }
  void fail(std::string why) {
    if (!error_) error_ = std::string(type_) + ": " + std::move(why);
  }

  std::string_view in_;  // after the header
  std::string_view type_;
  std::size_t at_ = 0;
  std::optional<std::string> error_;
};

// The members of each type in the order of idl/pursuit.idl. `M` is the message, const for the writer.
// The map's cells travel in their wire form (map_cells.hpp): packed when written, unpacked when read (a
// form that breaks the rule leaves its reason in cells_fault, which decodeAs returns as the error).
template <typename Io, typename M>
void fields(Io& io, M& m) requires std::is_same_v<std::remove_const_t<M>, GridMapMsg> {
  WireCells wire;
  if constexpr (std::is_const_v<M>) wire = cellsToWire(m.cells);
  io.value(m.width);
  io.value(m.height);
  io.values("GridMap.cells", wire.cells, bounds::kCells);
  io.text("GridMap.scenario", m.scenario, bounds::kScenarioName);
  io.value(m.run_id);
  io.value(m.seed);
  io.text("GridMap.coalition", m.coalition, bounds::kConfigName);
  io.text("GridMap.planner", m.planner, bounds::kConfigName);
  io.value(m.scenario_digest);
  io.bytes("GridMap.scenario_text", m.scenario_text, bounds::kScenarioText);
  io.values("GridMap.cells_packed", wire.cells_packed, bounds::kCellsPacked);
  if constexpr (!std::is_const_v<M>) {
    auto cells = cellsFromWire(m.width, m.height, wire.cells, wire.cells_packed);
    m.cells = std::move(cells.cells);
    m.cells_fault = std::move(cells.fault);
  }
}

template <typename Io, typename M>
void fields(Io& io, M& m) requires std::is_same_v<std::remove_const_t<M>, WorldStateMsg> {
  io.value(m.episode);
  io.value(m.tick);
  io.value(m.task_epoch);
  io.value(m.digest);
  io.sequence("WorldState.agents", m.agents, bounds::kAgentIds, [&io](auto& a) {
    io.value(a.agent_id);
    io.value(a.role);
    io.value(a.x);
    io.value(a.y);
    io.value(a.group);
  });
  io.value(m.run_id);
  io.enumeration(m.phase);
  io.values("WorldState.captured", m.captured, bounds::kAgentIds);
  io.values("WorldState.refused", m.refused, bounds::kAgentIds);
  io.value(m.epoch_start_tick);
  io.value(m.omega);
}

template <typename Io, typename M>
void fields(Io& io, M& m) requires std::is_same_v<std::remove_const_t<M>, MoveIntentMsg> {
  io.value(m.agent_id);
  io.value(m.episode);
  io.value(m.tick);
  io.value(m.action);
  io.value(m.group);
  io.value(m.played);
  io.value(m.omega);
  io.value(m.reward);
  io.value(m.refused);
}

template <typename Io, typename M>
void fields(Io& io, M& m) requires std::is_same_v<std::remove_const_t<M>, SkillAdvertMsg> {
  io.value(m.agent_id);
  io.value(m.epoch);
  io.value(m.round);
  io.value(m.tasks_achieved);
  io.value(m.tasks_affected);
  io.value(m.omega);
  io.sequence("SkillAdvert.distances", m.distances, bounds::kDistances, [&io](auto& d) {
    io.value(d.evader);
    io.value(d.distance);
  });
  io.sequence("SkillAdvert.tying", m.tying, bounds::kTyingEntries, [&io](auto& t) {
    io.value(t.evader);
    io.values("TyingEntry.pursuers", t.pursuers, bounds::kMembers);
    io.value(t.value);
  });
  io.value(m.vote_round);
  io.value(m.vote_view_digest);
  io.value(m.vote_coalition_digest);
  io.values("SkillAdvert.vote_view", m.vote_view, bounds::kAgentIds);
}

template <typename Io, typename M>
void fields(Io& io, M& m) requires std::is_same_v<std::remove_const_t<M>, RoleProposalMsg> {
  io.value(m.agent_id);
  io.value(m.epoch);
  io.value(m.round);
  io.value(m.view_digest);
  io.value(m.coalition_digest);
  io.value(m.evader);
  io.values("RoleProposal.members", m.members, bounds::kMembers);
}

template <typename Io, typename M>
void fields(Io& io, M& m) requires std::is_same_v<std::remove_const_t<M>, RoleCommitMsg> {
  io.value(m.agent_id);
  io.value(m.epoch);
  io.value(m.round);
  io.value(m.view_digest);
  io.value(m.coalition_digest);
  io.values("RoleCommit.view", m.view, bounds::kAgentIds);
  io.value(m.tsd);
  io.value(m.deliveries);
}

template <typename Io, typename M>
void fields(Io& io, M& m) requires std::is_same_v<std::remove_const_t<M>, AgentStatusMsg> {
  io.value(m.agent_id);
  io.value(m.role);
  io.value(m.episode);
  io.value(m.tick);
  io.value(m.epoch);
  io.value(m.committed);
  io.text("AgentStatus.vendor", m.vendor, bounds::kVendorName);
  io.value(m.peers);
  io.value(m.nonce);
  io.enumeration(m.stage);
  io.value(m.scenario_digest);
  io.value(m.seed);
  io.values("AgentStatus.heard", m.heard, bounds::kAgentIds);
}

constexpr std::string_view kTypeNames[kTopicCount] = {
    "GridMap", "WorldState", "MoveIntent", "SkillAdvert", "RoleProposal", "RoleCommit", "AgentStatus"};

template <typename M>
Result<Message> decodeAs(std::string_view type, std::string_view bytes) {
  const std::string what = "decoding " + std::string(type);
  if (bytes.size() < kHeaderSize)
    return Error{what + ": too short: " + std::to_string(bytes.size()) + " bytes, no CDR header"};
  if (bytes[0] != 0x00 || bytes[1] != 0x01)
    return Error{what + ": the header is not CDR_LE (00 01), it starts with " +
                 std::to_string(static_cast<unsigned char>(bytes[0])) + " " +
                 std::to_string(static_cast<unsigned char>(bytes[1]))};
  // The options' last two bits: the padding a writer added at the end (XTypes 1.3, 7.4.3.5.3).
  const std::size_t padding = static_cast<unsigned char>(bytes[3]) & 0x3u;
  M m;
  Reader reader(bytes.substr(kHeaderSize), what);
  fields(reader, m);
  if (reader.error()) return Error{*reader.error()};
  if (reader.left() != padding)
    return Error{what + ": " + std::to_string(reader.left()) + " bytes left over after the last member"};
  if constexpr (std::is_same_v<M, GridMapMsg>)
    if (!m.cells_fault.empty()) return Error{what + ": " + m.cells_fault};
  return Message(std::move(m));
}

}  // namespace

std::string encodeCdr(const Message& message) {
  std::string out;
  out.reserve(256);
  Writer writer(out);
  std::visit([&](const auto& m) { fields(writer, m); }, message);
  return out;
}

Result<Message> decodeCdr(Topic topic, std::string_view bytes) {
  const std::string_view type = kTypeNames[static_cast<int>(topic)];
  switch (topic) {
    case Topic::kMap:
      return decodeAs<GridMapMsg>(type, bytes);
    case Topic::kState:
      return decodeAs<WorldStateMsg>(type, bytes);
    case Topic::kIntent:
      return decodeAs<MoveIntentMsg>(type, bytes);
    case Topic::kAdvert:
      return decodeAs<SkillAdvertMsg>(type, bytes);
    case Topic::kProposal:
      return decodeAs<RoleProposalMsg>(type, bytes);
    case Topic::kCommit:
      return decodeAs<RoleCommitMsg>(type, bytes);
    case Topic::kStatus:
      return decodeAs<AgentStatusMsg>(type, bytes);
  }
  return Error{"decoding: topic " + std::to_string(static_cast<int>(topic)) + " is not one of the IDL's"};
}

}  // namespace pursuit::view
