// R8 of the agreement (agreement.cpp lists the rules): the commits heard (onCommit, agreement_handlers.cpp
// stores them) are verified against the adverts of their view and round and adopted when they beat the
// decision held; and the commit this agent sends. Called from step() and the rules, on the thread that
// drives the Agreement.
#include <algorithm>

#include "agreement_detail.hpp"
#include "pursuit/coordinator/agreement.hpp"
#include "pursuit/core/ids.hpp"

namespace pursuit::coordinator {

using detail::mutated;
using detail::Mutation;
using detail::who;

RoleCommitMsg Agreement::commitMessage() const {
  RoleCommitMsg c;
  c.epoch = decision_->epoch;
  c.round = decision_->round;
  c.agent_id = self_;
  c.view_digest = decision_view_digest_;
  c.coalition_digest = decision_->coalition_digest;
  c.view = decision_->view;
  c.tsd = decision_->coalition.tsd;
  c.deliveries = delivered_;
  return c;
}

bool Agreement::viewIsLive(const std::vector<std::uint32_t>& view) const {
  return std::all_of(view.begin(), view.end(), [&](std::uint32_t id) { return live_.count(id) > 0; });
}

// A commit's decision, when every advert of its view and round is here: its view digest and coalition
// digest must be those of the adverts and of their optimum. kWait while adverts are missing.
Agreement::Verdict Agreement::verify(const RoleCommitMsg& m, AgreementDecision& d) {
  auto round = rounds_.find(m.round);
  if (round == rounds_.end()) return Verdict::kWait;
  AdvertRefs view_adverts;
  for (std::uint32_t id : m.view) {
    auto a = round->second.adverts.find(id);
    if (a == round->second.adverts.end()) return Verdict::kWait;
    view_adverts.push_back(a->second.get());
  }
  if (viewDigest(inputs_.epoch, view_adverts) != m.view_digest && !mutated(Mutation::kR8ViewDigest))
    return Verdict::kWrongView;
  d.epoch = m.epoch;
  d.round = m.round;
  d.view = m.view;
  d.coalition = optimumOf(m.view_digest, view_adverts);
  d.coalition_digest = coalitionDigest(d.coalition);
  if (d.coalition_digest != m.coalition_digest) return Verdict::kNotOptimum;
  for (const Group& g : d.coalition.groups)
    if (contains(g.pursuers, self_)) {
      d.evader = g.evader;
      d.members = g.pursuers;
    }
  return Verdict::kValid;
}

// R8: the best commit that can be adopted now (the larger view, then the lower coalition digest), when it
// beats the decision held. Commits are kept (one per decision): one that loses now may be the one to adopt
// after the epoch reopens.
bool Agreement::adoptCommit(AgreementOutput& out) {
  if (!commits_dirty_ || mutated(Mutation::kR8NeverAdopts)) return false;
  commits_dirty_ = false;
  auto beats = [](const AgreementDecision& d, const std::optional<AgreementDecision>& held) {
    return !held || d.view.size() > held->view.size() ||
           (d.view.size() == held->view.size() && d.coalition_digest < held->coalition_digest);
  };
  std::optional<AgreementDecision> best;
  const RoleCommitMsg* best_commit = nullptr;
  for (auto it = commits_.begin(); it != commits_.end();) {
    const RoleCommitMsg& m = it->second;
    const bool held =
        decision_ && decision_->coalition_digest == m.coalition_digest && decision_->view == m.view;
    if (held ||
        (!viewIsLive(m.view) && !mutated(Mutation::kR8))) {  // kept: a member may be suspected falsely
      ++it;
      continue;
    }
    AgreementDecision d;
    const Verdict verdict = verify(m, d);
    if (verdict == Verdict::kWait) {
      ++it;
      continue;
    }
    if (verdict != Verdict::kValid) {
      out.rejected.push_back("commit from " + who(m.agent_id) + " refused: " +
                             (verdict == Verdict::kWrongView
                                  ? "its view digest is not that of its view's adverts"
                                  : "it is not the optimum of its view"));
      it = commits_.erase(it);
      continue;
    }
    if (beats(d, best ? best : decision_)) {
      best = std::move(d);
      best_commit = &m;
    }
    ++it;
  }
  if (!best_commit) return false;
  decision_view_digest_ = best_commit->view_digest;
  vote_ =
      Vote{best_commit->round, best_commit->view, best_commit->view_digest, best_commit->coalition_digest};
  round_ = std::max(round_, best_commit->round);
  decision_ = std::move(best);
  phase_ = AgreementPhase::kDecided;
  proposed_.reset();
  view_lost_ = false;
  out.commit = commitMessage();
  out.decided = true;
  return true;
}

}  // namespace pursuit::coordinator
