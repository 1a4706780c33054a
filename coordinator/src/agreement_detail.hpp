// Internal to the agreement's sources (agreement.cpp, agreement_handlers.cpp, agreement_commits.cpp): the
// seeded mutations of its rules and the name of a peer in a refusal. The mutant executable of
// tests/CMakeLists.txt compiles those sources once more with PURSUIT_AGREEMENT_MUTANTS and chooses the
// mutation at run time; everywhere else mutated() is the constant false and every check folds away.
// One thread: the mutation is set by the mutant's main() before any Agreement exists, then only read.
#pragma once

#include <cstdint>
#include <string>

namespace pursuit::coordinator::detail {

// One seeded mutation per rule; the exploration or a unit test must catch each (tests/CMakeLists.txt).
enum class Mutation {
  kNone,
  kR1,               // R1: adverts of the rounds after round 0 are not sent
  kR1Vote,           // R1: an advert does not carry the vote
  kR2,               // R2: a vote is followed even when its view does not lie inside this view
  kR2Votes,          // R2: the proposal ignores the votes (always the optimum of the round's view)
  kR3,               // R3: an agent decides while one proposal of its view is still missing
  kR3ViewDigest,     // R3/R4: proposals are compared on the coalition digest only, not on the view
  kR4,               // R4: a mismatching proposal is ignored
  kR5,               // R5: the round deadline is ignored
  kR6,               // R6: a lost member of the decided view is ignored
  kR6Proposed,       // R6: a lost member of the round's view is ignored
  kR7,               // R7: a later round is not followed
  kR8,               // R8: a commit is adopted even when its view is not live
  kR8ViewDigest,     // R8: a commit's view digest is not checked against its view's adverts
  kR8NeverAdopts,    // R8: commits are never adopted
  kStart,            // start(): the agent does not count itself live
  kUnknownProposer,  // a proposal from an id that is no pursuer is taken
};

#ifdef PURSUIT_AGREEMENT_MUTANTS
inline Mutation active_mutation = Mutation::kNone;  // the mutant's, set by its main() before any test
inline bool mutated(Mutation m) { return active_mutation == m; }
#else
constexpr bool mutated(Mutation) { return false; }  // every real build
#endif

inline std::string who(std::uint32_t id) { return "agent " + std::to_string(id); }

}  // namespace pursuit::coordinator::detail
