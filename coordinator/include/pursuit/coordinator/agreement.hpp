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
#include <vector>

#include "pursuit/coordinator/coalition.hpp"

namespace pursuit::coordinator {

struct EvaderDistance {
  std::uint32_t evader = 0;
  double distance = 0;  // Euclidean, from the epoch's first world state
};

// SkillAdvert{e, r, id, Ω with its ts and ta, Dist to each active evader, the tying entries it holds}.
struct SkillAdvertMsg {
  std::uint32_t epoch = 0;
  std::uint32_t round = 0;
  std::uint32_t agent_id = 0;
  std::uint32_t tasks_achieved = 0;
  std::uint32_t tasks_affected = 0;
  double omega = 0.1;
  std::vector<EvaderDistance> distances;
  std::vector<TyingEntry> tying;
};

// RoleProposal{e, r, id, view digest, coalition digest, its own group}.
struct RoleProposalMsg {
  std::uint32_t epoch = 0;
  std::uint32_t round = 0;
  std::uint32_t agent_id = 0;
  std::uint64_t view_digest = 0;
  std::uint64_t coalition_digest = 0;
  std::int64_t evader = -1;             // its own group: the evader, or -1
  std::vector<std::uint32_t> members;   // its own group's members, sorted
};

// RoleCommit{e, r, id, digest}, with the view so that a peer can verify and adopt it.
struct RoleCommitMsg {
  std::uint32_t epoch = 0;
  std::uint32_t round = 0;
  std::uint32_t agent_id = 0;
  std::uint64_t view_digest = 0;
  std::uint64_t coalition_digest = 0;
  std::vector<std::uint32_t> view;  // sorted pursuer ids
  double tsd = 0;                   // TSD of the committed coalition (informative; not trusted)
};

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
  bool decided = false;                // decision() changed with this step
  std::vector<std::string> rejected;   // messages refused, each naming the sender and the rule
};

struct AgreementOptions {
  // A proposal missing this long after round 0 began: next round. Round r waits 2^min(r, 5) times as long.
  std::uint64_t round_timeout_ms = 500;
  std::string solver = "exact";          // the optimum: exact (or enumerate, the same coalition)
};

class Agreement {
 public:
  Agreement(std::uint32_t self, AgreementOptions options);

  // A new task epoch: forget the previous one, advertise for round 0. `live` are the pursuers whose lease
  // holds now (this agent included or not, it always counts itself).
  AgreementOutput start(const EpochInputs& inputs, const OwnSkills& own, const std::set<std::uint32_t>& live,
                        std::uint64_t now);
  AgreementOutput onAdvert(const SkillAdvertMsg& m, std::uint64_t now);
  AgreementOutput onProposal(const RoleProposalMsg& m, std::uint64_t now);
  AgreementOutput onCommit(const RoleCommitMsg& m, std::uint64_t now);
  AgreementOutput onPeerLost(std::uint32_t id, std::uint64_t now);
  AgreementOutput onPeerAlive(std::uint32_t id, std::uint64_t now);
  AgreementOutput onTimer(std::uint64_t now);

  std::uint32_t epoch() const { return inputs_.epoch; }
  std::uint32_t round() const { return round_; }
  const std::optional<AgreementDecision>& decision() const { return decision_; }
  std::uint64_t deadline() const { return deadline_; }

  // The coalition problem of a view: positions and evaders from the inputs, ts/ta and tying from adverts.
  static CoalitionProblem problemOf(const EpochInputs& inputs, const std::vector<SkillAdvertMsg>& view_adverts);
  static std::uint64_t viewDigest(std::uint32_t epoch, const std::vector<SkillAdvertMsg>& view_adverts);
  static std::uint64_t coalitionDigest(const Coalition& coalition);

 private:
  struct Round {
    std::map<std::uint32_t, SkillAdvertMsg> adverts;
    std::map<std::uint32_t, RoleProposalMsg> proposals;
    std::optional<RoleProposalMsg> mine;
    std::vector<std::uint32_t> view;
    Coalition coalition;
  };

  std::optional<std::string> invalidAdvert(const SkillAdvertMsg& m) const;
  bool knownPursuer(std::uint32_t id) const { return inputs_.pursuers.count(id) > 0; }
  void enterRound(std::uint32_t round, std::uint64_t now, AgreementOutput& out);
  void evaluate(std::uint64_t now, AgreementOutput& out);
  void nextRound(std::uint64_t now, AgreementOutput& out) { enterRound(round_ + 1, now, out); }
  void commit(const Round& r, std::uint32_t round, AgreementOutput& out);
  std::optional<AgreementDecision> verify(const RoleCommitMsg& m) const;
  bool hasAllAdverts(const RoleCommitMsg& m) const;
  void retryPending(AgreementOutput& out);
  void adopt(AgreementDecision d, std::uint64_t view_digest, AgreementOutput& out);
  RoleCommitMsg commitMessage() const;
  void replay(std::uint64_t now, AgreementOutput& out);

  std::uint32_t self_;
  AgreementOptions options_;
  std::unique_ptr<CoalitionSolver> solver_;
  bool started_ = false;
  EpochInputs inputs_;
  OwnSkills own_;
  std::set<std::uint32_t> live_;
  std::uint32_t round_ = 0;
  std::uint64_t deadline_ = 0;
  std::map<std::uint32_t, Round> rounds_;
  std::optional<AgreementDecision> decision_;
  std::uint64_t view_digest_ = 0;                   // of the decision
  std::map<std::uint32_t, RoleCommitMsg> pending_;  // commits of peers not verified yet, by sender
  // Messages of a later epoch than ours, kept until start() reaches it (bounded).
  std::vector<SkillAdvertMsg> early_adverts_;
  std::vector<RoleProposalMsg> early_proposals_;
  std::vector<RoleCommitMsg> early_commits_;
};

}  // namespace pursuit::coordinator
