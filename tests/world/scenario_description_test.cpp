// The canonical scenario description (DESIGN §7, one run, one configuration): equal scenarios have equal
// digests whatever their name, seed or method; any setting that changes the game changes the digest, and
// the differences are named key by key.
#include "pursuit/world/scenario_description.hpp"

#include <gtest/gtest.h>

#include <functional>

#include "../fixtures/paper_scenario.hpp"

namespace w = pursuit::world;

namespace {

w::Scenario paper() { return pursuit::testing::paperScenario(); }

}  // namespace

TEST(ScenarioDescription, NameSeedMethodAndPlannerAreNotPartOfIt) {
  const w::Scenario a = paper();
  w::Scenario b = a;
  b.name = "copy";
  b.seed = 99;
  b.coalition.method = "agr";
  b.planner.kind = "shortest";  // announced by the world with the map, like the method
  b.source = "elsewhere.yaml";
  EXPECT_EQ(w::scenarioDigest(a), w::scenarioDigest(b));
  EXPECT_TRUE(w::scenarioDifferences(a, w::scenarioText(b), "the world's").empty());
}

TEST(ScenarioDescription, DigestIsThatOfTheText) {
  const w::Scenario a = paper();
  EXPECT_EQ(w::scenarioDigest(a), w::scenarioDigest(w::scenarioText(a)));
  EXPECT_NE(w::scenarioText(a).find("evader 100: 15,15 required 4 policy flee:0.8\n"), std::string::npos);
}

TEST(ScenarioDescription, EveryGameSettingChangesTheDigest) {
  const w::Scenario a = paper();
  std::vector<std::function<void(w::Scenario&)>> edits = {
      [](w::Scenario& s) { s.planner.alpha = 0.2; },
      [](w::Scenario& s) { s.planner.experience = "own"; },
      [](w::Scenario& s) { s.pursuers[3].start.x -= 1; },
      [](w::Scenario& s) { s.evaders[0].required = 3; },
      [](w::Scenario& s) { s.evaders[1].policy.flee_probability = 0.7; },
      [](w::Scenario& s) { s.coalition.weight_tying = 2; },
      [](w::Scenario& s) { s.coalition.tying_first = 0.4; },
      [](w::Scenario& s) { s.episodes.max_ticks = 999; },
      [](w::Scenario& s) { s.episodes.life = 100; },
      [](w::Scenario& s) {
        s.grid.setObstacle({0, 0}, true);
      },
      [](w::Scenario& s) { s.pursuers.pop_back(); },
  };
  for (std::size_t k = 0; k < edits.size(); ++k) {
    w::Scenario b = a;
    edits[k](b);
    EXPECT_NE(w::scenarioDigest(a), w::scenarioDigest(b)) << "edit " << k;
    EXPECT_FALSE(w::scenarioDifferences(a, w::scenarioText(b), "the world's").empty()) << "edit " << k;
  }
}

TEST(ScenarioDescription, DifferencesNameTheKeyAndBothValues) {
  const w::Scenario ours = paper();
  w::Scenario theirs = ours;
  theirs.planner.alpha = 0.25;
  theirs.pursuers.pop_back();  // pursuer 9 absent from theirs
  const auto diff = w::scenarioDifferences(ours, w::scenarioText(theirs), "the world's");
  ASSERT_EQ(diff.size(), 2u);
  EXPECT_EQ(diff[0], "planner.alpha: 0.1 here, 0.25 in the world's");
  EXPECT_EQ(diff[1], "pursuer 9: 50,50 here, absent from the world's");
}

TEST(ScenarioDescription, DifferencesAreCappedWithACount) {
  const w::Scenario ours = paper();
  w::Scenario theirs = ours;
  for (auto& p : theirs.pursuers) p.start.x = 0;  // none of the ten starts at x 0 in the paper scenario
  const auto diff = w::scenarioDifferences(ours, w::scenarioText(theirs), "the world's", 3);
  ASSERT_EQ(diff.size(), 4u);
  EXPECT_EQ(diff.back(), "... and 7 more");
}
