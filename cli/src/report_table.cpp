// `pursuit report`: Table 1 of the runs, beside the paper's values (report_parts.hpp). Calling thread only.
#include <algorithm>
#include <cstdio>
#include <map>
#include <sstream>

#include "report_parts.hpp"

namespace pursuit::cli::report {
namespace {

std::string percent(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.2f %%", 100.0 * v);
  return b;
}

// One row per group: the means over its runs, the band of the mean capture time when there are several.
void measuredRows(std::ostream& md, const std::vector<Group>& groups,
                  std::map<std::string, double>& capture_of) {
  for (const auto& [name, members] : groups) {
    std::vector<double> capture, median, captured, omega, utility;
    std::string seeds;
    for (const LoadedRun* r : members) {
      const Summary s = summarize(r->run);
      capture.push_back(s.mean_capture_time);
      median.push_back(s.median_capture_time);
      captured.push_back(s.capture_rate);
      omega.push_back(s.mean_omega);
      utility.push_back(s.mean_evader_utility);
      seeds += (seeds.empty() ? "" : ", ") + std::to_string(r->run.seed);
    }
    const Band c = bandOf(capture);
    capture_of[members.front()->run.coalition] = c.mean;
    md << "| " << name << " | " << members.size() << " (" << seeds << ") | " << fixed(c.mean, 1) << " | "
       << (c.n > 1 ? fixed(std::max(0.0, c.mean - c.half), 1) + "–" + fixed(c.mean + c.half, 1)
                   : std::string("—"))
       << " | " << fixed(bandOf(median).mean, 1) << " | " << percent(bandOf(captured).mean) << " | "
       << fixed(bandOf(omega).mean, 3) << " | " << percent(bandOf(utility).mean) << " |\n";
  }
}

}  // namespace

std::string fixed(double v, int digits) {
  char b[32];
  std::snprintf(b, sizeof b, "%.*f", digits, v);
  return b;
}

std::string table1Markdown(const std::vector<LoadedRun>& runs) {
  const auto groups = grouped(runs);
  std::ostringstream md;
  const RunResult& first = runs.front().run;
  md << "# Table 1: " << first.scenario << ", spawn " << first.spawn << ", " << first.episodes.size()
     << " episodes per run\n\n"
     << "| method + planner | runs (seeds) | mean capture time (ticks) | 95 % band over the runs | median | "
        "captured | mean Ω | evader utility |\n|---|---|---|---|---|---|---|---|\n";
  std::map<std::string, double> capture_of;  // coalition → its mean capture time
  measuredRows(md, groups, capture_of);
  for (const auto& p : runtime::paperTable1())
    md << "| " << p.label << " | 40 episodes | " << fixed(p.capture_time, 3) << " | | | | "
       << fixed(p.omega, 2) << " | " << fixed(p.evader_utility_percent, 2) << " % |\n";
  const double paper_ratio = runtime::paperTable1()[1].capture_time / runtime::paperTable1()[0].capture_time;
  if (capture_of.count("yamam") && capture_of.count("agr") && capture_of["agr"] > 0)
    md << "\nCapture-time ratio yamam/agr: " << fixed(capture_of["yamam"] / capture_of["agr"], 3)
       << " (the paper's " << fixed(paper_ratio, 3) << ").\n";
  md << "\nMean capture time: over every evader of every episode, an evader not captured counting the "
        "episode's "
        "limit; with several runs, the mean of the runs' means and Student's 95 % interval of it.\n";
  return md.str();
}

}  // namespace pursuit::cli::report
