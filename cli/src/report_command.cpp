// `pursuit report` (report_command.hpp): the runs to report on (played first with --seeds), then Table 1
// and the pictures, put together from report_parts.hpp. Calling thread only.
#include "pursuit/cli/report_command.hpp"

#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "pursuit/cli/exit_codes.hpp"
#include "pursuit/cli/sim_runs.hpp"
#include "pursuit/world/scenario.hpp"
#include "report_parts.hpp"

namespace pursuit::cli {
namespace {

using report::LoadedRun;
namespace fs = std::filesystem;

// "7-11" or "7,9,12" → the seeds; empty on a malformed list.
std::vector<std::uint64_t> parseSeeds(const std::string& text) {
  std::vector<std::uint64_t> seeds;
  std::stringstream in(text);
  for (std::string part; std::getline(in, part, ',');) {
    const auto dash = part.find('-');
    try {
      std::size_t used = 0;
      if (dash == std::string::npos) {
        seeds.push_back(std::stoull(part, &used));
        if (used != part.size()) return {};
      } else {
        const std::uint64_t a = std::stoull(part.substr(0, dash), &used);
        if (used != dash) return {};
        const std::string rest = part.substr(dash + 1);
        const std::uint64_t b = std::stoull(rest, &used);
        if (used != rest.size() || b < a || b - a > 1000) return {};
        for (std::uint64_t s = a; s <= b; ++s) seeds.push_back(s);
      }
    } catch (const std::exception&) {
      return {};
    }
  }
  return seeds;
}

// Plays the paper's pairing (yamam with the scenario's planner, agr with shortest) for each seed, into
// OUT/runs/seed-S/METHOD/; the folders of the seeds.
Result<std::vector<std::string>> playSeeds(const ReportOptions& o, const std::vector<std::uint64_t>& seeds) {
  auto loaded = world::loadScenarioFile(o.scenario);
  if (!loaded) return loaded.error();
  MethodRunsOptions plan;
  plan.methods = {"yamam", "agr"};
  plan.episodes = o.episodes;
  plan.on_written = [&](const SimOptions& played, const world::Scenario& scenario) {
    if (!o.quiet)
      std::cerr << "report: seed " << played.seed << ", " << played.coalition << " + "
                << scenario.planner.kind << " played\n";
  };
  std::vector<std::string> dirs;
  for (std::uint64_t seed : seeds) {
    plan.seed = seed;
    plan.out = fs::path(o.out) / "runs" / ("seed-" + std::to_string(seed));
    if (const MethodRuns played = playMethodRuns(loaded.value(), plan); !played.status)
      return played.status.error();
    dirs.push_back(plan.out.string());
  }
  return dirs;
}

// The run folders: --run's, then those --seeds plays.
Result<std::vector<std::string>> runFolders(const ReportOptions& o) {
  std::vector<std::string> dirs = o.runs;
  if (!o.seeds.empty()) {
    const auto seeds = parseSeeds(o.seeds);
    if (seeds.empty())
      return Error{"--seeds '" + o.seeds + "': expected A-B or A,B,C (non-negative integers)"};
    if (o.scenario.empty() || o.out.empty())
      return Error{"--seeds plays the runs first: it needs --scenario and --out"};
    auto played = playSeeds(o, seeds);
    if (!played) return played.error();
    dirs.insert(dirs.end(), played.value().begin(), played.value().end());
  }
  if (dirs.empty()) return Error{"nothing to report: give --run DIR (or --seeds with --scenario)"};
  return dirs;
}

// The report's folder (--out, or the first run's), its data/ made.
Result<fs::path> reportFolder(const ReportOptions& o, const std::string& first_run) {
  const fs::path out = o.out.empty() ? fs::path(first_run) : fs::path(o.out);
  if (out.string().find('\'') != std::string::npos)
    return Error{"--out '" + out.string() + "': a folder name with a quote cannot be passed to gnuplot"};
  std::error_code ec;
  fs::create_directories(out / "data", ec);
  if (ec) return Error{"--out '" + out.string() + "': cannot create the folder: " + ec.message()};
  return out;
}

// The runs of one report must play one scenario.
Status oneScenario(const std::vector<LoadedRun>& runs) {
  for (const LoadedRun& r : runs)
    for (const LoadedRun& other : runs)
      if (r.run.scenario != other.run.scenario)
        return Error{"the runs play different scenarios ('" + r.run.scenario + "' in " + r.dir.string() +
                     ", '" + other.run.scenario + "' in " + other.dir.string() + ")"};
  return {};
}

// OUT/table1.md, the same on stdout; unless quiet, what was written on stderr.
void writeTable(const fs::path& out, const std::vector<LoadedRun>& runs,
                const std::vector<std::string>& pictures, bool quiet) {
  const std::string table = report::table1Markdown(runs);
  std::ofstream(out / "table1.md") << table;
  std::cout << table;
  if (quiet) return;
  std::cerr << "report: wrote " << (out / "table1.md").string();
  for (const std::string& w : pictures) std::cerr << ", " << w;
  std::cerr << "\n";
}

int fail(const Error& error, int exit_code) {
  std::cerr << "pursuit report: " << error.message << "\n";
  return exit_code;
}

// `report --scaling FILE`: OUT/scaling.png (OUT: --out, or the file's folder) and its data under OUT/data;
// unless quiet, the cases not measured and what was written on stderr.
int runScalingReport(const ReportOptions& o) {
  if (!o.runs.empty() || !o.seeds.empty())
    return fail(Error{"--scaling draws the scaling curve alone: give it without --run and --seeds"},
                kUsageError);
  const auto scaling = report::readScaling(o.scaling);
  if (!scaling) return fail(scaling.error(), kUsageError);
  const std::string first =
      fs::path(o.scaling).parent_path().empty() ? "." : fs::path(o.scaling).parent_path().string();
  const auto out = reportFolder(o, first);
  if (!out) return fail(out.error(), kUsageError);
  report::writeScalingData(scaling.value(), fs::absolute(out.value() / "data"));
  const auto png = report::drawScaling(scaling.value(), out.value(), o.scaling);
  if (!png) return fail(png.error(), 1);
  if (o.quiet) return 0;
  for (const std::string& c : scaling.value().unmeasured) std::cerr << "report: not plotted: " << c << "\n";
  std::cerr << "report: wrote " << png.value() << "\n";
  return 0;
}

}  // namespace

int runReportCommand(const ReportOptions& o) {
  if (!o.scaling.empty()) return runScalingReport(o);
  const auto dirs = runFolders(o);
  if (!dirs) return fail(dirs.error(), kUsageError);
  const auto runs = report::loadRuns(dirs.value(), o.episode);
  if (!runs) return fail(runs.error(), kUsageError);
  const auto out = reportFolder(o, dirs.value().front());
  if (!out) return fail(out.error(), kUsageError);
  if (const Status same = oneScenario(runs.value()); !same) return fail(same.error(), kUsageError);
  const fs::path data = fs::absolute(out.value() / "data");
  report::writeCurveData(runs.value(), data);
  const auto grid = report::writeGridData(o.scenario, o.episode, runs.value().front(), data);
  if (!grid) return fail(grid.error(), kUsageError);
  const auto pictures = report::drawPictures(runs.value(), out.value(), o.episode, grid.value());
  if (!pictures) return fail(pictures.error(), 1);
  writeTable(out.value(), runs.value(), pictures.value(), o.quiet);
  return 0;
}

}  // namespace pursuit::cli
