// main() of agreement_mutants (tests/CMakeLists.txt): the agreement's rules compiled with every seeded
// mutation (coordinator/src/agreement_detail.hpp), the one named by --mutant=NAME switched on before any
// test runs, then one test. It exits 0 only when the mutant is caught: by the exploration
// (AgreementMutant.IsCaught passes), or, with --caught-by=TEST, by that unit test failing. `none` is the
// rules as built, a control that nothing catches. One thread.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>
#include <string_view>

#include "agreement_detail.hpp"

namespace {

using pursuit::coordinator::detail::Mutation;

struct NamedMutation {
  std::string_view name;  // as in the ctest name coordinator.agreement_mutant_<name>
  Mutation mutation;
};

constexpr NamedMutation kMutations[] = {
    {"none", Mutation::kNone},
    {"R1", Mutation::kR1},
    {"R1_vote", Mutation::kR1Vote},
    {"R2", Mutation::kR2},
    {"R2_votes", Mutation::kR2Votes},
    {"R3", Mutation::kR3},
    {"R3_view_digest", Mutation::kR3ViewDigest},
    {"R4", Mutation::kR4},
    {"R5", Mutation::kR5},
    {"R6", Mutation::kR6},
    {"R6_proposed", Mutation::kR6Proposed},
    {"R7", Mutation::kR7},
    {"R8", Mutation::kR8},
    {"R8_view_digest", Mutation::kR8ViewDigest},
    {"R8_never_adopts", Mutation::kR8NeverAdopts},
    {"start", Mutation::kStart},
    {"unknown_proposer", Mutation::kUnknownProposer},
};

int usage(const std::string& why) {
  std::fprintf(stderr, "agreement_mutants: %s\nusage: agreement_mutants --mutant=NAME [--caught-by=TEST]\n",
               why.c_str());
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);  // takes the --gtest_* flags out of argv
  std::string_view mutant, caught_by;
  for (int i = 1; i < argc; ++i) {
    const std::string_view arg = argv[i];
    if (arg.starts_with("--mutant="))
      mutant = arg.substr(9);
    else if (arg.starts_with("--caught-by="))
      caught_by = arg.substr(12);
    else
      return usage("unknown argument " + std::string(arg));
  }
  const NamedMutation* chosen = nullptr;
  for (const NamedMutation& m : kMutations)
    if (m.name == mutant) chosen = &m;
  if (!chosen) return usage("no mutant named '" + std::string(mutant) + "'");
  pursuit::coordinator::detail::active_mutation = chosen->mutation;

  const std::string test = caught_by.empty() ? "AgreementMutant.IsCaught" : std::string(caught_by);
  GTEST_FLAG_SET(filter, test);
  const int failed = RUN_ALL_TESTS();
  const ::testing::UnitTest& unit = *::testing::UnitTest::GetInstance();
  if (unit.test_to_run_count() != 1) return usage("no test named " + test);
  if (caught_by.empty()) return failed;
  if (unit.failed_test_count() == 1) {
    std::printf("caught: %s fails under the mutant %s\n", test.c_str(), chosen->name.data());
    return 0;
  }
  std::fprintf(stderr, "the mutant %s survives: %s passes\n", chosen->name.data(), test.c_str());
  return 1;
}
