// The agreement of DESIGN §5 as an explicit state machine (the phases are listed in agreement.hpp).
// Handlers only record what arrived and update a few counters; run() then applies the rules of the current
// phase one step at a time until none fires, so no handler calls another and each step either moves the
// phase forward or raises the round. The rules (tests/coordinator/agreement_test.cpp checks each one, and the
// exhaustive exploration or a unit test catches a mutation of each: detail::Mutation, agreement_detail.hpp):
//   R1 entering round r: advertise, with the last vote of the epoch; the deadline is now + timeout·2^min(r,5)
//   R2 kAdvertised, an advert of r from every live pursuer: propose the coalition of the highest vote among
//      the view's adverts when that vote's view lies inside this view, else the optimum of this view
//   R3 kProposed, every member of the round's view proposed what this agent proposed (both digests): decide
//   R4 kProposed, a member of the round's view proposed something else: round r+1
//   R5 kAdvertised or kProposed at the deadline: round r+1
//   R6 kProposed, a member of the round's view lost; kDecided, a member of the decided view lost: round r+1
//   R7 not decided, an advert or proposal of a later round from a peer: that round (a decided agent
//      ignores later rounds: it reopens only on losing a member of its decided view, R6)
//   R8 not decided, a commit whose view is live and is the optimum of that view's adverts: adopt it;
//      kDecided, such a commit with a larger view (then a lower coalition digest): adopt it
//      (a healed partition)
// Termination: once messages arrive and leases are accurate, every live agent reaches the highest round,
// sees the same adverts there (the same view and votes), proposes the same coalition and decides (R2, R3).
// This file: start() and the steps of R1 to R7; the handlers are in agreement_handlers.cpp, R8 (commits) in
// agreement_commits.cpp, stateDigest() in agreement_state_digest.cpp.
#include "pursuit/coordinator/agreement.hpp"

#include <algorithm>
#include <cassert>

#include "agreement_detail.hpp"
#include "pursuit/core/ids.hpp"

namespace pursuit::coordinator {
namespace {

using detail::mutated;
using detail::Mutation;

std::uint32_t epochOf(const std::shared_ptr<const SkillAdvertMsg>& m) { return m->epoch; }
std::uint32_t epochOf(const std::shared_ptr<const RoleProposalMsg>& m) { return m->epoch; }
std::uint32_t epochOf(const RoleCommitMsg& m) { return m.epoch; }

void merge(AgreementOutput& into, AgreementOutput&& from) {
  if (from.advert) into.advert = std::move(from.advert);
  if (from.proposal) into.proposal = std::move(from.proposal);
  if (from.commit) into.commit = std::move(from.commit);
  into.decided = into.decided || from.decided;
  for (auto& why : from.rejected) into.rejected.push_back(std::move(why));
}

}  // namespace

std::string_view phaseName(AgreementPhase phase) {
  switch (phase) {
    case AgreementPhase::kIdle:
      return "idle";
    case AgreementPhase::kAdvertised:
      return "advertised";
    case AgreementPhase::kProposed:
      return "proposed";
    case AgreementPhase::kDecided:
      return "decided";
  }
  return "?";
}

Agreement::Agreement(std::uint32_t self, AgreementOptions options)
    : self_(self), options_(std::move(options)), solver_(makeCoalitionSolver(options_.solver)) {
  assert(solver_);
}

AgreementOutput Agreement::start(const EpochInputs& inputs, const OwnSkills& own,
                                 const std::set<std::uint32_t>& live, std::uint64_t now) {
  AgreementOutput out;
  inputs_ = inputs;
  inputs_digest_ = inputsDigest(inputs_);
  pursuer_ids_.clear();
  for (const auto& [id, at] : inputs_.pursuers) pursuer_ids_.push_back(id);
  expected_dist_ = options_.shared ? options_.shared->distances(inputs_, inputs_digest_)
                                   : std::make_shared<const std::vector<double>>(distanceTable(inputs_));
  own_ = own;
  // Tying of groups that cannot form in this epoch (a member is not among its pursuers: lost, or left the
  // grid) is not advertised: the peers would refuse the advert as naming an unknown pursuer.
  std::erase_if(own_.tying, [&](const TyingEntry& t) {
    return std::any_of(t.pursuers.begin(), t.pursuers.end(),
                       [&](std::uint32_t id) { return !knownPursuer(id); });
  });
  live_.clear();
  for (std::uint32_t id : live)
    if (knownPursuer(id)) live_.insert(id);
  if (!mutated(Mutation::kStart)) live_.insert(self_);
  rounds_.clear();
  skills_of_.clear();
  proposed_.reset();
  vote_.reset();
  decision_.reset();
  commits_.clear();
  optima_.clear();
  delivered_ = solves_ = 0;
  enterRound(0, now, out);  // R1
  replay(now, out);
  run(now, out);
  return out;
}

void Agreement::replay(std::uint64_t now, AgreementOutput& out) {
  auto take = [&](auto& early, auto handle) {
    auto current = std::move(early);
    early.clear();
    for (auto& m : current) {
      const std::uint32_t epoch = epochOf(m);
      if (epoch > inputs_.epoch)
        early.push_back(std::move(m));
      else if (epoch == inputs_.epoch)
        merge(out, handle(std::move(m)));
    }
  };
  take(early_adverts_, [&](std::shared_ptr<const SkillAdvertMsg> m) { return onAdvert(std::move(m), now); });
  take(early_proposals_,
       [&](std::shared_ptr<const RoleProposalMsg> m) { return onProposal(std::move(m), now); });
  take(early_commits_, [&](const RoleCommitMsg& m) { return onCommit(m, now); });
}

// R1: a new round of this epoch (from any phase); a decision of an earlier round is reopened.
void Agreement::enterRound(std::uint32_t round, std::uint64_t now, AgreementOutput& out) {
  round_ = round;
  phase_ = AgreementPhase::kAdvertised;
  proposed_.reset();
  decision_.reset();
  view_lost_ = false;
  deadline_ = now + (options_.round_timeout_ms << std::min<std::uint32_t>(round, 5));
  SkillAdvertMsg a;
  a.epoch = inputs_.epoch;
  a.round = round;
  a.agent_id = self_;
  a.tasks_achieved = own_.tasks_achieved;
  a.tasks_affected = own_.tasks_affected;
  a.omega = pursuerProcessingDegree(own_.tasks_achieved, own_.tasks_affected);
  const Cell at = inputs_.pursuers.at(self_);
  for (const auto& e : inputs_.evaders) a.distances.push_back({e.id, world::euclideanDistance(at, e.pos)});
  a.tying = own_.tying;
  if (vote_ && round > 0 && !mutated(Mutation::kR1Vote)) {
    a.vote_round = static_cast<std::int32_t>(vote_->round);
    a.vote_view_digest = vote_->view_digest;
    a.vote_coalition_digest = vote_->coalition_digest;
    a.vote_view = vote_->view;
  }
  rounds_[round].adverts[self_] = std::make_shared<const SkillAdvertMsg>(a);
  if (round == 0 || !mutated(Mutation::kR1)) out.advert = std::move(a);
  countAwaitedAdverts();
  commits_dirty_ = !commits_.empty();
}

void Agreement::run(std::uint64_t now, AgreementOutput& out) {
  while (step(now, out)) {
  }
}

bool Agreement::step(std::uint64_t now, AgreementOutput& out) {
  switch (phase_) {
    case AgreementPhase::kIdle:
      return false;
    case AgreementPhase::kAdvertised:
      if (adoptCommit(out)) return true;  // R8
      if (auto later = laterRound()) {    // R7
        enterRound(*later, now, out);
        return true;
      }
      if (awaited_adverts_ == 0) {  // R2
        propose(out);
        return true;
      }
      return false;
    case AgreementPhase::kProposed:
      if (adoptCommit(out)) return true;  // R8
      if (auto later = laterRound()) {    // R7
        enterRound(*later, now, out);
        return true;
      }
      if ((mismatch_ && !mutated(Mutation::kR4)) || view_lost_) {  // R4, R6
        enterRound(round_ + 1, now, out);
        return true;
      }
      if (awaited_proposals_ == 0 || (awaited_proposals_ == 1 && mutated(Mutation::kR3))) {  // R3
        decide(out);
        return true;
      }
      return false;
    case AgreementPhase::kDecided:
      if (view_lost_) {  // R6: the epoch reopens
        enterRound(round_ + 1, now, out);
        return true;
      }
      return adoptCommit(out);  // R8
  }
  return false;
}

// The highest round above ours in which a peer spoke (only peers' messages are stored in later rounds).
std::optional<std::uint32_t> Agreement::laterRound() const {
  if (rounds_.empty() || rounds_.rbegin()->first <= round_ || mutated(Mutation::kR7)) return std::nullopt;
  return rounds_.rbegin()->first;
}

void Agreement::countAwaitedAdverts() {
  const auto& adverts = rounds_[round_].adverts;
  awaited_adverts_ = 0;
  for (std::uint32_t id : live_) awaited_adverts_ += adverts.count(id) ? 0 : 1;
}

// R2. The view is every live pursuer; a vote of an earlier round whose view lies inside it is kept (as a
// one-decree Paxos keeps the highest vote), so that a false suspicion cannot split live agents.
void Agreement::propose(AgreementOutput& out) {
  Round& r = rounds_[round_];
  std::vector<std::uint32_t> round_view(live_.begin(), live_.end());
  AdvertRefs round_adverts;
  for (std::uint32_t id : round_view) round_adverts.push_back(r.adverts.at(id).get());
  Proposed p;
  p.round_view = round_view;
  p.view = round_view;
  std::uint64_t view_digest = viewDigest(inputs_.epoch, round_adverts);
  bool from_vote = false;
  if (auto vote = chosenVote(round_adverts, round_view); vote && !mutated(Mutation::kR2Votes)) {
    AdvertRefs vote_adverts;
    for (std::uint32_t id : vote->view) vote_adverts.push_back(r.adverts.at(id).get());
    if (viewDigest(inputs_.epoch, vote_adverts) == vote->view_digest) {
      const Coalition& c = optimumOf(vote->view_digest, vote_adverts);
      if (coalitionDigest(c) == vote->coalition_digest) {
        p.view = vote->view;
        p.coalition = c;
        view_digest = vote->view_digest;
        from_vote = true;
      }
    }
    if (!from_vote)
      out.rejected.push_back("vote of round " + std::to_string(vote->round) + " in an advert of round " +
                             std::to_string(round_) + " ignored: it is not the optimum of its view");
  }
  if (!from_vote) p.coalition = optimumOf(view_digest, round_adverts);
  RoleProposalMsg& m = p.message;
  m.epoch = inputs_.epoch;
  m.round = round_;
  m.agent_id = self_;
  m.view_digest = view_digest;
  m.coalition_digest = coalitionDigest(p.coalition);
  for (const Group& g : p.coalition.groups)
    if (contains(g.pursuers, self_)) {
      m.evader = g.evader;
      m.members = g.pursuers;
    }
  vote_ = Vote{round_, p.view, m.view_digest, m.coalition_digest};
  r.proposals[self_] = std::make_shared<const RoleProposalMsg>(m);
  out.proposal = m;
  proposed_ = std::move(p);
  phase_ = AgreementPhase::kProposed;
  view_lost_ = false;
  awaited_proposals_ = 0;
  mismatch_ = false;
  for (std::uint32_t id : proposed_->round_view) {
    auto it = r.proposals.find(id);
    if (it == r.proposals.end())
      ++awaited_proposals_;
    else
      mismatch_ = mismatch_ || !sameProposal(*it->second);
  }
}

bool Agreement::sameProposal(const RoleProposalMsg& m) const {
  return (m.view_digest == proposed_->message.view_digest || mutated(Mutation::kR3ViewDigest)) &&
         m.coalition_digest == proposed_->message.coalition_digest;
}

// The vote of the highest round among the adverts (then the larger view, then the lower coalition digest),
// when its view lies inside `view`.
std::optional<Agreement::Vote> Agreement::chosenVote(const AdvertRefs& adverts,
                                                     const std::vector<std::uint32_t>& view) const {
  const SkillAdvertMsg* best = nullptr;
  for (const SkillAdvertMsg* p : adverts) {
    const SkillAdvertMsg& a = *p;
    if (a.vote_round < 0) continue;
    if (!best || a.vote_round > best->vote_round ||
        (a.vote_round == best->vote_round && (a.vote_view.size() > best->vote_view.size() ||
                                              (a.vote_view.size() == best->vote_view.size() &&
                                               a.vote_coalition_digest < best->vote_coalition_digest))))
      best = &a;
  }
  if (!best) return std::nullopt;
  const bool inside = std::includes(view.begin(), view.end(), best->vote_view.begin(), best->vote_view.end());
  if (!inside && !mutated(Mutation::kR2)) return std::nullopt;
  return Vote{static_cast<std::uint32_t>(best->vote_round), best->vote_view, best->vote_view_digest,
              best->vote_coalition_digest};
}

// R3.
void Agreement::decide(AgreementOutput& out) {
  AgreementDecision d;
  d.epoch = inputs_.epoch;
  d.round = round_;
  d.view = proposed_->view;
  d.coalition = proposed_->coalition;
  d.coalition_digest = proposed_->message.coalition_digest;
  d.evader = proposed_->message.evader;
  d.members = proposed_->message.members;
  decision_view_digest_ = proposed_->message.view_digest;
  decision_ = std::move(d);
  phase_ = AgreementPhase::kDecided;
  view_lost_ = false;
  out.commit = commitMessage();
  out.decided = true;
}

// The optimum of a view's adverts, computed once per view (its digest names its inputs).
const Coalition& Agreement::optimumOf(std::uint64_t view_digest, const AdvertRefs& view_adverts) {
  auto it = optima_.find(view_digest);
  if (it != optima_.end()) return it->second;
  if (options_.shared)
    if (const Coalition* known = options_.shared->optimum(inputs_digest_, view_digest, options_.solver))
      return optima_.emplace(view_digest, *known).first->second;
  ++solves_;
  it = optima_.emplace(view_digest, solver_->solve(problemOf(inputs_, view_adverts)).coalition).first;
  if (options_.shared) options_.shared->keepOptimum(inputs_digest_, view_digest, options_.solver, it->second);
  return it->second;
}

}  // namespace pursuit::coordinator
