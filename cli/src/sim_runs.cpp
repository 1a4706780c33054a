// One run per method, played in process and written (sim_runs.hpp). Calling thread only.
#include "pursuit/cli/sim_runs.hpp"

#include <chrono>
#include <fstream>
#include <iostream>
#include <optional>
#include <sstream>

#include "pursuit/cli/files.hpp"
#include "pursuit/cli/process_commands.hpp"
#include "pursuit/cli/progress.hpp"

namespace pursuit::cli {
namespace {

std::filesystem::path folderOf(const MethodRunsOptions& o, const std::string& method) {
  if (o.out.empty()) return {};
  return o.methods.size() == 1 ? o.out : o.out / method;
}

// A "Vm...:" field of /proc/self/status in KiB (VmRSS: resident now, VmHWM: the peak); nullopt off Linux.
std::optional<std::uint64_t> statusKib(const std::string& field) {
  std::ifstream status("/proc/self/status");
  for (std::string line; std::getline(status, line);)
    if (line.rfind(field + ":", 0) == 0) {
      std::istringstream value(line.substr(field.size() + 1));
      std::uint64_t kib = 0;
      if (value >> kib) return kib;
    }
  return std::nullopt;
}

// " vm_rss_kib=R vm_hwm_kib=H", each field only when /proc/self/status has it.
std::string memoryFields(bool with_rss) {
  std::string text;
  if (auto rss = statusKib("VmRSS"); rss && with_rss) text += " vm_rss_kib=" + std::to_string(*rss);
  if (auto hwm = statusKib("VmHWM")) text += " vm_hwm_kib=" + std::to_string(*hwm);
  return text;
}

double perSecond(double count, double seconds) { return seconds > 0 ? count / seconds : 0; }

// The `sim --timing` line of a finished run: one line of key=value fields after "timing: LABEL:".
std::string timingLine(const std::string& label, const Simulator& simulator) {
  const SimTiming& t = simulator.timing();
  std::uint64_t captured = 0, evaders = 0;
  for (const EpisodeRecord& e : simulator.result().episodes) {
    captured += e.captured;
    evaders += e.capture_times.size();
  }
  std::ostringstream line;
  line << "timing: " << label << ": episodes=" << simulator.result().episodes.size()
       << " captured=" << captured << "/" << evaders << " ticks=" << t.ticks
       << " agent_steps=" << t.agent_steps << " seconds=" << t.seconds
       << " agent_steps_per_s=" << perSecond(static_cast<double>(t.agent_steps), t.seconds)
       << " ticks_per_s=" << perSecond(static_cast<double>(t.ticks), t.seconds)
       << " agreement_seconds=" << t.agreement_seconds
       << " agreement_share=" << (t.seconds > 0 ? t.agreement_seconds / t.seconds : 0)
       << " epochs=" << t.epochs << " max_epoch_agreement_seconds=" << t.max_epoch_agreement_seconds
       << memoryFields(false);
  return line.str();
}

// Every episode of the run of `label` ("METHOD + PLANNER"), its progress on stderr unless `quiet`; with
// TimingLines::kPerEpisode a "timing:" line after each (its ticks and seconds, the RSS and the peak RSS
// then).
Status playEpisodes(Simulator& simulator, const std::string& label, std::uint32_t episodes, bool quiet,
                    TimingLines timing) {
  using Clock = std::chrono::steady_clock;
  Progress progress("sim " + label, episodes, std::cerr, {quiet, stderrIsTerminal()}, Clock::now());
  std::uint64_t ticks = 0;
  for (std::uint32_t e = 1; e <= episodes; ++e) {
    const double seconds_before = simulator.timing().seconds;
    if (Status played = simulator.playEpisode(); !played) {
      progress.finish(e - 1, ticks, Clock::now());  // ends the line redrawn on a terminal
      return played;
    }
    const std::uint32_t played_ticks = simulator.result().episodes.back().ticks;
    ticks += played_ticks;
    progress.update(e, e, played_ticks, ticks, Clock::now());
    if (timing == TimingLines::kPerEpisode)
      std::cerr << "timing: " << label << ": episode=" << e << " ticks=" << played_ticks
                << " seconds=" << simulator.timing().seconds - seconds_before << memoryFields(true) << "\n";
  }
  progress.finish(episodes, ticks, Clock::now());
  return {};
}

}  // namespace

MethodRuns playMethodRuns(const world::Scenario& base, const MethodRunsOptions& o) {
  MethodRuns done;
  for (const std::string& method : o.methods) {
    world::Scenario scenario = base;
    scenario.planner.kind = plannerFor(method, base.planner.kind, o.planner, o.agr_planner);
    const SimOptions options{method, o.episodes, o.seed, o.random_spawn};
    OutputFiles files(folderOf(o, method));
    if (done.status = files.open(); !done.status) return done;
    if (o.on_start) o.on_start(options, scenario);
    Simulator simulator(scenario, options, files.trace());
    const std::string label = method + " + " + scenario.planner.kind;
    if (done.status = playEpisodes(simulator, label, options.episodes, o.quiet, o.timing); !done.status)
      return done;
    if (o.timing != TimingLines::kNone) std::cerr << timingLine(label, simulator) << "\n";
    if (done.status = files.finish(toJson(simulator.result())); !done.status) {
      done.unwritten = true;
      return done;
    }
    done.runs.push_back(simulator.result());
    if (o.on_written) o.on_written(options, scenario);
  }
  return done;
}

}  // namespace pursuit::cli
