// The properties the explorer (agreement_explorer_model.hpp) checks. Test code; one thread.
//
// In every state: validity (each decision is the `exact` optimum of its view computed from the agents'
// TRUE skills), no decided view holds a peer its agent has lost (R6 reopens the epoch), two agents that
// decided in the same round, each in the other's view, hold the same decision (coalition and view, as R3
// compares both digests), no honest message is refused, no handler throws (both checked by run(), model),
// and the round bound of agreement_explorer_model.cpp. In every quiescent state (nothing deliverable in
// flight, no failure under way, everyone started) of a path that lost no message: responsiveness, every
// live agent has decided (the deadline only recovers lost messages: two exchanges are the whole critical
// path). In every terminal state (no event changes anything): termination (every live agent has decided)
// and agreement (they hold the same coalition).
#include "agreement_explorer_model.hpp"
#include "pursuit/core/ids.hpp"

namespace pursuit::coordinator::testing::explorer {

// The `exact` optimum of a view from the agents' true skills
// (tests/coordinator/agreement_schedules_test.cpp).
const std::vector<Group>& Explorer::expected(const std::vector<std::uint32_t>& view) {
  auto it = expected_.find(view);
  if (it != expected_.end()) return it->second;
  CoalitionProblem p;
  p.width = instance_.inputs.width;
  p.height = instance_.inputs.height;
  p.weights = instance_.inputs.weights;
  p.evaders = instance_.inputs.evaders;
  for (std::uint32_t id : view) {
    const int i = static_cast<int>(std::find(ids_.begin(), ids_.end(), id) - ids_.begin());
    const OwnSkills& own = instance_.skills[i];
    p.pursuers.push_back({id, instance_.inputs.pursuers.at(id), own.tasks_achieved, own.tasks_affected});
    for (const auto& t : own.tying) {
      const bool inside = std::includes(view.begin(), view.end(), t.pursuers.begin(), t.pursuers.end());
      const bool listed =
          std::any_of(p.tying.begin(), p.tying.end(), [&](auto& x) { return x.pursuers == t.pursuers; });
      if (inside && !listed) p.tying.push_back(t);
    }
  }
  return expected_.emplace(view, solver_->solve(p).coalition.groups).first->second;
}

// Validity, and a decided view that holds a lost peer (R6): properties of one agent's state.
std::optional<std::string> Explorer::localFault(const Local& l) {
  if (!l.decision) return std::nullopt;
  const auto& d = *l.decision;
  if (d.coalition.groups != expected(d.view))
    return "validity: decided " + coalitionText(d.coalition) + ", not the optimum of its view " +
           idList(d.view);
  for (std::uint32_t member : d.view)
    if (!(l.live & bit(indexOf(member))))
      return "decided view holds a lost peer: its decision's view " + idList(d.view) + " has lost " +
             std::to_string(member);
  return std::nullopt;
}

bool Explorer::checkState(const World& w) {
  bool ok = true;
  for (int i = 0; i < n_; ++i) {
    const Local& l = local(w, i);
    if (l.local_fault && live(w, i)) {
      const std::string& fault = *l.local_fault;
      const std::size_t colon = fault.find(':');
      ok = violation(fault.substr(0, colon), "agent " + std::to_string(ids_[i]) + fault.substr(colon), w);
    }
    const auto& d = l.decision;
    if (!d) continue;
    for (int j = i + 1; j < n_; ++j) {
      const auto& o = local(w, j).decision;
      if (!o || o->round != d->round || !contains(d->view, ids_[j]) || !contains(o->view, ids_[i])) continue;
      // Each received the other's proposal of that round with both its digests (R3), or a commit of it.
      const std::string pair = "agents " + std::to_string(ids_[i]) + " and " + std::to_string(ids_[j]);
      if (o->coalition_digest != d->coalition_digest)
        ok = violation("safety", pair + " decided different coalitions in round " + std::to_string(d->round),
                       w);
      else if (o->view != d->view)
        ok = violation("safety",
                       pair + " decided one coalition from the views " + idList(d->view) + " and " +
                           idList(o->view) + " in round " + std::to_string(d->round),
                       w);
    }
  }
  if (!underWay(w) && highestLiveRound(w) > roundBound(w))
    ok = violation("termination within two rounds",
                   "round " + std::to_string(highestLiveRound(w)) + " reached, the bound is " +
                       (w.failed ? "r_f + 2 = " : "0 without failures: ") + std::to_string(roundBound(w)),
                   w);
  if (quiescent(w) && !w.loss_used)
    for (int i = 0; i < n_; ++i)
      if (live(w, i) && !local(w, i).decision)
        ok = violation("responsiveness",
                       "nothing in flight, no failure under way, agent " + std::to_string(ids_[i]) +
                           " undecided in round " + std::to_string(local(w, i).round),
                       w);
  return ok;
}

void Explorer::checkTerminal(const World& w) {
  ++report_.terminal_states;
  std::optional<AgreementDecision> first;
  bool later = false, views_differ = false;
  for (int i = 0; i < n_; ++i) {
    if (!live(w, i)) continue;
    const auto& d = local(w, i).decision;
    if (!d) {
      violation("termination", "terminal state, agent " + std::to_string(ids_[i]) + " undecided", w, true);
      return;
    }
    later = later || d->round > 0;
    if (!first) {
      first = d;
      continue;
    }
    if (d->coalition_digest != first->coalition_digest) {
      violation("agreement", "terminal state, live agents hold different coalitions", w, true);
      return;
    }
    views_differ = views_differ || d->view != first->view;
  }
  report_.terminal_with_crash += w.crashed >= 0;
  report_.terminal_decided_after_round_zero += later;
  report_.terminal_views_differ += views_differ;
}

}  // namespace pursuit::coordinator::testing::explorer
