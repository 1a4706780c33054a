// The explorer's report (agreement_explorer_model.hpp): the counters of the states reached, and for the
// first violation its property, the path of events that leads to it and a summary of the agents' states.
// Test code; one thread.
#include <cstdio>
#include <sstream>

#include "agreement_explorer_model.hpp"

namespace pursuit::coordinator::testing::explorer {

std::string idList(const std::vector<std::uint32_t>& ids) {
  std::string s = "{";
  for (std::size_t i = 0; i < ids.size(); ++i) {
    if (i) s += ',';
    s += std::to_string(ids[i]);
  }
  return s + "}";
}

std::string shortDigest(std::uint64_t d) {
  char buffer[8];
  std::snprintf(buffer, sizeof buffer, "%04x", static_cast<unsigned>(d & 0xFFFF));
  return buffer;
}

std::string coalitionText(const Coalition& c) {
  std::string s;
  for (const Group& g : c.groups) {
    if (!s.empty()) s += ' ';
    s += std::to_string(g.evader) + ":" + idList(g.pursuers);
  }
  return s.empty() ? "(no group)" : s;
}

std::string describe(const Message& message) {
  if (const auto* a = std::get_if<SkillAdvertMsg>(&message)) {
    std::string s = "advert r" + std::to_string(a->round) + " of " + std::to_string(a->agent_id);
    if (a->vote_round >= 0)
      s += " (vote r" + std::to_string(a->vote_round) + " view " + idList(a->vote_view) + " coalition#" +
           shortDigest(a->vote_coalition_digest) + ")";
    return s;
  }
  if (const auto* p = std::get_if<RoleProposalMsg>(&message))
    return "proposal r" + std::to_string(p->round) + " of " + std::to_string(p->agent_id) + " (view#" +
           shortDigest(p->view_digest) + " coalition#" + shortDigest(p->coalition_digest) + ")";
  const auto& c = std::get<RoleCommitMsg>(message);
  return "commit r" + std::to_string(c.round) + " of " + std::to_string(c.agent_id) + " (view " +
         idList(c.view) + " coalition#" + shortDigest(c.coalition_digest) + ")";
}

void Explorer::count(const World& w) {
  report_.states_with_crash += w.crashed >= 0;
  report_.states_with_suspicion += w.suspicion > 0;
  report_.states_with_loss += w.loss_used;
  report_.states_with_duplicate += w.duplicate_used;
  for (int i = 0; i < n_; ++i) report_.highest_round = std::max(report_.highest_round, local(w, i).round);
}

bool Explorer::violation(const std::string& property, const std::string& detail, const World& w,
                         bool terminal) {
  ++report_.violations;
  ++report_.violations_by_property[property];
  if (report_.first_violation.empty()) {
    std::ostringstream s;
    s << instance_.name << ": " << property << ": " << detail << "\nevents:\n";
    // The path: the event each frame took; the last one is the event being applied (not for a terminal
    // state).
    const std::size_t frames = stack_.size();
    for (std::size_t f = 0; f < frames; ++f) {
      if (terminal && f + 1 == frames) break;
      s << "  " << label(stack_[f].world, stack_[f].events[stack_[f].next - 1]) << "\n";
    }
    s << "state:\n" << summary(w);
    report_.first_violation = s.str();
  }
  if (options_.stop_at_first_violation) stop_ = true;
  return false;
}

std::string Explorer::label(const World& w, const Event& e) const {
  const std::string at = std::to_string(ids_[e.agent]);
  const auto delivery = [&] {
    return "to " + std::to_string(ids_[w.flights[e.flight].to]) + ": " +
           describe(w.flights[e.flight].message->message);
  };
  switch (e.kind) {
    case Event::kStart:
      return "start " + at;
    case Event::kDeliver:
      return "deliver " + delivery();
    case Event::kDeliverTwice:
      return "deliver (and keep a duplicate) " + delivery();
    case Event::kLose:
      return "lose " + delivery();
    case Event::kCrash:
      return "crash of " + at;
    case Event::kLeaseRunsOut:
      return "lease of " + std::to_string(ids_[w.crashed]) + " runs out at " + at;
    case Event::kSuspect:
      return at + " suspects " + std::to_string(ids_[e.peer]) + " (lease lost, falsely)";
    case Event::kHeardAgain:
      return at + " hears " + std::to_string(ids_[w.suspected]) + " again";
    case Event::kTimer:
      return "timer of " + at + " in round " + std::to_string(local(w, e.agent).round) +
             (quiescent(w) ? " (nothing in flight)" : " (early)");
  }
  return "?";
}

std::string Explorer::summary(const World& w) const {
  std::ostringstream s;
  for (int i = 0; i < n_; ++i) {
    const Local& l = local(w, i);
    s << "  agent " << ids_[i] << (live(w, i) ? "" : " (crashed)") << ": " << phaseName(l.phase) << " round "
      << l.round << ", live";
    for (int j = 0; j < n_; ++j)
      if (l.live & bit(j)) s << " " << ids_[j];
    if (l.decision)
      s << ", decided r" << l.decision->round << " view " << idList(l.decision->view) << " coalition "
        << coalitionText(l.decision->coalition) << " #" << shortDigest(l.decision->coalition_digest);
    s << "\n";
  }
  s << "  in flight: " << w.flights.size() << ", r_f " << (w.failed ? std::to_string(w.failure_round) : "-")
    << "\n";
  return s.str();
}

}  // namespace pursuit::coordinator::testing::explorer
