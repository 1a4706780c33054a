// The decentralized agreement on the coalition of a task epoch (DESIGN §5), as a pure state machine:
// messages, peer events and timer ticks in; messages to publish and the committed decision out. No I/O,
// no clock: the caller passes `now` (milliseconds of its own steady clock). One instance per pursuer,
// driven by one thread (the agent loop).
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <tuple>
#include <vector>

#include "pursuit/coordinator/coalition.hpp"
#include "pursuit/coordinator/epoch_cache.hpp"
#include "pursuit/core/result.hpp"
#include "pursuit/protocol/messages.hpp"

namespace pursuit::coordinator {

// The agreement speaks the protocol's coalition messages.
using protocol::EvaderDistance;
using protocol::RoleCommitMsg;
using protocol::RoleProposalMsg;
using protocol::SkillAdvertMsg;

// What every agent reads from the epoch's first world state.
struct EpochInputs {
  std::uint32_t epoch = 0;
  int width = 80;
  int height = 80;
  SkillWeights weights;
  std::map<std::uint32_t, Cell> pursuers;  // every pursuer of the scenario that is on the grid
  std::vector<EvaderInput> evaders;        // the active evaders
};

struct OwnSkills {
  std::uint32_t tasks_achieved = 0;
  std::uint32_t tasks_affected = 0;
  std::vector<TyingEntry> tying;  // the entries of groups this agent belonged to
};

struct AgreementDecision {
  std::uint32_t epoch = 0;
  std::uint32_t round = 0;
  std::vector<std::uint32_t> view;
  Coalition coalition;
  std::uint64_t coalition_digest = 0;
  std::int64_t evader = -1;            // this agent's role: the evader it pursues, or -1
  std::vector<std::uint32_t> members;  // its group
};

struct AgreementOutput {
  std::optional<SkillAdvertMsg> advert;
  std::optional<RoleProposalMsg> proposal;
  std::optional<RoleCommitMsg> commit;
  bool decided = false;               // decision() changed with this step
  std::vector<std::string> rejected;  // messages refused, each naming the sender and the rule
};

struct AgreementOptions {
  // A round that has not decided this long after it began: the next round. Round r waits 2^min(r, 5) times
  // as long, so that a network slower than the timeout still lets a round finish once it is stable.
  std::uint64_t round_timeout_ms = 500;
  std::string solver = "exact";  // the optimum: exact (or enumerate, the same coalition)
  // In process: one for every pursuer of the process (epoch_cache.hpp); it must outlive the Agreement.
  EpochCache* shared = nullptr;
};

// Where an agent stands in its epoch (DESIGN §5). Every handler reads "in phase X, on event Y, do Z":
//   kIdle       no epoch yet (start() not called)        → start: kAdvertised in round 0
//   kAdvertised its advert of round r is out; it waits   → view complete: propose, kProposed
//               for an advert from every live pursuer
//   kProposed   its proposal of round r is out; it waits → every view member proposed the same: kDecided
//               for the proposals of its view            → a different proposal, a view member lost: round
//               r+1
//   kDecided    it plays the decided coalition           → a member of the decided view lost: round r+1
// From kAdvertised and kProposed: the round deadline, or an advert/proposal of a later round → that round;
// a verified commit whose view is live → kDecided (catching up on a round it missed).
enum class AgreementPhase { kIdle, kAdvertised, kProposed, kDecided };
std::string_view phaseName(AgreementPhase phase);

class Agreement {
 public:
  Agreement(std::uint32_t self, AgreementOptions options);

  // A new task epoch: forget the previous one, advertise for round 0. `live` are the pursuers whose lease
  // holds now (this agent included or not, it always counts itself).
  AgreementOutput start(const EpochInputs& inputs, const OwnSkills& own, const std::set<std::uint32_t>& live,
                        std::uint64_t now);
  AgreementOutput onAdvert(const SkillAdvertMsg& m, std::uint64_t now);
  // The same, without a copy: the advert is kept as it is shared (the in-memory bus hands one copy to all).
  AgreementOutput onAdvert(std::shared_ptr<const SkillAdvertMsg> m, std::uint64_t now);
  AgreementOutput onProposal(const RoleProposalMsg& m, std::uint64_t now);
  AgreementOutput onProposal(std::shared_ptr<const RoleProposalMsg> m, std::uint64_t now);  // kept shared
  AgreementOutput onCommit(const RoleCommitMsg& m, std::uint64_t now);
  // A peer's lease ran out (during an agreement), or a decided member left the grid (after one).
  AgreementOutput onPeerLost(std::uint32_t id, std::uint64_t now);
  AgreementOutput onPeerAlive(std::uint32_t id, std::uint64_t now);
  AgreementOutput onTimer(std::uint64_t now);

  AgreementPhase phase() const { return phase_; }
  std::uint32_t epoch() const { return inputs_.epoch; }
  std::uint32_t round() const { return round_; }
  const std::optional<AgreementDecision>& decision() const { return decision_; }
  // When the round times out (meaningful in kAdvertised and kProposed).
  std::uint64_t deadline() const { return deadline_; }
  bool isLive(std::uint32_t id) const { return live_.count(id) > 0; }
  // Adverts and proposals of peers read in this epoch while not decided: the critical path's deliveries
  // (commits are not on it: a pursuer reads one only to catch up).
  std::uint32_t deliveries() const { return delivered_; }
  std::uint32_t solves() const { return solves_; }  // optimum computations in this epoch
  // For model checking (tests/coordinator/agreement_explorer*.cpp): a hash of what the handlers read, so that
  // two agents with the same digest answer alike every event that honest peers can cause. Left out: the
  // deadline (a checker fires the timer at deadline()); deliveries() and solves() (never read; deliveries()
  // only fills the informative RoleCommitMsg::deliveries); the optima cached per view; what a phase does not
  // read (the proposal and its counters outside kProposed); what is read only to refuse a message an honest
  // peer never sends (the proposals of a round this agent has left or decided, the skills each peer
  // advertised, the sender of a commit held); and the rounds in `forgotten_rounds` (bit r: round r < 64),
  // which the caller knows no commit will ever name, so that their adverts are never read again.
  std::uint64_t stateDigest(std::uint64_t forgotten_rounds = 0) const;

  // The coalition problem of a view: positions and evaders from the inputs, ts/ta and tying from adverts.
  static CoalitionProblem problemOf(const EpochInputs& inputs,
                                    const std::vector<SkillAdvertMsg>& view_adverts);
  static std::uint64_t viewDigest(std::uint32_t epoch, const std::vector<SkillAdvertMsg>& view_adverts);
  // The same over the adverts themselves, without copies (what the agreement uses).
  using AdvertRefs = std::vector<const SkillAdvertMsg*>;
  static CoalitionProblem problemOf(const EpochInputs& inputs, const AdvertRefs& view_adverts);
  static std::uint64_t viewDigest(std::uint32_t epoch, const AdvertRefs& view_adverts);
  static std::uint64_t coalitionDigest(const Coalition& coalition);
  // What an advert says of the sender's skills (not its round or vote): the same in every round of an epoch.
  static std::uint64_t skillsDigest(const SkillAdvertMsg& m);

 private:
  friend class StateHash;  // stateDigest() (agreement_state_digest.cpp)

  // A proposal this agent made: the coalition of `view` (the round's view, or an earlier vote's).
  struct Vote {
    std::uint32_t round = 0;
    std::vector<std::uint32_t> view;
    std::uint64_t view_digest = 0;
    std::uint64_t coalition_digest = 0;
  };
  struct Round {
    std::map<std::uint32_t, std::shared_ptr<const SkillAdvertMsg>> adverts;
    std::map<std::uint32_t, std::shared_ptr<const RoleProposalMsg>> proposals;
  };
  struct Proposed {  // this agent's proposal in the current round
    RoleProposalMsg message;
    std::vector<std::uint32_t> round_view;  // whose proposals it waits for
    std::vector<std::uint32_t> view;        // the proposed coalition's view
    Coalition coalition;
  };

  enum class Verdict { kWait, kValid, kWrongView, kNotOptimum };

  // The rules, each one step; run() applies them until none fires (no handler calls another).
  void run(std::uint64_t now, AgreementOutput& out);
  bool step(std::uint64_t now, AgreementOutput& out);
  void enterRound(std::uint32_t round, std::uint64_t now, AgreementOutput& out);
  void propose(AgreementOutput& out);
  void decide(AgreementOutput& out);
  bool adoptCommit(AgreementOutput& out);
  std::optional<std::uint32_t> laterRound() const;

  void countAwaitedAdverts();
  bool sameProposal(const RoleProposalMsg& m) const;
  std::optional<Vote> chosenVote(const AdvertRefs& adverts, const std::vector<std::uint32_t>& view) const;
  Verdict verify(const RoleCommitMsg& m, AgreementDecision& d);
  Status invalidAdvert(const SkillAdvertMsg& m) const;  // a failure names what is wrong in it
  bool knownPursuer(std::uint32_t id) const { return inputs_.pursuers.count(id) > 0; }
  bool viewIsLive(const std::vector<std::uint32_t>& view) const;
  void replay(std::uint64_t now, AgreementOutput& out);
  RoleCommitMsg commitMessage() const;
  const Coalition& optimumOf(std::uint64_t view_digest, const AdvertRefs& view_adverts);

  std::uint32_t self_;
  AgreementOptions options_;
  std::unique_ptr<CoalitionSolver> solver_;
  AgreementPhase phase_ = AgreementPhase::kIdle;
  EpochInputs inputs_;
  std::uint64_t inputs_digest_ = 0;
  std::vector<std::uint32_t> pursuer_ids_;  // of inputs_, ascending: the rows of expected_dist_
  std::shared_ptr<const std::vector<double>> expected_dist_;  // every pursuer's Dist (distanceTable)
  OwnSkills own_;
  std::set<std::uint32_t> live_;
  std::uint32_t round_ = 0;
  std::uint64_t deadline_ = 0;
  std::map<std::uint32_t, Round> rounds_;
  std::map<std::uint32_t, std::uint64_t> skills_of_;  // each peer's skills digest in this epoch
  std::optional<Proposed> proposed_;
  std::size_t awaited_adverts_ = 0;    // kAdvertised: live pursuers whose advert of the round is missing
  std::size_t awaited_proposals_ = 0;  // kProposed: members of the round's view whose proposal is missing
  bool mismatch_ = false;              // kProposed: one of them proposed something else
  bool view_lost_ = false;             // kProposed/kDecided: a member of the round's (decided) view is lost
  bool commits_dirty_ = false;         // commits_ may hold one to adopt now
  std::optional<Vote> vote_;           // the last proposal this agent made (or adopted) in this epoch
  std::optional<AgreementDecision> decision_;
  std::uint64_t decision_view_digest_ = 0;
  using CommitKey =
      std::tuple<std::uint32_t, std::uint64_t, std::uint64_t>;  // round, view and coalition digests
  std::map<CommitKey, RoleCommitMsg> commits_;                  // the first commit of each decision heard
  std::map<std::uint64_t, Coalition> optima_;  // the optimum of each view met, by view digest
  std::uint32_t delivered_ = 0, solves_ = 0;
  // Messages of a later epoch than ours, kept until start() reaches it (bounded).
  std::vector<std::shared_ptr<const SkillAdvertMsg>> early_adverts_;
  std::vector<std::shared_ptr<const RoleProposalMsg>> early_proposals_;
  std::vector<RoleCommitMsg> early_commits_;
};

}  // namespace pursuit::coordinator
