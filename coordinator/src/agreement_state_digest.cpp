// Agreement::stateDigest() for model checking (tests/coordinator/agreement_explorer*.cpp): FNV-1a
// (pursuit::Fnv1a) over every field the handlers read, each list length-prefixed; agreement.hpp says what is
// left out and why. No rule reads it; the values are compared only within one exploration, never recorded.
// Called on the thread that drives the Agreement.
#include "pursuit/coordinator/agreement.hpp"
#include "pursuit/core/fnv1a.hpp"

namespace pursuit::coordinator {

// A friend of Agreement: it reads the private state, and changes nothing.
class StateHash {
 public:
  explicit StateHash(const Agreement& agreement) : a_(agreement) {}

  std::uint64_t digest(std::uint64_t forgotten_rounds) {
    epoch();
    rounds(forgotten_rounds);
    progress();
    held();
    return h_.value();
  }

 private:
  // Who this agent is, the epoch's inputs, its own skills, whom it holds live.
  void epoch() {
    const EpochInputs& in = a_.inputs_;
    h_.word(a_.self_).text(a_.options_.solver).word(static_cast<std::uint64_t>(a_.phase_));
    h_.word(in.epoch).word(static_cast<std::uint64_t>(in.width)).word(static_cast<std::uint64_t>(in.height));
    h_.real(in.weights.omega).real(in.weights.dist).real(in.weights.tying);
    h_.word(in.pursuers.size());
    for (const auto& [id, at] : in.pursuers)
      h_.word(id).word(static_cast<std::uint64_t>(at.x)).word(static_cast<std::uint64_t>(at.y));
    h_.word(in.evaders.size());
    for (const auto& e : in.evaders)
      h_.word(e.id)
          .word(static_cast<std::uint64_t>(e.pos.x))
          .word(static_cast<std::uint64_t>(e.pos.y))
          .word(e.required);
    h_.word(a_.own_.tasks_achieved).word(a_.own_.tasks_affected);
    tying(a_.own_.tying);
    h_.ids(std::vector<std::uint32_t>(a_.live_.begin(), a_.live_.end()));
  }

  // The adverts and proposals of each round still read; proposals of a round this agent has left (or
  // decided) are read only to refuse a second, different one.
  void rounds(std::uint64_t forgotten_rounds) {
    h_.word(a_.round_);
    for (const auto& [number, r] : a_.rounds_) {
      const bool left = number < a_.round_ || (number == a_.round_ && a_.phase_ == AgreementPhase::kDecided);
      if ((number < 64 && (forgotten_rounds >> number & 1)) || (left && r.adverts.empty())) continue;
      h_.word(number).word(r.adverts.size());
      for (const auto& [id, m] : r.adverts) advert(*m);
      if (left) continue;
      h_.word(r.proposals.size());
      for (const auto& [id, m] : r.proposals) proposal(*m);
    }
    h_.word(~std::uint64_t{0});  // the end of the rounds
  }

  // Where the rounds stand: the phase's counters, the proposal, the vote and the decision.
  void progress() {
    if (a_.phase_ == AgreementPhase::kAdvertised) h_.word(a_.awaited_adverts_);
    if (a_.phase_ == AgreementPhase::kProposed) {  // what only kProposed reads (propose() sets it afresh)
      proposal(a_.proposed_->message);
      h_.ids(a_.proposed_->round_view).ids(a_.proposed_->view);
      h_.word(Agreement::coalitionDigest(a_.proposed_->coalition));
      h_.word(a_.awaited_proposals_).word(a_.mismatch_);
    }
    h_.word(a_.view_lost_).word(a_.commits_dirty_).word(a_.vote_.has_value());
    if (const auto& v = a_.vote_)
      h_.word(v->round).ids(v->view).word(v->view_digest).word(v->coalition_digest);
    h_.word(a_.decision_.has_value());
    if (const auto& d = a_.decision_) {
      h_.word(d->epoch).word(d->round).ids(d->view).word(Agreement::coalitionDigest(d->coalition));
      h_.word(d->coalition_digest).word(static_cast<std::uint64_t>(d->evader)).ids(d->members);
      h_.word(a_.decision_view_digest_);
    }
  }

  // The commits held (a sender is read only to name it when its commit is refused) and the early messages.
  void held() {
    h_.word(a_.commits_.size());
    for (const auto& [key, m] : a_.commits_)
      h_.word(m.epoch).word(m.round).word(m.view_digest).word(m.coalition_digest).ids(m.view);
    h_.word(a_.early_adverts_.size());
    for (const auto& m : a_.early_adverts_) advert(*m);
    h_.word(a_.early_proposals_.size());
    for (const auto& m : a_.early_proposals_) proposal(*m);
    h_.word(a_.early_commits_.size());
    for (const auto& m : a_.early_commits_) commit(m);
  }

  void tying(const std::vector<TyingEntry>& entries) {
    h_.word(entries.size());
    for (const auto& t : entries) h_.word(t.evader).ids(t.pursuers).real(t.value);
  }
  void advert(const SkillAdvertMsg& m) {
    h_.word(m.epoch)
        .word(m.round)
        .word(m.agent_id)
        .word(m.tasks_achieved)
        .word(m.tasks_affected)
        .real(m.omega);
    h_.word(m.distances.size());
    for (const auto& d : m.distances) h_.word(d.evader).real(d.distance);
    tying(m.tying);
    h_.word(static_cast<std::uint64_t>(static_cast<std::int64_t>(m.vote_round)));
    h_.word(m.vote_view_digest).word(m.vote_coalition_digest).ids(m.vote_view);
  }
  void proposal(const RoleProposalMsg& m) {
    h_.word(m.epoch).word(m.round).word(m.agent_id).word(m.view_digest).word(m.coalition_digest);
    h_.word(static_cast<std::uint64_t>(m.evader)).ids(m.members);
  }
  void commit(const RoleCommitMsg& m) {  // tsd and deliveries are informative: no rule reads them
    h_.word(m.epoch).word(m.round).word(m.agent_id).word(m.view_digest).word(m.coalition_digest).ids(m.view);
  }

  const Agreement& a_;
  Fnv1a h_;
};

std::uint64_t Agreement::stateDigest(std::uint64_t forgotten_rounds) const {
  return StateHash(*this).digest(forgotten_rounds);
}

}  // namespace pursuit::coordinator
