// The command line of the `pursuit` executable (command_line.hpp): the options of every subcommand, their
// help texts and the values they accept. main's thread only.
#include "command_line.hpp"

#include <algorithm>

#include "pursuit/dds/dds_bus.hpp"

namespace pursuit::cli {
namespace {

// What every command that takes a method, a planner or a spawn accepts (world/ and agents/ know the same).
const std::vector<std::string> kMethods = {"yamam", "agr"};
const std::vector<std::string> kPlanners = {"qlearning", "shortest", "greedy"};
const std::vector<std::string> kSpawns = {"scenario", "random"};

// The scenario (required) and the number of episodes, of `sim`, `world` and `launch`.
void addRunOptions(CLI::App* command, std::string& scenario, std::uint32_t& episodes) {
  command->add_option("--scenario", scenario, "Scenario YAML file")->required();
  command->add_option("--episodes", episodes, "Number of episodes")->check(CLI::Range(1u, 1000000u));
}

void addDomainOption(CLI::App* command, int& domain) {
  command->add_option("--domain", domain, "DDS domain id (0..231)")->check(CLI::Range(0, 231));
}

// A duration in milliseconds and the range it may take.
struct MillisecondsOption {
  const char* name;
  std::uint32_t min, max;
};
// The world's, whether given to `world` or passed on to it by `launch`: launch accepts what its world does.
constexpr MillisecondsOption kWorldStartupMs{"--startup-ms", 100, 3600000};
constexpr MillisecondsOption kMinTickMs{"--min-tick-ms", 0, 60000};

void addMillisecondsOption(CLI::App* command, const MillisecondsOption& option, std::uint32_t& ms,
                           const std::string& help) {
  command->add_option(option.name, ms, help)->check(CLI::Range(option.min, option.max));
}

void addLeaseOption(CLI::App* command, Liveness& l) {
  command->add_option("--lease-ms", l.lease_ms, "A peer whose last heartbeat is older than this is lost")
      ->check(CLI::Range(20u, 600000u));
}

void addLivenessOptions(CLI::App* command, Liveness& l) {
  command->add_option("--heartbeat-ms", l.heartbeat_ms, "Period of the agents' AgentStatus heartbeats")
      ->check(CLI::Range(10u, 60000u));
  addLeaseOption(command, l);
}

// DESIGN §7: an agent that gets no map within --startup-ms, or then hears no world state for
// --world-timeout-ms, exits 3, for a supervisor to restart it.
void addWorldTimeoutOptions(CLI::App* command, std::uint32_t& startup_ms, std::uint32_t& world_timeout_ms) {
  command
      ->add_option("--startup-ms", startup_ms,
                   "Exit with status 3 when the world's map has not come after this long (no world on the "
                   "domain, or this host cannot reach it); 0: wait for ever")
      ->check(CLI::Range(0u, 3600000u));
  command
      ->add_option(
          "--world-timeout-ms", world_timeout_ms,
          "Once the map has come, exit with status 3 after this long without any world state (the "
          "world stopped), so that a supervisor can restart the agent; 0: never. Keep it longer than "
          "the world's --intent-timeout-ms")
      ->check(CLI::Range(0u, 3600000u));
}

// The world's, whether given to `world` or passed on to it by `launch` (WorldOptions::observers).
void addObserversOption(CLI::App* command, std::uint32_t& observers) {
  command
      ->add_option("--observers", observers,
                   "Begin the run only once this many observers (pursuit record or view, or any other "
                   "reader of the world's map and state) are matched on the domain, beside the agents, so "
                   "that they get every state from the first; refused at --startup-ms without them. 0: "
                   "wait for none (an observer matched after the run began misses the states before)")
      ->check(CLI::Range(0u, 64u));
}

// cli::Progress on stderr, or not.
void addQuietOption(CLI::App* command, bool& quiet) {
  command->add_flag(
      "--quiet", quiet,
      "No progress on stderr (otherwise a line redrawn in place on a terminal, a line every 10 s "
      "when stderr is a file or a pipe)");
}

// How this process reaches its peers (README, "Run across machines"); the built vendor's configuration.
void addNetworkOptions(CLI::App* command, pursuit::dds::NetworkOptions& n) {
  command->add_option(
      "--dds-profile", n.profile,
      "DDS XML profile of the built vendor (config/fastdds/*.xml or config/cyclonedds/*.xml); "
      "the options below apply on top of it");
  command
      ->add_option(
          "--peers", n.peers,
          "Unicast discovery through these hosts (names or IPv4 addresses, comma-separated; list every "
          "host of the run, this one included); no multicast")
      ->delimiter(',');
  command->add_option("--interface", n.interface_name,
                      "Network interface for DDS, by name or IPv4 address (default: the vendor's choice)");
  command->add_option(
      "--discovery-server", n.discovery_server,
      "HOST:PORT of a Fast DDS discovery server, id 0 (start one with `fastdds discovery -i 0 -l "
      "ADDRESS -p PORT`); Fast DDS builds only");
}

// DDS Security (docs/security.md): the certificates, keys and signed documents of scripts/make-certs.sh.
void addSecureOption(CLI::App* command, std::string& dir) {
  command->add_option("--secure", dir,
                      "DDS Security: authenticate, encrypt and check permissions with the folder made by "
                      "scripts/make-certs.sh (every process of the run needs it; docs/security.md)");
}

}  // namespace

// `sim`: the world and every agent in this process.
CLI::App* addSimCommand(CLI::App& app, SimArgs& sim) {
  CLI::App* sim_cmd = app.add_subcommand("sim", "Run the world and every agent in this process");
  addRunOptions(sim_cmd, sim.scenario, sim.episodes);
  sim_cmd
      ->add_option("--coalition", sim.coalitions,
                   "yamam or agr (default: the scenario's); 'yamam,agr' runs both with the same seeds")
      ->delimiter(',')
      ->check(CLI::IsMember(kMethods));
  sim_cmd
      ->add_option("--planner", sim.planner,
                   "qlearning, shortest or greedy, for every method (default: YAMAM the scenario's, AGR "
                   "--agr-planner's)")
      ->check(CLI::IsMember(kPlanners));
  sim_cmd
      ->add_option(
          "--agr-planner", sim.agr_planner,
          "AGR's planner (default: shortest, the paper's MDP planner for AGR, unless --planner is given)")
      ->check(CLI::IsMember(kPlanners));
  sim_cmd->add_option("--seed", sim.seed, "Run seed (default: the scenario's)");
  sim_cmd
      ->add_option("--spawn", sim.spawn,
                   "scenario: the fixed start cells; random: seeded random cells per episode")
      ->check(CLI::IsMember(kSpawns));
  sim_cmd->add_option("--out", sim.out,
                      "Folder for results.json and trace.jsonl (one subfolder per method when several)");
  addQuietOption(sim_cmd, sim.quiet);
  sim_cmd->add_flag_callback(
      "--timing", [&sim] { sim.timing = std::max(sim.timing, TimingLines::kPerRun); },
      "After each method's run, one line on stderr: 'timing: METHOD + PLANNER: episodes=E captured=C/N "
      "ticks=T agent_steps=S seconds=W agent_steps_per_s=R ticks_per_s=Q agreement_seconds=A "
      "agreement_share=F vm_hwm_kib=M' (W: wall seconds of the episodes; A: of them, handling the "
      "agreement's messages; agent_steps: intents applied; M: the process's peak RSS so far)");
  sim_cmd->add_flag_callback(
      "--timing-episodes", [&sim] { sim.timing = TimingLines::kPerEpisode; },
      "--timing, and after each episode 'timing: METHOD + PLANNER: episode=K ticks=T seconds=W "
      "vm_rss_kib=R vm_hwm_kib=M' (RSS now and peak, from /proc/self/status)");
  return sim_cmd;
}

// `report`: Table 1 and the figures of runs.
CLI::App* addReportCommand(CLI::App& app, ReportOptions& report) {
  CLI::App* report_cmd = app.add_subcommand(
      "report",
      "Table 1 (table1.md) and PNG plots (Figures 4-7, the grid with one episode's trajectories) of runs");
  report_cmd
      ->add_option(
          "--run", report.runs,
          "A run's folder (results.json, trace.jsonl), or one whose subfolders are runs (sim --coalition "
          "yamam,agr --out DIR); repeat it for several seeds: the curves are then their mean with a "
          "95 % band")
      ->check(CLI::ExistingDirectory);
  report_cmd->add_option("--out", report.out,
                         "Folder for table1.md and the PNG files (default: the first --run)");
  report_cmd
      ->add_option("--scenario", report.scenario,
                   "Scenario YAML file: the obstacles of the grid picture, and the scenario --seeds plays")
      ->check(CLI::ExistingFile);
  report_cmd->add_option(
      "--seeds", report.seeds,
      "A-B or A,B,...: first play the paper's pairing (yamam with the scenario's planner, agr with "
      "shortest) with `sim` for each seed, into OUT/runs/seed-S/, then report on them");
  report_cmd->add_option("--episodes", report.episodes, "Episodes per run, with --seeds")
      ->check(CLI::Range(1u, 100000u));
  report_cmd->add_option("--episode", report.episode, "The episode drawn on the grid (of the first run)")
      ->check(CLI::Range(1u, 1000000u));
  report_cmd->add_option("--scaling", report.scaling,
                         "Draw only OUT/scaling.png (default OUT: the file's folder): agent-steps/s against "
                         "agents, one line per grid and planner, from this data file of bench/scale.sh");
  report_cmd->add_flag("--quiet", report.quiet,
                       "Only table1.md on stdout, nothing on stderr unless it fails");
  return report_cmd;
}

// `solve`: one coalition instance, JSON in and out.
CLI::App* addSolveCommand(CLI::App& app, SolveOptions& solve) {
  CLI::App* solve_cmd = app.add_subcommand("solve", "Solve one coalition instance: JSON in, JSON out");
  solve_cmd->add_option("--solver", solve.solver, "exact, enumerate or agr")
      ->check(CLI::IsMember({"exact", "enumerate", "agr"}));
  solve_cmd->add_option("--input", solve.input, "Instance file, or - for standard input");
  solve_cmd->add_option("--repeat", solve.repeat, "Solve K times and report the mean time")
      ->check(CLI::Range(1u, 100000000u));
  solve_cmd
      ->add_option("--max-coalitions", solve.max_coalitions,
                   "enumerate refuses instances with more coalitions")
      ->check(CLI::PositiveNumber);
  return solve_cmd;
}

// `world`: the lockstep referee as a DDS process.
CLI::App* addWorldCommand(CLI::App& app, WorldArgs& world) {
  CLI::App* world_cmd = app.add_subcommand("world", "Run the world (the lockstep referee) as a DDS process");
  addRunOptions(world_cmd, world.scenario, world.episodes);
  world_cmd->add_option("--seed", world.seed, "Run seed (default: the scenario's)");
  world_cmd->add_option("--spawn", world.spawn, "scenario or random")->check(CLI::IsMember(kSpawns));
  world_cmd
      ->add_option("--coalition", world.coalition,
                   "yamam or agr, as the agents run it (recorded in results.json)")
      ->check(CLI::IsMember(kMethods));
  world_cmd
      ->add_option("--planner", world.planner,
                   "qlearning, shortest or greedy (default: the scenario's); announced with the map, the "
                   "agents take it")
      ->check(CLI::IsMember(kPlanners));
  addDomainOption(world_cmd, world.domain);
  world_cmd->add_option("--out", world.out, "Folder for results.json and trace.jsonl");
  world_cmd
      ->add_option("--intent-timeout-ms", world.intent_timeout_ms,
                   "A missing intent counts as stay after this")
      ->check(CLI::Range(1u, 600000u));
  addMillisecondsOption(
      world_cmd, kWorldStartupMs, world.startup_ms,
      "How long to wait for every agent to join and every pursuer to hear every other; then the "
      "run is refused (exit 1), naming who cannot reach whom");
  addMillisecondsOption(
      world_cmd, kMinTickMs, world.min_tick_ms,
      "Pace the run: publish each state no sooner than this after the previous one (to watch it "
      "live, or for tests); 0: as fast as the agents answer");
  addObserversOption(world_cmd, world.observers);
  addQuietOption(world_cmd, world.quiet);
  addLeaseOption(world_cmd, world.liveness);
  addNetworkOptions(world_cmd, world.network);
  addSecureOption(world_cmd, world.secure);
  world_cmd
      ->add_option("--begun-fd", world.begun_fd,
                   "For launch: a descriptor told when the first episode begins")
      ->check(CLI::Range(0, 1 << 20))
      ->group("");  // hidden: an interface between launch and its world
  return world_cmd;
}

// `agent`: one pursuer or evader as a DDS process.
CLI::App* addAgentCommand(CLI::App& app, AgentArgs& agent) {
  CLI::App* agent_cmd = app.add_subcommand("agent", "Run one agent (pursuer or evader) as a DDS process");
  agent_cmd->add_option("--role", agent.role, "pursuer or evader")
      ->required()
      ->check(CLI::IsMember({"pursuer", "evader"}));
  agent_cmd
      ->add_option("--id", agent.id,
                   "The agent's id in the scenario, or 'auto': a free id of its role, claimed over DDS (ties "
                   "resolved by a random nonce, no allocator)")
      ->required();
  agent_cmd->add_option("--scenario", agent.scenario, "Scenario YAML file")->required();
  addDomainOption(agent_cmd, agent.domain);
  agent_cmd->add_option("--seed", agent.seed, "Run seed (default: the world's, announced with its map)");
  agent_cmd
      ->add_option("--coalition", agent.coalition,
                   "yamam or agr (default: the world's; a different one refuses to join)")
      ->check(CLI::IsMember(kMethods));
  agent_cmd
      ->add_option("--planner", agent.planner,
                   "qlearning, shortest or greedy (default: the world's; a different one refuses to join)")
      ->check(CLI::IsMember(kPlanners));
  addLivenessOptions(agent_cmd, agent.liveness);
  addWorldTimeoutOptions(agent_cmd, agent.startup_ms, agent.world_timeout_ms);
  addNetworkOptions(agent_cmd, agent.network);
  addSecureOption(agent_cmd, agent.secure);
  agent_cmd->footer(
      "Exit status: 0 the run is over; 1 the world refused the run, another process plays this id, or DDS "
      "did "
      "not start; 2 bad arguments, or the agent refused to join (its scenario or flags differ from the "
      "world's); "
      "3 no world map within --startup-ms, or no world state for --world-timeout-ms (a supervisor may "
      "restart it); 130 stopped by SIGINT/SIGTERM.");
  return agent_cmd;
}

// `launch`: the world and one process per agent, supervised.
CLI::App* addLaunchCommand(CLI::App& app, LaunchArgs& launch, std::string& restart) {
  CLI::App* launch_cmd =
      app.add_subcommand("launch", "Start the world and one process per agent, show progress, print Table 1");
  addRunOptions(launch_cmd, launch.scenario, launch.episodes);
  launch_cmd->add_option("--seed", launch.seed, "Run seed (default: the scenario's)");
  launch_cmd->add_option("--coalition", launch.coalition, "yamam or agr (default: the scenario's)")
      ->check(CLI::IsMember(kMethods));
  launch_cmd
      ->add_option("--planner", launch.planner,
                   "qlearning, shortest or greedy (default: YAMAM the scenario's, AGR --agr-planner's)")
      ->check(CLI::IsMember(kPlanners));
  launch_cmd
      ->add_option("--agr-planner", launch.agr_planner,
                   "AGR's planner (default: shortest, the paper's MDP planner for AGR, unless --planner is "
                   "given)")
      ->check(CLI::IsMember(kPlanners));
  launch_cmd->add_option("--spawn", launch.spawn, "scenario or random")->check(CLI::IsMember(kSpawns));
  addDomainOption(launch_cmd, launch.domain);
  launch_cmd->add_option("--out", launch.out, "Folder for results.json and trace.jsonl (default out/launch)");
  launch_cmd->add_option(
      "--agent-exe", launch.agent_exes,
      "[odd=|even=|ID,ID=]PATH: run those agents (all without a selector) from another build");
  launch_cmd->add_option("--timeout", launch.timeout_s,
                         "Stop everything and fail after this many seconds (0: never)");
  launch_cmd->add_flag("--quiet", launch.quiet, "No progress on stderr (the world's is passed --quiet)");
  launch_cmd->add_option(
      "--restart", restart,
      "When an agent's process dies during the run (exits non-zero or is killed): 'no': say so "
      "and go on without it (the world declares it lost; results.json lost[]; before the run began, "
      "the world refuses the run at --startup-ms instead); 'on-failure[:N]': "
      "also start it again with the same id and arguments, at most N times per agent (no N: no "
      "limit), after 2 x --lease-ms (doubled, up to 30 s, while restarted processes die within "
      "10 s); it plays again from the next episode start. Either way an agent that exits 2 (bad "
      "arguments, or it refused to join) or cannot be run stops the launch, and so does the "
      "world's death");
  addMillisecondsOption(
      launch_cmd, kMinTickMs, launch.min_tick_ms,
      "Passed on to the world: publish each state no sooner than this after the previous one "
      "(to watch a run live, or for tests); 0: as fast as the agents answer");
  addObserversOption(launch_cmd, launch.observers);
  addLivenessOptions(launch_cmd, launch.liveness);
  addMillisecondsOption(
      launch_cmd, kWorldStartupMs, launch.startup_ms,
      "How long the world waits for every agent, and each agent for the world's map (passed on as "
      "their --startup-ms)");
  launch_cmd
      ->add_option("--world-timeout-ms", launch.world_timeout_ms,
                   "Passed on to every agent: once it has the map, it exits 3 after this long without any "
                   "world state; 0: never")
      ->check(CLI::Range(0u, 3600000u));
  addNetworkOptions(launch_cmd, launch.network);
  addSecureOption(launch_cmd, launch.secure);
  launch_cmd->footer(
      "Exit status: 0 the run completed (the world exited 0 and wrote results.json; agents lost on the way "
      "are in "
      "its lost[]); 1 the world failed or died, an agent exited 2 or could not be run, --timeout was "
      "reached, or "
      "no results.json; 2 bad arguments; 130 stopped by SIGINT/SIGTERM. Every child is stopped before launch "
      "exits.");
  return launch_cmd;
}

void addServeOption(CLI::App* cmd, std::string& serve) {
  cmd->add_option("--serve", serve,
                  "Serve the page that follows the run at http://[HOST:]PORT/ (HOST 127.0.0.1 unless given: "
                  "0.0.0.0 shares it with other machines; PORT 0: any free port), /state.json, and the "
                  "Foxglove WebSocket protocol at ws://[HOST:]PORT/ for Foxglove and Lichtblick (every topic "
                  "and the derived channels /viz/grid, /viz/scene, /viz/events, /viz/metrics)");
}

// `view`: a running domain watched.
CLI::App* addViewCommand(CLI::App& app, ViewArgs& view) {
  CLI::App* view_cmd = app.add_subcommand(
      "view",
      "Watch a running domain: the grid and the panel in the terminal (lines on a pipe), and with "
      "--serve in a browser");
  addDomainOption(view_cmd, view.domain);
  addServeOption(view_cmd, view.serve);
  view_cmd->add_flag("--lines", view.lines,
                     "Print the map, then one line per world state (the default when stdout is no terminal)");
  view_cmd->add_flag("--once", view.once, "Exit as soon as the map has arrived");
  view_cmd->add_option("--timeout", view.timeout_s, "Give up (exit 1) after this many seconds (0: never)");
  view_cmd->add_option("--record", view.record,
                       "Also record every topic and the derived channels to this MCAP file (as `pursuit "
                       "record`), closed when the view ends");
  addNetworkOptions(view_cmd, view.network);
  addSecureOption(view_cmd, view.secure);
  view_cmd->footer(
      "The lines end with the run (exit 0; 1 when the world refused it). The terminal and --serve stay "
      "until q or Ctrl-C and follow the next run on the domain: exit 0 when the run they showed was over, "
      "130 when stopped before. q quits the terminal view. With --record, a file that cannot be written "
      "makes the exit 1.");
  return view_cmd;
}

// `record`: a running domain recorded to MCAP, without a face.
CLI::App* addRecordCommand(CLI::App& app, ViewArgs& record) {
  CLI::App* cmd = app.add_subcommand(
      "record",
      "Record a running domain to an MCAP file: every topic of the run (CDR, with the IDL as its omgidl "
      "schema) and the derived channels /viz/grid, /viz/scene, /viz/events, /viz/metrics");
  addDomainOption(cmd, record.domain);
  cmd->add_option("--out", record.record, "The MCAP file to write (replaced if it exists)")->required();
  cmd->add_option("--timeout", record.timeout_s, "Give up (exit 1) after this many seconds (0: never)");
  addNetworkOptions(cmd, record.network);
  addSecureOption(cmd, record.secure);
  cmd->footer(
      "Start it before the run: it follows the first run's world and ends when that run is over (exit 0; 1 "
      "when the world refused it). SIGINT/SIGTERM end the file properly too (exit 0 if the run was over, "
      "130 before). A file cut short (SIGKILL, a full disk) reads to its last complete record. Exit 1: the "
      "file could not be written (the message names it and why), or --timeout; 2: bad arguments or a file "
      "that cannot be created. Play it with `pursuit replay FILE.mcap`, or open it in Foxglove or "
      "Lichtblick.");
  return cmd;
}

// `replay`: a finished run shown again.
CLI::App* addReplayCommand(CLI::App& app, ReplayArgs& replay) {
  CLI::App* cmd = app.add_subcommand(
      "replay",
      "Show a finished run (its trace.jsonl and results.json) or a recording (pursuit record's MCAP file) "
      "as `view` shows a live one");
  cmd->add_option("recording", replay.recording, "An MCAP file of `pursuit record` or `view --record`");
  cmd->add_option("--run", replay.run, "The run folder (pursuit sim, world or launch --out)");
  addServeOption(cmd, replay.serve);
  cmd->add_option("--speed", replay.speed, "Ticks a second, in tens (1: 10 ticks/s)")
      ->check(CLI::Range(0.01, 1000.0));
  cmd->add_flag("--lines", replay.lines,
                "Print the map, then one line per tick (the default when stdout is no terminal)");
  cmd->add_flag("--paused", replay.paused, "Start paused: step with the page's controls or the n key");
  cmd->footer(
      "Keys in the terminal, buttons on the page: space pause/play, n step, + and - speed, q quit. Lines "
      "end with the run (exit 0); the terminal and --serve stay until q or Ctrl-C. A recording plays a "
      "tick per world state; a cut one plays to its last complete record, with a warning. Exit 2: neither "
      "or both of --run and FILE.mcap, the folder has no trace.jsonl or results.json, or they are not "
      "pursuit's, or the file is not MCAP or has no pursuit/world/map channel.");
  return cmd;
}

}  // namespace pursuit::cli
