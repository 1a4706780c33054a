// `pursuit solve` input: every kind of bad instance is refused with a message naming the field.
#include "pursuit/cli/solve_command.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

namespace cli = pursuit::cli;

namespace {

std::string fixture() {
  std::ifstream in(std::string(PURSUIT_SOURCE_DIR) + "/tests/fixtures/worked_example.json");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

nlohmann::json base() { return nlohmann::json::parse(fixture()); }

void expectRefused(const nlohmann::json& doc, const std::string& needle) {
  const auto parsed = cli::parseCoalitionProblem(doc.dump());
  ASSERT_FALSE(parsed.ok()) << "accepted: " << doc.dump();
  EXPECT_NE(parsed.error().message.find(needle), std::string::npos) << parsed.error().message;
}

}  // namespace

TEST(SolveInput, AcceptsTheContractExample) {
  const auto parsed = cli::parseCoalitionProblem(fixture());
  ASSERT_TRUE(parsed.ok()) << parsed.error().message;
  EXPECT_EQ(parsed.value().pursuers.size(), 10u);
  EXPECT_EQ(parsed.value().tying.size(), 1u);
}

TEST(SolveInput, WeightsAndTyingAreOptional) {
  auto doc = base();
  doc.erase("weights");
  doc.erase("tying");
  const auto parsed = cli::parseCoalitionProblem(doc.dump());
  ASSERT_TRUE(parsed.ok()) << parsed.error().message;
  EXPECT_EQ(parsed.value().weights.sum(), 3.0);
  EXPECT_TRUE(parsed.value().tying.empty());
}

TEST(SolveInput, RequiredAboveWhatIsLeftIsNotAnError) {
  auto doc = base();
  doc.erase("tying");
  doc["evaders"][1]["required"] = 7;
  EXPECT_TRUE(cli::parseCoalitionProblem(doc.dump()).ok());
}

// Found by tests/fuzz (regressions/solve): nlohmann::json throws out_of_range, not parse_error, for a number
// that overflows a double, and the solve command ended in std::terminate.
TEST(SolveInput, ANumberTooLargeForADoubleIsAnErrorNotACrash) {
  const auto parsed = cli::parseCoalitionProblem(R"({"grid": {"width": 1e999, "height": 8}})");
  ASSERT_FALSE(parsed.ok());
  EXPECT_NE(parsed.error().message.find("input is not JSON"), std::string::npos) << parsed.error().message;
}

// The grids of scenarios: up to 1048576 cells, sides up to 32768 (the wire's largest map).
TEST(SolveInput, TheGridBoundIsTheScenarios) {
  auto sized = [](int w, int h) {
    auto doc = base();
    doc["grid"] = {{"width", w}, {"height", h}};
    return doc;
  };
  EXPECT_TRUE(cli::parseCoalitionProblem(sized(1024, 1024).dump()));
  expectRefused(sized(1024, 1025), "grid: 1024x1025 has more than 1048576 cells");
  expectRefused(sized(32769, 1), "grid.width: 32769 is out of range");
  expectRefused(sized(80, 0), "grid.height: 0 is out of range");
}

TEST(SolveInput, RefusesBadInstances) {
  EXPECT_FALSE(cli::parseCoalitionProblem("{not json").ok());
  EXPECT_NE(cli::parseCoalitionProblem("{not json").error().message.find("not JSON"), std::string::npos);
  expectRefused(nlohmann::json::array(), "expected a JSON object");
  auto doc = base();
  doc.erase("grid");
  expectRefused(doc, "grid: missing");
  doc = base();
  doc["grid"].erase("width");
  expectRefused(doc, "grid.width: missing");
  doc = base();
  doc.erase("pursuers");
  expectRefused(doc, "pursuers: missing");
  doc = base();
  doc["pursuers"][2].erase("tasks_affected");
  expectRefused(doc, "pursuers[2].tasks_affected: missing");
  doc = base();
  doc["pursuers"][4]["id"] = 0;
  expectRefused(doc, "pursuers[4].id: duplicate id 0");
  doc = base();
  doc["pursuers"][1]["tasks_achieved"] = -1;
  expectRefused(doc, "pursuers[1].tasks_achieved: -1 is negative");
  doc = base();
  doc["pursuers"][0]["tasks_achieved"] = 5;
  expectRefused(doc, "pursuers[0].tasks_achieved: 5 exceeds tasks_affected 4");
  doc = base();
  doc["pursuers"][3]["x"] = 80;
  expectRefused(doc, "pursuers[3]: position (80, 0) is off the grid");
  doc = base();
  doc["evaders"][0]["y"] = -2;
  expectRefused(doc, "evaders[0]: position (15, -2) is off the grid");
  doc = base();
  doc["evaders"][0]["x"] = "15";
  expectRefused(doc, "evaders[0].x: expected an integer");
  doc = base();
  doc["tying"][0]["pursuers"] = {5, 6, 7};
  expectRefused(doc, "tying[0].pursuers: 3 members, evader 1 requires 4");
  doc = base();
  doc["tying"][0]["pursuers"] = {5, 6, 7, 11};
  expectRefused(doc, "unknown pursuer id 11");
  doc = base();
  doc["tying"][0]["evader"] = 4;
  expectRefused(doc, "tying[0].evader: unknown evader id 4");
  doc = base();
  doc["tying"][0]["value"] = 1.01;
  expectRefused(doc, "tying[0].value: must be in [0, 1]");
  doc = base();
  doc["tying"][0]["value"] = -0.5;
  expectRefused(doc, "tying[0].value");
  doc = base();
  doc["weights"]["dist"] = "one";
  expectRefused(doc, "weights.dist: expected a number");
}
