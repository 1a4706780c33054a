// Every interleaving of the agreement (DESIGN §5) for three pursuers and one epoch, under each budget of
// faults below; agreement_explorer_model.cpp states the model and why its bounds suffice,
// agreement_explorer_properties.cpp the properties checked. tests/CMakeLists.txt also compiles this file with
// PURSUIT_AGREEMENT_MUTANT_SUITE for agreement_mutants (the agreement's rules with seeded mutations), where
// some exploration must find a violation.
#include <gtest/gtest.h>

#include <iostream>

#include "agreement_explorer.hpp"

namespace x = pursuit::coordinator::testing;

namespace {

struct Exploration {
  const char* name;
  x::FaultBudget faults;
};

// The crash and the suspicion together first (a suspicion may last until a live round passes the round it
// began in), then each fault with timers that fire before their messages arrive.
const Exploration kCrashAndSuspicion{"a crash and a false suspicion",
                                     {.crash = true, .false_suspicion = true}};
const Exploration kEarlyTimeouts{"timeouts before the messages arrive, in rounds 0 and 1",
                                 {.crash = false, .false_suspicion = false, .early_timeout_rounds = 2}};
const Exploration kCrashAndEarlyTimeouts{
    "a crash and timeouts before the messages arrive, in round 0",
    {.crash = true, .false_suspicion = false, .early_timeout_rounds = 1}};
const Exploration kSuspicionAndEarlyTimeouts{
    "a false suspicion and timeouts before the messages arrive, in round 0",
    {.crash = false, .false_suspicion = true, .early_timeout_rounds = 1}};
const Exploration kLossAndDuplicate{
    "a lost and a duplicated delivery, timeouts before the messages arrive in round 0",
    {.crash = false,
     .false_suspicion = false,
     .message_loss = true,
     .duplicate = true,
     .early_timeout_rounds = 1}};

void print(const x::ExplorationInstance& instance, const Exploration& exploration,
           const x::ExplorationReport& r) {
  std::cout << instance.name << ", " << exploration.name << ": " << r.states << " states, " << r.transitions
            << " transitions, " << r.terminal_states << " terminal (" << r.terminal_with_crash
            << " after a crash, " << r.terminal_decided_after_round_zero << " decided after round 0, "
            << r.terminal_views_differ << " one coalition from different views), " << r.adoptions
            << " adoptions, " << r.justified_timeouts << " timeouts with nothing in flight, highest round "
            << r.highest_round << "\n";
}

std::vector<x::ExplorationInstance> instances() {
  return {x::viewDependentInstance(), x::tiedGroupInstance()};
}

}  // namespace

#ifndef PURSUIT_AGREEMENT_MUTANT_SUITE

// Each exploration must be complete and find nothing; the counters show that the failure paths were taken.
class AgreementExhaustive : public ::testing::Test {
 protected:
  static std::vector<x::ExplorationReport> explore(const Exploration& exploration) {
    std::vector<x::ExplorationReport> reports;
    for (const auto& instance : instances()) {
      reports.push_back(x::exploreAgreement(instance, exploration.faults));
      print(instance, exploration, reports.back());
      EXPECT_TRUE(reports.back().complete) << instance.name;
      EXPECT_EQ(reports.back().violations, 0u) << reports.back().first_violation;
    }
    return reports;
  }
};

TEST_F(AgreementExhaustive, ACrashAndAFalseSuspicionAnywhere) {
  for (const auto& report : explore(kCrashAndSuspicion)) {
    EXPECT_GT(report.states_with_crash, report.states / 2);
    EXPECT_GT(report.states_with_suspicion, report.states / 2);
    EXPECT_GT(report.terminal_with_crash, 0u);
    EXPECT_GT(report.terminal_decided_after_round_zero, 0u);
    EXPECT_GT(report.adoptions, 0u);  // R8: decisions taken from commits
    EXPECT_GE(report.highest_round, 3u);
  }
}

TEST_F(AgreementExhaustive, TimeoutsBeforeTheMessagesArrive) {
  for (const auto& report : explore(kEarlyTimeouts)) {
    EXPECT_EQ(report.highest_round, 2u);
    EXPECT_GT(report.terminal_decided_after_round_zero, 0u);
    EXPECT_GT(report.adoptions, 0u);
  }
}

TEST_F(AgreementExhaustive, ACrashAndEarlyTimeouts) {
  for (const auto& report : explore(kCrashAndEarlyTimeouts)) {
    EXPECT_GT(report.terminal_with_crash, 0u);
    EXPECT_GT(report.terminal_decided_after_round_zero, 0u);
  }
}

TEST_F(AgreementExhaustive, AFalseSuspicionAndEarlyTimeouts) {
  for (const auto& report : explore(kSuspicionAndEarlyTimeouts)) {
    EXPECT_GT(report.states_with_suspicion, report.states / 2);
    EXPECT_GT(report.terminal_decided_after_round_zero, 0u);
  }
}

TEST_F(AgreementExhaustive, ALostAndADuplicatedDelivery) {
  for (const auto& report : explore(kLossAndDuplicate)) {
    EXPECT_GT(report.states_with_loss, report.states / 10);
    EXPECT_GT(report.states_with_duplicate, report.states / 10);
    EXPECT_GT(report.justified_timeouts, 0u);  // a lost message needs the deadline (R5)
  }
}

#else

// A mutant of a rule: some exploration finds a state that breaks a property (the cheapest ones first).
TEST(AgreementMutant, IsCaught) {
  x::ExplorationReport caught;
  for (const Exploration* exploration : {&kCrashAndEarlyTimeouts, &kLossAndDuplicate, &kEarlyTimeouts,
                                         &kSuspicionAndEarlyTimeouts, &kCrashAndSuspicion})
    for (const auto& instance : instances()) {
      if (caught.violations > 0) break;
      caught = x::exploreAgreement(instance, exploration->faults,
                                   x::ExplorationOptions{.stop_at_first_violation = true});
      print(instance, *exploration, caught);
    }

  EXPECT_GT(caught.violations, 0u) << "the mutant survives every exploration";
  std::cout << "caught: " << caught.first_violation;
}

#endif
