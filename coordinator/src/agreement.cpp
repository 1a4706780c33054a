// The agreement of DESIGN §5 as an explicit state machine (the phases are listed in agreement.hpp).
// Handlers only record what arrived and update a few counters; run() then applies the rules of the current
// phase one step at a time until none fires, so no handler calls another and each step either moves the
// phase forward or raises the round. The rules (tests/coordinator/agreement_test.cpp checks each one, and the
// exhaustive exploration catches a mutation of each):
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
//      kDecided, such a commit with a larger view (then a lower coalition digest): adopt it (a healed partition)
// Termination: once messages arrive and leases are accurate, every live agent reaches the highest round,
// sees the same adverts there (the same view and votes), proposes the same coalition and decides (R2, R3).
#include "pursuit/coordinator/agreement.hpp"

#include <algorithm>
#include <cassert>
#include <cstring>

// Seeded mutations of the rules (tests/CMakeLists.txt builds one mutant per number; each must be caught).
#ifndef PURSUIT_AGREEMENT_MUTATION
#define PURSUIT_AGREEMENT_MUTATION 0
#endif

namespace pursuit::coordinator {
namespace {

constexpr int kMutation = PURSUIT_AGREEMENT_MUTATION;  // tests only: 0 in every real build
constexpr std::size_t kMaxEarly = 4096;  // messages of a later epoch kept before start() reaches it

bool contains(const std::vector<std::uint32_t>& sorted, std::uint32_t id) {
  return std::binary_search(sorted.begin(), sorted.end(), id);
}

std::string who(std::uint32_t id) { return "agent " + std::to_string(id); }

// FNV-1a over 64-bit words, as the digests of agreement_inputs.cpp: for stateDigest() only.
class StateHash {
 public:
  void word(std::uint64_t v) {
    for (int b = 0; b < 8; ++b) {
      h_ ^= (v >> (8 * b)) & 0xFF;
      h_ *= 0x100000001b3ULL;
    }
  }
  void real(double v) {
    std::uint64_t bits;
    std::memcpy(&bits, &v, sizeof bits);
    word(bits);
  }
  void ids(const std::vector<std::uint32_t>& v) {
    word(v.size());
    for (std::uint32_t id : v) word(id);
  }
  void tying(const std::vector<TyingEntry>& entries) {
    word(entries.size());
    for (const auto& t : entries) {
      word(t.evader);
      ids(t.pursuers);
      real(t.value);
    }
  }
  void advert(const SkillAdvertMsg& m) {
    for (std::uint64_t v : {std::uint64_t{m.epoch}, std::uint64_t{m.round}, std::uint64_t{m.agent_id},
                            std::uint64_t{m.tasks_achieved}, std::uint64_t{m.tasks_affected}})
      word(v);
    real(m.omega);
    word(m.distances.size());
    for (const auto& d : m.distances) {
      word(d.evader);
      real(d.distance);
    }
    tying(m.tying);
    word(static_cast<std::uint64_t>(static_cast<std::int64_t>(m.vote_round)));
    word(m.vote_view_digest);
    word(m.vote_coalition_digest);
    ids(m.vote_view);
  }
  void proposal(const RoleProposalMsg& m) {
    for (std::uint64_t v : {std::uint64_t{m.epoch}, std::uint64_t{m.round}, std::uint64_t{m.agent_id},
                            m.view_digest, m.coalition_digest, static_cast<std::uint64_t>(m.evader)})
      word(v);
    ids(m.members);
  }
  void commit(const RoleCommitMsg& m) {  // tsd and deliveries are informative: no rule reads them
    for (std::uint64_t v : {std::uint64_t{m.epoch}, std::uint64_t{m.round}, std::uint64_t{m.agent_id},
                            m.view_digest, m.coalition_digest})
      word(v);
    ids(m.view);
  }
  std::uint64_t value() const { return h_; }

 private:
  std::uint64_t h_ = 0xcbf29ce484222325ULL;
};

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
    case AgreementPhase::kIdle: return "idle";
    case AgreementPhase::kAdvertised: return "advertised";
    case AgreementPhase::kProposed: return "proposed";
    case AgreementPhase::kDecided: return "decided";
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
  own_ = own;
  // Tying of groups that cannot form in this epoch (a member is not among its pursuers: lost, or left the
  // grid) is not advertised: the peers would refuse the advert as naming an unknown pursuer.
  std::erase_if(own_.tying, [&](const TyingEntry& t) {
    return std::any_of(t.pursuers.begin(), t.pursuers.end(), [&](std::uint32_t id) { return !knownPursuer(id); });
  });
  live_.clear();
  for (std::uint32_t id : live)
    if (knownPursuer(id)) live_.insert(id);
  if (kMutation != 13) live_.insert(self_);  // mutation 13 (start): the agent does not count itself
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
    for (const auto& m : current) {
      if (m.epoch > inputs_.epoch) early.push_back(m);
      else if (m.epoch == inputs_.epoch) merge(out, (this->*handle)(m, now));
    }
  };
  take(early_adverts_, &Agreement::onAdvert);
  take(early_proposals_, &Agreement::onProposal);
  take(early_commits_, &Agreement::onCommit);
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
  if (vote_ && round > 0 && kMutation != 1) {  // mutation 1 (R1): the advert does not carry the vote
    a.vote_round = static_cast<std::int32_t>(vote_->round);
    a.vote_view_digest = vote_->view_digest;
    a.vote_coalition_digest = vote_->coalition_digest;
    a.vote_view = vote_->view;
  }
  rounds_[round].adverts[self_] = a;
  if (kMutation != 15 || round == 0) out.advert = std::move(a);  // mutation 15 (R1): later adverts unsent
  countAwaitedAdverts();
  commits_dirty_ = !commits_.empty();
}

void Agreement::run(std::uint64_t now, AgreementOutput& out) {
  while (step(now, out)) {
  }
}

bool Agreement::step(std::uint64_t now, AgreementOutput& out) {
  switch (phase_) {
    case AgreementPhase::kIdle: return false;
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
      if ((mismatch_ && kMutation != 4) || view_lost_) {  // R4, R6; mutation 4 (R4): a mismatch is ignored
        enterRound(round_ + 1, now, out);
        return true;
      }
      // R3; mutation 3 (R3): it decides while one proposal of its view is still missing
      if (awaited_proposals_ == 0 || (kMutation == 3 && awaited_proposals_ == 1)) {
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
  // mutation 9 (R7): a later round is not followed
  if (kMutation == 9 || rounds_.empty() || rounds_.rbegin()->first <= round_) return std::nullopt;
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
  std::vector<SkillAdvertMsg> round_adverts;
  for (std::uint32_t id : round_view) round_adverts.push_back(r.adverts.at(id));
  Proposed p;
  p.round_view = round_view;
  p.view = round_view;
  std::uint64_t view_digest = viewDigest(inputs_.epoch, round_adverts);
  bool from_vote = false;
  // mutation 2 (R2): the proposal ignores the votes (always the optimum of the round's view)
  if (auto vote = chosenVote(round_adverts, round_view); vote && kMutation != 2) {
    std::vector<SkillAdvertMsg> vote_adverts;
    for (std::uint32_t id : vote->view) vote_adverts.push_back(r.adverts.at(id));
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
  r.proposals[self_] = m;
  out.proposal = m;
  proposed_ = std::move(p);
  phase_ = AgreementPhase::kProposed;
  view_lost_ = false;
  awaited_proposals_ = 0;
  mismatch_ = false;
  for (std::uint32_t id : proposed_->round_view) {
    auto it = r.proposals.find(id);
    if (it == r.proposals.end()) ++awaited_proposals_;
    else mismatch_ = mismatch_ || !sameProposal(it->second);
  }
}

bool Agreement::sameProposal(const RoleProposalMsg& m) const {
  // mutation 5 (R3/R4): proposals are compared on the coalition digest only, a different view is no mismatch
  return (m.view_digest == proposed_->message.view_digest || kMutation == 5) &&
         m.coalition_digest == proposed_->message.coalition_digest;
}

// The vote of the highest round among the adverts (then the larger view, then the lower coalition digest),
// when its view lies inside `view`.
std::optional<Agreement::Vote> Agreement::chosenVote(const std::vector<SkillAdvertMsg>& adverts,
                                                     const std::vector<std::uint32_t>& view) const {
  const SkillAdvertMsg* best = nullptr;
  for (const auto& a : adverts) {
    if (a.vote_round < 0) continue;
    if (!best || a.vote_round > best->vote_round ||
        (a.vote_round == best->vote_round &&
         (a.vote_view.size() > best->vote_view.size() ||
          (a.vote_view.size() == best->vote_view.size() && a.vote_coalition_digest < best->vote_coalition_digest))))
      best = &a;
  }
  // mutation 16 (R2): a vote is followed even when its view does not lie inside this view
  if (!best || (!std::includes(view.begin(), view.end(), best->vote_view.begin(), best->vote_view.end()) &&
                kMutation != 16))
    return std::nullopt;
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

// The optimum of a view's adverts, computed once per view (its digest names its inputs).
const Coalition& Agreement::optimumOf(std::uint64_t view_digest, const std::vector<SkillAdvertMsg>& view_adverts) {
  auto it = optima_.find(view_digest);
  if (it == optima_.end()) {
    ++solves_;
    it = optima_.emplace(view_digest, solver_->solve(problemOf(inputs_, view_adverts)).coalition).first;
  }
  return it->second;
}

bool Agreement::viewIsLive(const std::vector<std::uint32_t>& view) const {
  return std::all_of(view.begin(), view.end(), [&](std::uint32_t id) { return live_.count(id) > 0; });
}

// A commit's decision, when every advert of its view and round is here: its view digest and coalition
// digest must be those of the adverts and of their optimum. kWait while adverts are missing.
Agreement::Verdict Agreement::verify(const RoleCommitMsg& m, AgreementDecision& d) {
  auto round = rounds_.find(m.round);
  if (round == rounds_.end()) return Verdict::kWait;
  std::vector<SkillAdvertMsg> view_adverts;
  for (std::uint32_t id : m.view) {
    auto a = round->second.adverts.find(id);
    if (a == round->second.adverts.end()) return Verdict::kWait;
    view_adverts.push_back(a->second);
  }
  // mutation 11 (R8): a commit's view digest is not checked against its view's adverts
  if (viewDigest(inputs_.epoch, view_adverts) != m.view_digest && kMutation != 11) return Verdict::kWrongView;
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
  if (!commits_dirty_ || kMutation == 12) return false;  // mutation 12 (R8): commits are never adopted
  commits_dirty_ = false;
  auto beats = [](const AgreementDecision& d, const std::optional<AgreementDecision>& held) {
    return !held || d.view.size() > held->view.size() ||
           (d.view.size() == held->view.size() && d.coalition_digest < held->coalition_digest);
  };
  std::optional<AgreementDecision> best;
  const RoleCommitMsg* best_commit = nullptr;
  for (auto it = commits_.begin(); it != commits_.end();) {
    const RoleCommitMsg& m = it->second;
    const bool held = decision_ && decision_->coalition_digest == m.coalition_digest && decision_->view == m.view;
    // kept: a member may be suspected falsely; mutation 10 (R8): adopted even when its view is not live
    if (held || (!viewIsLive(m.view) && kMutation != 10)) {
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
                             (verdict == Verdict::kWrongView ? "its view digest is not that of its view's adverts"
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
  vote_ = Vote{best_commit->round, best_commit->view, best_commit->view_digest, best_commit->coalition_digest};
  round_ = std::max(round_, best_commit->round);
  decision_ = std::move(best);
  phase_ = AgreementPhase::kDecided;
  proposed_.reset();
  view_lost_ = false;
  out.commit = commitMessage();
  out.decided = true;
  return true;
}

AgreementOutput Agreement::onAdvert(const SkillAdvertMsg& m, std::uint64_t now) {
  AgreementOutput out;
  if (phase_ == AgreementPhase::kIdle || m.epoch > inputs_.epoch) {
    if (early_adverts_.size() < kMaxEarly) early_adverts_.push_back(m);
    return out;
  }
  if (m.epoch < inputs_.epoch) {
    out.rejected.push_back("advert from " + who(m.agent_id) + " refused: stale epoch " + std::to_string(m.epoch));
    return out;
  }
  if (auto why = invalidAdvert(m)) {
    out.rejected.push_back("advert from " + who(m.agent_id) + " refused: " + *why);
    return out;
  }
  if (m.agent_id == self_) return out;
  const std::uint64_t skills = skillsDigest(m);
  if (auto [known, fresh] = skills_of_.emplace(m.agent_id, skills); !fresh && known->second != skills) {
    out.rejected.push_back("advert from " + who(m.agent_id) + " refused: it changed its skills within epoch " +
                           std::to_string(m.epoch));
    return out;
  }
  if (!rounds_[m.round].adverts.emplace(m.agent_id, m).second) return out;  // a duplicate
  if (phase_ != AgreementPhase::kDecided) ++delivered_;
  if (phase_ == AgreementPhase::kAdvertised && m.round == round_ && live_.count(m.agent_id)) --awaited_adverts_;
  commits_dirty_ = commits_dirty_ || !commits_.empty();
  run(now, out);
  return out;
}

AgreementOutput Agreement::onProposal(const RoleProposalMsg& m, std::uint64_t now) {
  AgreementOutput out;
  if (phase_ == AgreementPhase::kIdle || m.epoch > inputs_.epoch) {
    if (early_proposals_.size() < kMaxEarly) early_proposals_.push_back(m);
    return out;
  }
  if (m.epoch < inputs_.epoch || m.agent_id == self_) return out;
  if (!knownPursuer(m.agent_id) && kMutation != 14) {  // mutation 14: a proposal from an unknown id is taken
    out.rejected.push_back("proposal from " + who(m.agent_id) + " refused: unknown pursuer");
    return out;
  }
  auto [known, fresh] = rounds_[m.round].proposals.emplace(m.agent_id, m);
  if (!fresh) {
    if (known->second.view_digest != m.view_digest || known->second.coalition_digest != m.coalition_digest)
      out.rejected.push_back("proposal from " + who(m.agent_id) + " refused: a second, different one in round " +
                             std::to_string(m.round));
    return out;
  }
  if (phase_ != AgreementPhase::kDecided) ++delivered_;
  if (phase_ == AgreementPhase::kProposed && m.round == round_ && contains(proposed_->round_view, m.agent_id)) {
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
  // The sender need not be in the view: an agent the others had lost adopts their coalition and idles.
  if (!knownPursuer(m.agent_id) || m.view.empty() || !std::is_sorted(m.view.begin(), m.view.end()) ||
      std::adjacent_find(m.view.begin(), m.view.end()) != m.view.end() ||
      !std::all_of(m.view.begin(), m.view.end(), [&](std::uint32_t id) { return knownPursuer(id); })) {
    out.rejected.push_back("commit from " + who(m.agent_id) + " refused: its view is not a set of known pursuers");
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
    case AgreementPhase::kIdle: return out;
    case AgreementPhase::kAdvertised: countAwaitedAdverts(); break;
    case AgreementPhase::kProposed:  // mutation 8 (R6): a lost member of the round's view is ignored
      view_lost_ = view_lost_ || (contains(proposed_->round_view, id) && kMutation != 8);
      break;
    case AgreementPhase::kDecided:  // mutation 7 (R6): a lost member of the decided view is ignored
      view_lost_ = view_lost_ || (contains(decision_->view, id) && kMutation != 7);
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
  if (!waiting || now < deadline_ || kMutation == 6) return out;  // mutation 6 (R5): the deadline is ignored
  enterRound(round_ + 1, now, out);  // R5
  run(now, out);
  return out;
}

std::uint64_t Agreement::stateDigest(std::uint64_t forgotten_rounds) const {
  StateHash h;
  h.word(self_);
  for (char c : options_.solver) h.word(static_cast<unsigned char>(c));
  h.word(static_cast<std::uint64_t>(phase_));
  h.word(inputs_.epoch);
  h.word(static_cast<std::uint64_t>(inputs_.width));
  h.word(static_cast<std::uint64_t>(inputs_.height));
  for (double w : {inputs_.weights.omega, inputs_.weights.dist, inputs_.weights.tying}) h.real(w);
  h.word(inputs_.pursuers.size());
  for (const auto& [id, at] : inputs_.pursuers) {
    h.word(id);
    h.word(static_cast<std::uint64_t>(at.x));
    h.word(static_cast<std::uint64_t>(at.y));
  }
  h.word(inputs_.evaders.size());
  for (const auto& e : inputs_.evaders)
    for (std::uint64_t v : {std::uint64_t{e.id}, static_cast<std::uint64_t>(e.pos.x),
                            static_cast<std::uint64_t>(e.pos.y), std::uint64_t{e.required}})
      h.word(v);
  h.word(own_.tasks_achieved);
  h.word(own_.tasks_affected);
  h.tying(own_.tying);
  h.ids(std::vector<std::uint32_t>(live_.begin(), live_.end()));
  h.word(round_);
  for (const auto& [number, r] : rounds_) {
    // Proposals of a round this agent has left (or decided) are read only to refuse a second, different one.
    const bool left = number < round_ || (number == round_ && phase_ == AgreementPhase::kDecided);
    if ((number < 64 && (forgotten_rounds >> number & 1)) || (left && r.adverts.empty())) continue;
    h.word(number);
    h.word(r.adverts.size());
    for (const auto& [id, m] : r.adverts) h.advert(m);
    if (left) continue;
    h.word(r.proposals.size());
    for (const auto& [id, m] : r.proposals) h.proposal(m);
  }
  h.word(~std::uint64_t{0});  // the end of the rounds
  if (phase_ == AgreementPhase::kAdvertised) h.word(awaited_adverts_);
  if (phase_ == AgreementPhase::kProposed) {  // what only kProposed reads (propose() sets it afresh)
    h.proposal(proposed_->message);
    h.ids(proposed_->round_view);
    h.ids(proposed_->view);
    h.word(coalitionDigest(proposed_->coalition));
    h.word(awaited_proposals_);
    h.word(mismatch_);
  }
  h.word(view_lost_);
  h.word(commits_dirty_);
  h.word(vote_.has_value());
  if (vote_) {
    h.word(vote_->round);
    h.ids(vote_->view);
    h.word(vote_->view_digest);
    h.word(vote_->coalition_digest);
  }
  h.word(decision_.has_value());
  if (decision_) {
    h.word(decision_->epoch);
    h.word(decision_->round);
    h.ids(decision_->view);
    h.word(coalitionDigest(decision_->coalition));
    h.word(decision_->coalition_digest);
    h.word(static_cast<std::uint64_t>(decision_->evader));
    h.ids(decision_->members);
    h.word(decision_view_digest_);
  }
  h.word(commits_.size());
  for (const auto& [key, m] : commits_) {  // its sender is read only to name it when the commit is refused
    for (std::uint64_t v : {std::uint64_t{m.epoch}, std::uint64_t{m.round}, m.view_digest, m.coalition_digest})
      h.word(v);
    h.ids(m.view);
  }
  h.word(early_adverts_.size());
  for (const auto& m : early_adverts_) h.advert(m);
  h.word(early_proposals_.size());
  for (const auto& m : early_proposals_) h.proposal(m);
  h.word(early_commits_.size());
  for (const auto& m : early_commits_) h.commit(m);
  return h.value();
}

}  // namespace pursuit::coordinator
