// The handlers of the agreement (agreement.hpp): what arrives is checked and recorded, a few counters are
// updated, then run() applies the rules (agreement.cpp; commits: agreement_commits.cpp). One thread: the one
// that drives the Agreement.
#include <algorithm>

#include "agreement_detail.hpp"
#include "pursuit/coordinator/agreement.hpp"
#include "pursuit/core/ids.hpp"

namespace pursuit::coordinator {
namespace {

constexpr std::size_t kMaxEarly = 4096;  // messages of a later epoch kept before start() reaches it

}  // namespace

using detail::mutated;
using detail::Mutation;
using detail::who;

AgreementOutput Agreement::onAdvert(const SkillAdvertMsg& m, std::uint64_t now) {
  return onAdvert(std::make_shared<const SkillAdvertMsg>(m), now);
}

AgreementOutput Agreement::onAdvert(std::shared_ptr<const SkillAdvertMsg> shared, std::uint64_t now) {
  AgreementOutput out;
  const SkillAdvertMsg& m = *shared;
  if (phase_ == AgreementPhase::kIdle || m.epoch > inputs_.epoch) {
    if (early_adverts_.size() < kMaxEarly) early_adverts_.push_back(std::move(shared));
    return out;
  }
  if (m.epoch < inputs_.epoch) {
    out.rejected.push_back("advert from " + who(m.agent_id) + " refused: stale epoch " +
                           std::to_string(m.epoch));
    return out;
  }
  // A pure function of the advert and the epoch's inputs: in process, judged once for all its readers.
  const Status* known = options_.shared ? options_.shared->verdict(shared, inputs_digest_) : nullptr;
  Status judged;
  if (!known) {
    judged = invalidAdvert(m);
    if (options_.shared) options_.shared->keepVerdict(shared, inputs_digest_, judged);
  }
  if (const Status& valid = known ? *known : judged; !valid) {
    out.rejected.push_back("advert from " + who(m.agent_id) + " refused: " + valid.error().message);
    return out;
  }
  if (m.agent_id == self_) return out;
  const std::uint64_t skills = skillsDigest(m);
  if (auto [known, fresh] = skills_of_.emplace(m.agent_id, skills); !fresh && known->second != skills) {
    out.rejected.push_back("advert from " + who(m.agent_id) +
                           " refused: it changed its skills within epoch " + std::to_string(m.epoch));
    return out;
  }
  if (!rounds_[m.round].adverts.emplace(m.agent_id, shared).second) return out;  // a duplicate
  if (phase_ != AgreementPhase::kDecided) ++delivered_;
  if (phase_ == AgreementPhase::kAdvertised && m.round == round_ && live_.count(m.agent_id))
    --awaited_adverts_;
  commits_dirty_ = commits_dirty_ || !commits_.empty();
  run(now, out);
  return out;
}

AgreementOutput Agreement::onProposal(const RoleProposalMsg& m, std::uint64_t now) {
  return onProposal(std::make_shared<const RoleProposalMsg>(m), now);
}

AgreementOutput Agreement::onProposal(std::shared_ptr<const RoleProposalMsg> shared, std::uint64_t now) {
  AgreementOutput out;
  const RoleProposalMsg& m = *shared;
  if (phase_ == AgreementPhase::kIdle || m.epoch > inputs_.epoch) {
    if (early_proposals_.size() < kMaxEarly) early_proposals_.push_back(std::move(shared));
    return out;
  }
  if (m.epoch < inputs_.epoch || m.agent_id == self_) return out;
  if (!knownPursuer(m.agent_id) && !mutated(Mutation::kUnknownProposer)) {
    out.rejected.push_back("proposal from " + who(m.agent_id) + " refused: unknown pursuer");
    return out;
  }
  auto [known, fresh] = rounds_[m.round].proposals.emplace(m.agent_id, shared);
  if (!fresh) {
    if (known->second->view_digest != m.view_digest || known->second->coalition_digest != m.coalition_digest)
      out.rejected.push_back("proposal from " + who(m.agent_id) +
                             " refused: a second, different one in round " + std::to_string(m.round));
    return out;
  }
  if (phase_ != AgreementPhase::kDecided) ++delivered_;
  if (phase_ == AgreementPhase::kProposed && m.round == round_ &&
      contains(proposed_->round_view, m.agent_id)) {
    --awaited_proposals_;
    mismatch_ = mismatch_ || !sameProposal(m);
  }
  run(now, out);
  return out;
}

AgreementOutput Agreement::onCommit(const RoleCommitMsg& m, std::uint64_t now) {
  AgreementOutput out;
  if (phase_ == AgreementPhase::kIdle || m.epoch > inputs_.epoch) {
    if (early_commits_.size() < kMaxEarly) early_commits_.push_back(m);
    return out;
  }
  if (m.epoch < inputs_.epoch || m.agent_id == self_) return out;
  // O(1) for what a decided pursuer reads most: a commit of a decision already heard (its first commit was
  // checked and kept), nothing to catch up on.
  if (commits_.count(CommitKey{m.round, m.view_digest, m.coalition_digest})) return out;
  // The sender need not be in the view: an agent the others had lost adopts their coalition and idles.
  if (!knownPursuer(m.agent_id) || m.view.empty() || !isSortedSet(m.view) ||
      !std::all_of(m.view.begin(), m.view.end(), [&](std::uint32_t id) { return knownPursuer(id); })) {
    out.rejected.push_back("commit from " + who(m.agent_id) +
                           " refused: its view is not a set of known pursuers");
    return out;
  }
  // Nothing to catch up on when it is a decision already known, or the decision held.
  if (!commits_.emplace(CommitKey{m.round, m.view_digest, m.coalition_digest}, m).second) return out;
  if (decision_ && decision_->coalition_digest == m.coalition_digest && decision_->view == m.view) return out;
  commits_dirty_ = true;
  run(now, out);
  return out;
}

AgreementOutput Agreement::onPeerLost(std::uint32_t id, std::uint64_t now) {
  AgreementOutput out;
  if (id == self_ || !live_.erase(id)) return out;
  switch (phase_) {
    case AgreementPhase::kIdle:
      return out;
    case AgreementPhase::kAdvertised:
      countAwaitedAdverts();
      break;
    case AgreementPhase::kProposed:  // R6
      view_lost_ = view_lost_ || (contains(proposed_->round_view, id) && !mutated(Mutation::kR6Proposed));
      break;
    case AgreementPhase::kDecided:  // R6
      view_lost_ = view_lost_ || (contains(decision_->view, id) && !mutated(Mutation::kR6));
      break;
  }
  run(now, out);
  return out;
}

AgreementOutput Agreement::onPeerAlive(std::uint32_t id, std::uint64_t now) {
  AgreementOutput out;
  if (!knownPursuer(id) || !live_.insert(id).second || phase_ == AgreementPhase::kIdle) return out;
  if (phase_ == AgreementPhase::kAdvertised) countAwaitedAdverts();
  commits_dirty_ = !commits_.empty();
  run(now, out);
  return out;
}

AgreementOutput Agreement::onTimer(std::uint64_t now) {
  AgreementOutput out;
  const bool waiting = phase_ == AgreementPhase::kAdvertised || phase_ == AgreementPhase::kProposed;
  if (!waiting || now < deadline_ || mutated(Mutation::kR5)) return out;
  enterRound(round_ + 1, now, out);  // R5
  run(now, out);
  return out;
}

}  // namespace pursuit::coordinator
