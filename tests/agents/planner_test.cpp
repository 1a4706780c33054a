// Planners, path guidance and the pursuer agent (DESIGN §4, §6).
#include "pursuit/agents/planner.hpp"

#include <gtest/gtest.h>

#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "../world/print.hpp"
#include "pursuit/agents/agents.hpp"
#include "pursuit/agents/path_guide.hpp"

namespace {
namespace w = pursuit::world;
namespace ag = pursuit::agents;
using w::Action;
using w::Cell;
using QL = ag::QLearningPlanner;

w::Agent pursuer(std::uint32_t id, int x, int y) { return {id, w::Role::kPursuer, {x, y}, true}; }
w::Agent evader(std::uint32_t id, int x, int y) { return {id, w::Role::kEvader, {x, y}, true}; }
ag::Guidance guidance(Action first, unsigned mask, bool on_target = false) {
  ag::Guidance g;
  g.first_step = first;
  g.blocked_mask = mask;
  g.on_target = on_target;
  return g;
}
ag::PlannerInput input(const ag::Guidance& g) { return {g, Cell{2, 2}, Cell{5, 5}}; }
unsigned rotl4(unsigned m, int k) { return ((m << k) | (m >> (4 - k))) & 0xF; }
// The relative action (0..4) whose move under `g` is `move`.
int relative(const ag::Guidance& g, Action move) {
  for (int a = 0; a < QL::kActions; ++a)
    if (QL::moveOf(g, a) == move) return a;
  return -1;
}
int entriesDifferentFrom(const QL::Table& t, double v) { return static_cast<int>((t.array() != v).count()); }

// ---- eq. (8) and the Q-learning planner ----------------------------------------------------------------

TEST(QLearningUpdate, HandComputedValues) {
  EXPECT_DOUBLE_EQ(ag::qLearningUpdate(1.0, 2.0, 3.0, 0.1, 0.9), 1.37);  // 0.9*1 + 0.1*(2 + 2.7)
  EXPECT_DOUBLE_EQ(ag::qLearningUpdate(0.0, 5.0, 0.0, 0.5, 0.9), 2.5);
  EXPECT_DOUBLE_EQ(ag::qLearningUpdate(4.0, 1.0, 2.0, 1.0, 0.5), 2.0);    // alpha 1: r + gamma*best
  EXPECT_DOUBLE_EQ(ag::qLearningUpdate(4.0, 1.0, 9.0, 0.25, 0.0), 3.25);  // gamma 0: 0.75*4 + 0.25*1
}

TEST(QLearningPlanner, StateIsRotationConsistent) {
  for (unsigned m = 0; m < 16; ++m) {
    EXPECT_EQ(QL::stateOf(guidance(Action::kNorth, m)), static_cast<int>(m));
    for (int h = 1; h < 4; ++h)  // the same situation with the heading turned h quarter turns clockwise
      EXPECT_EQ(QL::stateOf(guidance(w::kMoves[h], rotl4(m, h))), static_cast<int>(m))
          << "mask " << m << " h " << h;
  }
  // Heading east with south blocked is "right blocked", like heading north with east blocked.
  EXPECT_EQ(QL::stateOf(guidance(Action::kEast, 0b0100)), 0b0010);
  EXPECT_EQ(QL::stateOf(guidance(Action::kWest, 0b0001)), 0b0010);  // west, north blocked: right
  // The distance band: 16 · band + the rotated mask (1, 2-3, 4-7, 8-15, 16+ steps).
  ag::Guidance far = guidance(Action::kEast, 0b0100);
  far.distance = 9;
  EXPECT_EQ(QL::stateOf(far), 16 * 3 + 0b0010);
  far.distance = 40;
  EXPECT_EQ(QL::stateOf(far), 16 * 4 + 0b0010);
  // A spare member: kSpare + the rotated mask, at any distance.
  EXPECT_EQ(QL::stateOf(far, true), QL::kSpare + 0b0010);
  far.distance = 2;
  EXPECT_EQ(QL::stateOf(far, true), QL::kSpare + 0b0010);
  EXPECT_EQ(QL::stateOf(guidance(Action::kStay, 0b0101, true), true), QL::kOnSlot + 0b0101);
  // On the slot or without a path: kOnSlot + the mask as is.
  EXPECT_EQ(QL::stateOf(guidance(Action::kStay, 0b0101, true)), QL::kOnSlot + 0b0101);
  EXPECT_EQ(QL::stateOf(guidance(Action::kStay, 0b0011)), QL::kOnSlot + 0b0011);
}

TEST(QLearningPlanner, MoveOfMapsRelativeToAbsolute) {
  const ag::Guidance east = guidance(Action::kEast, 0);
  EXPECT_EQ(QL::moveOf(east, 0), Action::kStay);
  EXPECT_EQ(QL::moveOf(east, 1), Action::kEast);   // forward
  EXPECT_EQ(QL::moveOf(east, 2), Action::kSouth);  // right
  EXPECT_EQ(QL::moveOf(east, 3), Action::kWest);   // back
  EXPECT_EQ(QL::moveOf(east, 4), Action::kNorth);  // left
  const ag::Guidance west = guidance(Action::kWest, 0);
  EXPECT_EQ(QL::moveOf(west, 1), Action::kWest);
  EXPECT_EQ(QL::moveOf(west, 2), Action::kNorth);
  const ag::Guidance on_slot = guidance(Action::kStay, 0, true);  // no heading: as if facing north
  EXPECT_EQ(QL::moveOf(on_slot, 1), Action::kNorth);
  EXPECT_EQ(QL::moveOf(on_slot, 4), Action::kWest);
}

TEST(QLearningPlanner, ActionOfInvertsMoveOf) {
  for (Action first : {Action::kNorth, Action::kEast, Action::kSouth, Action::kWest, Action::kStay}) {
    const ag::Guidance g = guidance(first, 0, first == Action::kStay);
    for (int a = 0; a < QL::kActions; ++a) EXPECT_EQ(QL::actionOf(g, QL::moveOf(g, a)), a) << "action " << a;
  }
  EXPECT_EQ(QL::actionOf(guidance(Action::kWest, 0), Action::kNorth), 2);  // heading west, north is right
}

w::PlannerSettings greedySettings() {
  w::PlannerSettings s;
  s.epsilon_start = 0.0;
  s.epsilon_end = 0.0;
  s.start = "flat";
  return s;  // initial_q 10, alpha 0.1, gamma 0.9
}

// `start: shortest`: before any update, the greedy choice is the shortest-path planner's in every state:
// the path's step when free, wait when it is blocked, stay on the slot; and the way is worth more the
// less of it is left.
TEST(QLearningPlanner, ShortestStartActsAsTheShortestPathPlanner) {
  w::PlannerSettings settings = greedySettings();
  settings.start = "shortest";
  const QL::Table q = QL::shortestPathStart(settings);
  for (int state = 0; state < QL::kStates; ++state) {
    int best = 0;
    for (int a = 1; a < QL::kActions; ++a)
      if (q(state, a) > q(state, best)) best = a;
    const int expected = state < QL::kOnSlot && !(state & 1) ? 1 : 0;  // forward, else stay
    EXPECT_EQ(best, expected) << "state " << state;
  }
  // One step away: the step gains 1 − 0.01 and arrives, V(0) = −0.01 / 0.1.
  EXPECT_NEAR(q(0, 1), 0.99 + 0.9 * -0.1, 1e-12);
  EXPECT_NEAR(q(1, 1), -0.5 - 0.01 + 0.9 * q(0, 1), 1e-12);  // refused: the same state next
  EXPECT_GT(q(16, 1), q(0, 1));                              // 2-3 steps away
  QL planner(settings);
  ag::ShortestPathPlanner shortest;
  w::Rng a(3), b(3);
  for (unsigned mask = 0; mask < 16; ++mask)
    for (int distance : {1, 3, 20})
      for (Action first : {Action::kNorth, Action::kEast, Action::kSouth, Action::kWest, Action::kStay}) {
        ag::Guidance g = guidance(first, mask, first == Action::kStay);
        g.distance = first == Action::kStay ? 0 : distance;
        EXPECT_EQ(planner.decide(input(g), a), shortest.decide(input(g), b)) << "mask " << mask;
      }
}

TEST(QLearningPlanner, RewardIsAppliedAtTheNextDecision) {
  QL planner(greedySettings());
  w::Rng rng(1);
  const ag::Guidance g1 = guidance(Action::kEast, 0);        // state 0
  const ag::Guidance g2 = guidance(Action::kNorth, 0b0010);  // state 2
  const int a1 = relative(g1, planner.decide(input(g1), rng));
  ASSERT_GE(a1, 0);
  planner.reward(1.5);
  EXPECT_EQ(entriesDifferentFrom(planner.table(), 10.0), 0);  // not before the successor state is known
  const int a2 = relative(g2, planner.decide(input(g2), rng));
  ASSERT_GE(a2, 0);
  EXPECT_DOUBLE_EQ(planner.table()(0, a1), ag::qLearningUpdate(10.0, 1.5, 10.0, 0.1, 0.9));
  EXPECT_DOUBLE_EQ(planner.table()(0, a1), 10.05);
  EXPECT_EQ(entriesDifferentFrom(planner.table(), 10.0), 1);

  planner.reward(-2.0);
  // Back in state 0, whose best entry is now 10.05: 0.9*10 + 0.1*(-2 + 0.9*10.05) = 9.7045.
  const Action again = planner.decide(input(g1), rng);
  EXPECT_DOUBLE_EQ(planner.table()(2, a2), 9.7045);
  EXPECT_EQ(again, QL::moveOf(g1, a1));  // greedy: the unique best entry of state 0
}

TEST(QLearningPlanner, FinishIsATerminalUpdate) {
  QL planner(greedySettings());
  w::Rng rng(2);
  const ag::Guidance g = guidance(Action::kSouth, 0b1000);
  const int s = QL::stateOf(g);
  const int a = relative(g, planner.decide(input(g), rng));
  planner.reward(5.0);
  planner.reward(50.0);  // only one reward per decision
  planner.finish();
  EXPECT_DOUBLE_EQ(planner.table()(s, a), 9.5);  // 0.9*10 + 0.1*(5 + 0.9*0)
  EXPECT_EQ(entriesDifferentFrom(planner.table(), 10.0), 1);
  planner.finish();       // nothing pending
  planner.reward(100.0);  // no decision awaits it
  (void)planner.decide(input(g), rng);
  planner.finish();
  EXPECT_DOUBLE_EQ(planner.table()(s, a), 9.5);
  EXPECT_EQ(entriesDifferentFrom(planner.table(), 10.0), 1);
}

// A peer's move is learnt with eq. (8) at once, from its state and relative action; its successor
// situation gives max Q(s', ·), and a move that ended its role is terminal.
TEST(QLearningPlanner, LearnFromIsEquationEightOnThePeersMove) {
  QL planner(greedySettings());
  const ag::Guidance east = guidance(Action::kEast, 0);                  // state 0
  const ag::Guidance right = guidance(Action::kNorth, 0b0010);           // state 2
  planner.learnFrom({input(east), Action::kSouth, 0.99, input(right)});  // south is "right" heading east
  EXPECT_DOUBLE_EQ(planner.table()(0, 2), ag::qLearningUpdate(10.0, 0.99, 10.0, 0.1, 0.9));
  EXPECT_EQ(entriesDifferentFrom(planner.table(), 10.0), 1);
  planner.learnFrom({input(right), Action::kNorth, 5.99, std::nullopt});  // forward, and captured
  EXPECT_DOUBLE_EQ(planner.table()(2, 1), 0.9 * 10.0 + 0.1 * 5.99);
  EXPECT_EQ(entriesDifferentFrom(planner.table(), 10.0), 2);
  ag::PlannerInput spare = input(east);
  spare.spare = true;
  planner.learnFrom({spare, Action::kStay, -0.01, input(east)});
  EXPECT_DOUBLE_EQ(planner.table()(QL::kSpare, 0),
                   ag::qLearningUpdate(10.0, -0.01, planner.table().row(0).maxCoeff(), 0.1, 0.9));
}

TEST(QLearningPlanner, EpsilonDecaysPerEpisode) {
  QL planner(w::PlannerSettings{});  // start 0.2, end 0.01, decay 0.8
  EXPECT_DOUBLE_EQ(planner.epsilon(), 0.2);
  planner.startEpisode(1);
  EXPECT_DOUBLE_EQ(planner.epsilon(), 0.2);
  planner.startEpisode(2);
  EXPECT_DOUBLE_EQ(planner.epsilon(), 0.16);
  planner.startEpisode(3);
  EXPECT_DOUBLE_EQ(planner.epsilon(), 0.128);
  planner.startEpisode(14);
  EXPECT_NEAR(planner.epsilon(), 0.01099511627776, 1e-15);  // 0.2 * 0.8^13
  planner.startEpisode(15);
  EXPECT_DOUBLE_EQ(planner.epsilon(), 0.01);  // 0.2 * 0.8^14 = 0.0088 is below the floor
}

// ---- baselines -------------------------------------------------------------------------------------------

TEST(ShortestPathPlanner, FollowsTheFirstStepAndWaitsWhenBlocked) {
  ag::ShortestPathPlanner planner;
  w::Rng rng(3);
  EXPECT_EQ(planner.decide(input(guidance(Action::kEast, 0)), rng), Action::kEast);
  EXPECT_EQ(planner.decide(input(guidance(Action::kEast, 0b1101)), rng), Action::kEast);  // others blocked
  EXPECT_EQ(planner.decide(input(guidance(Action::kEast, 0b0010)), rng), Action::kStay);
  EXPECT_EQ(planner.decide(input(guidance(Action::kStay, 0, true)), rng), Action::kStay);
  EXPECT_EQ(planner.decide(input(guidance(Action::kStay, 0)), rng), Action::kStay);
}

TEST(GreedyPlanner, ReducesTheEuclideanDistance) {
  ag::GreedyPlanner planner;
  w::Rng rng(4);
  // From (2,2) to (5,3), now sqrt(10) = 3.16: north 3.61, east 2.24, south 3.00, west 4.12.
  ag::PlannerInput in{guidance(Action::kStay, 0), {2, 2}, {5, 3}};
  EXPECT_EQ(planner.decide(in, rng), Action::kEast);
  in.guidance.blocked_mask = 0b0010;
  EXPECT_EQ(planner.decide(in, rng), Action::kSouth);
  in.guidance.blocked_mask = 0b0110;
  EXPECT_EQ(planner.decide(in, rng), Action::kStay);  // north and west would go farther
  in = {guidance(Action::kStay, 0), {5, 3}, {5, 3}};
  EXPECT_EQ(planner.decide(in, rng), Action::kStay);
}

// ---- guideTowards ----------------------------------------------------------------------------------------

TEST(GuideTowards, NearTheTargetRoutesAroundAnAgent) {
  const w::Grid grid(5, 3);
  const w::Game game(grid, {pursuer(0, 0, 1), pursuer(1, 1, 1)});
  w::GeodesicDistances d(grid);
  const ag::Guidance g = ag::guideTowards(game, {0, 1}, {3, 1}, d);  // static distance 3, agent at (1,1)
  EXPECT_EQ(g.first_step, Action::kNorth);  // (0,0) (1,0) (2,0) (2,1) (3,1); north before south
  EXPECT_EQ(g.distance, 5);
  EXPECT_FALSE(g.on_target);
  EXPECT_EQ(g.blocked_mask, 0b1010u);  // east: the agent; west: outside
  // The target itself may be occupied (a slot someone else still stands on).
  const ag::Guidance onto_agent = ag::guideTowards(game, {0, 1}, {1, 1}, d);
  EXPECT_EQ(onto_agent.first_step, Action::kEast);
  EXPECT_EQ(onto_agent.distance, 1);
  // Just behind the agent: round it, 4 steps (0,0) (1,0) (2,0) (2,1) instead of 2.
  const ag::Guidance behind = ag::guideTowards(game, {0, 1}, {2, 1}, d);
  EXPECT_EQ(behind.first_step, Action::kNorth);
  EXPECT_EQ(behind.distance, 4);
}

TEST(GuideTowards, FarFromTheTargetUsesTheStaticField) {
  const w::Grid grid(12, 3);
  const w::Game game(grid, {pursuer(0, 0, 1), pursuer(1, 1, 1)});
  w::GeodesicDistances d(grid);
  const ag::Guidance g = ag::guideTowards(game, {0, 1}, {9, 1}, d);  // distance 9 > kLocalRadius
  EXPECT_EQ(g.first_step, Action::kEast);  // the only shortest step, although blocked now
  EXPECT_EQ(g.distance, 9);
  EXPECT_EQ(g.blocked_mask, 0b1010u);
  w::Rng rng(5);
  EXPECT_EQ(ag::ShortestPathPlanner{}.decide({g, {0, 1}, {9, 1}}, rng), Action::kStay);
  // Two shortest steps (east, south) towards (9,2): the free one is taken.
  EXPECT_EQ(ag::guideTowards(game, {0, 1}, {9, 2}, d).first_step, Action::kSouth);
}

TEST(GuideTowards, OnTargetAndUnreachable) {
  w::Grid grid(5, 3);
  for (int y = 0; y < 3; ++y) grid.setObstacle({2, y}, true);
  const w::Game game(grid, {pursuer(0, 0, 1)});
  w::GeodesicDistances d(grid);
  const ag::Guidance here = ag::guideTowards(game, {0, 1}, {0, 1}, d);
  EXPECT_TRUE(here.on_target);
  EXPECT_EQ(here.first_step, Action::kStay);
  EXPECT_EQ(here.distance, 0);
  const ag::Guidance cut = ag::guideTowards(game, {0, 1}, {4, 1}, d);
  EXPECT_FALSE(cut.on_target);
  EXPECT_EQ(cut.first_step, Action::kStay);
  EXPECT_EQ(cut.distance, w::GeodesicDistances::kUnreachable);
}

// ---- PursuerAgent --------------------------------------------------------------------------------------

w::PlannerSettings shortestSettings() {
  w::PlannerSettings s;
  s.kind = "shortest";
  return s;
}

TEST(PursuerAgent, WithARoleMovesToItsSlotAndCountsEveryTick) {
  const w::Grid grid(7, 7);
  w::Game game(grid, {pursuer(0, 0, 3), evader(10, 4, 3)});
  w::GeodesicDistances d(grid);
  ag::PursuerAgent agent(0, shortestSettings(), 1);
  agent.startEpisode(1);
  agent.setRole(10, {0});
  EXPECT_EQ(agent.evader(), 10);
  EXPECT_EQ(agent.planner().name(), "shortest");
  for (std::uint32_t t = 1; t <= 3; ++t) {  // the nearest slot is west of the evader, (3,3)
    const Action a = agent.decide(game, d);
    EXPECT_EQ(a, Action::kEast);
    const w::TickReport report = game.applyTick(std::vector<Action>{a, Action::kStay});
    EXPECT_DOUBLE_EQ(agent.observe(game, report, d), 1.0 - 0.01);  // one closer, tick cost
    EXPECT_EQ(agent.skills().tasks_affected, t);
    EXPECT_EQ(agent.skills().tasks_achieved, t);
  }
  EXPECT_EQ(game.agents()[0].pos, (Cell{3, 3}));
  EXPECT_EQ(agent.decide(game, d), Action::kStay);  // on the slot
  const w::TickReport report = game.applyTick(std::vector<Action>{Action::kStay, Action::kStay});
  EXPECT_DOUBLE_EQ(agent.observe(game, report, d), -0.01);
  EXPECT_EQ(agent.skills().tasks_affected, 4u);
  EXPECT_EQ(agent.skills().tasks_achieved, 4u);  // standing on the slot counts as achieved
  EXPECT_DOUBLE_EQ(agent.processingDegree(), 1.0);
}

TEST(PursuerAgent, RefusedMoveCountsAsAffectedOnly) {
  const w::Grid grid(7, 7);
  w::Game game(grid, {pursuer(1, 1, 2), pursuer(2, 0, 3), evader(10, 4, 3)});
  w::GeodesicDistances d(grid);
  ag::PursuerAgent agent(2, shortestSettings(), 1);
  agent.setRole(10, {2});
  ASSERT_EQ(agent.decide(game, d), Action::kEast);
  // Pursuer 1 (lower id) steps into (1,3) first: 2's move is refused, and the way round is 5 long.
  const w::TickReport report =
      game.applyTick(std::vector<Action>{Action::kSouth, Action::kEast, Action::kStay});
  ASSERT_EQ(report.refused, (std::vector<std::uint32_t>{2}));
  // The reward counts the static geodesic distance (3, unchanged), not the way round agents.
  EXPECT_DOUBLE_EQ(agent.observe(game, report, d), 0.0 - 0.01 - 0.5);
  EXPECT_EQ(agent.skills().tasks_affected, 1u);
  EXPECT_EQ(agent.skills().tasks_achieved, 0u);
  EXPECT_DOUBLE_EQ(agent.processingDegree(), 0.1);
}

TEST(PursuerAgent, CaptureRewardAndNoRoleAfterwards) {
  const w::Grid grid(5, 5);
  w::Game game(grid, {pursuer(1, 1, 0), pursuer(2, 0, 2), evader(10, 0, 0)});
  w::GeodesicDistances d(grid);
  ag::PursuerAgent agent(2, shortestSettings(), 1);
  agent.setRole(10, {1, 2});  // 1 keeps (1,0), 2 takes (0,1)
  const Action a = agent.decide(game, d);
  ASSERT_EQ(a, Action::kNorth);
  const w::TickReport report = game.applyTick(std::vector<Action>{Action::kStay, a, Action::kStay});
  ASSERT_EQ(report.captured, (std::vector<std::uint32_t>{10}));
  EXPECT_DOUBLE_EQ(agent.observe(game, report, d), 1.0 - 0.01 + 5.0);
  // The evader is gone: the agent stays and its counters do not move.
  EXPECT_EQ(agent.decide(game, d), Action::kStay);
  EXPECT_DOUBLE_EQ(agent.observe(game, game.applyTick(std::vector<Action>(3, Action::kStay)), d), 0.0);
  EXPECT_EQ(agent.skills().tasks_affected, 1u);
  EXPECT_EQ(agent.skills().tasks_achieved, 1u);
}

TEST(PursuerAgent, WithoutARoleStaysAndCountsNothing) {
  const w::Grid grid(7, 7);
  w::Game game(grid, {pursuer(0, 0, 3), evader(10, 4, 3)});
  w::GeodesicDistances d(grid);
  ag::PursuerAgent agent(0, shortestSettings(), 1);
  agent.setRole(ag::kNoGroup, {0});
  EXPECT_TRUE(agent.group().empty());
  for (int t = 0; t < 3; ++t) {
    EXPECT_EQ(agent.decide(game, d), Action::kStay);
    EXPECT_DOUBLE_EQ(
        agent.observe(game, game.applyTick(std::vector<Action>{Action::kStay, Action::kWest}), d), 0.0);
  }
  EXPECT_EQ(agent.skills().tasks_affected, 0u);
  EXPECT_EQ(agent.skills().tasks_achieved, 0u);
  EXPECT_DOUBLE_EQ(agent.processingDegree(), 0.1);
}

// With `experience: peers`, a pursuer learns from what its group mate did (read from the states alone):
// one eq. (8) update for the peer's move right after the tick, its own waiting for its next state.
TEST(PursuerAgent, LearnsFromAPeersMoveWithPeerExperience) {
  const w::Grid grid(7, 7);
  for (const char* experience : {"peers", "own"}) {
    w::Game game(grid, {pursuer(0, 0, 3), pursuer(1, 0, 1), evader(10, 4, 3)});
    w::GeodesicDistances d(grid);
    w::PlannerSettings learner = greedySettings();
    learner.experience = experience;
    ag::PursuerAgent agent(0, learner, 1);
    ag::PursuerAgent peer(1, shortestSettings(), 1);
    const std::vector<pursuit::coordinator::Group> coalition{{10, {0, 1}}};
    agent.setRole(10, {0, 1}, coalition);
    peer.setRole(10, {0, 1}, coalition);
    // Slots of (4,3): 0 takes the west one (3,3), 1 the north one (4,2), 5 steps away.
    const ag::Guidance seen = ag::guideTowards(game, {0, 1}, {4, 2}, d);
    const Action mine = agent.decide(game, d);
    const Action theirs = peer.decide(game, d);
    ASSERT_EQ(theirs, Action::kEast);
    const w::TickReport report = game.applyTick(std::vector<Action>{mine, theirs, Action::kStay});
    ASSERT_TRUE(report.refused.empty());
    (void)agent.observe(game, report, d);
    auto& q = dynamic_cast<const QL&>(agent.planner()).table();
    if (std::string(experience) == "own") {
      EXPECT_EQ(entriesDifferentFrom(q, 10.0), 0);  // its own update waits for its next state
      continue;
    }
    ASSERT_EQ(entriesDifferentFrom(q, 10.0), 1);
    EXPECT_DOUBLE_EQ(q(QL::stateOf(seen), QL::actionOf(seen, Action::kEast)),
                     ag::qLearningUpdate(10.0, 1.0 - 0.01, 10.0, 0.1, 0.9));
  }
}

// Four learning pursuers chase a random evader; returns every action taken and the final digest.
std::pair<std::vector<Action>, std::uint64_t> chase(std::uint64_t seed) {
  w::Grid grid(8, 8);
  grid.setObstacle({4, 4}, true);
  w::Game game(grid,
               {pursuer(0, 0, 0), pursuer(1, 7, 0), pursuer(2, 0, 7), pursuer(3, 7, 7), evader(10, 3, 3)});
  w::GeodesicDistances d(grid);
  std::vector<ag::PursuerAgent> agents;
  for (std::uint32_t id = 0; id < 4; ++id) {
    agents.emplace_back(id, w::PlannerSettings{}, seed);
    agents.back().startEpisode(1);
    agents.back().setRole(10, {0, 1, 2, 3}, {{10, {0, 1, 2, 3}}});
  }
  ag::EvaderAgent prey(10, w::EvaderPolicy{w::EvaderPolicy::Kind::kRandom, 0.0}, seed);
  std::vector<Action> all;
  for (int t = 0; t < 40 && game.activeEvaders() > 0; ++t) {
    std::vector<Action> actions;
    for (auto& a : agents) actions.push_back(a.decide(game, d));
    actions.push_back(prey.decide(game, d));
    all.insert(all.end(), actions.begin(), actions.end());
    const w::TickReport report = game.applyTick(actions);
    for (auto& a : agents) (void)a.observe(game, report, d);
  }
  return {all, game.digest()};
}

TEST(PursuerAgent, SameSeedSameDecisions) {
  const auto first = chase(5);
  EXPECT_EQ(first, chase(5));
  EXPECT_NE(first.first, chase(6).first);
}

}  // namespace
