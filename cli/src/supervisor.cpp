// launch's supervision of its children (supervisor.hpp): fork/exec, waitpid, restarts, SIGTERM then SIGKILL.
#include "supervisor.hpp"

#include <fcntl.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstring>
#include <iostream>
#include <optional>
#include <sstream>
#include <thread>

namespace pursuit::cli {
namespace {

using Clock = std::chrono::steady_clock;

// A new process running argv (argv[0] a path); -1 when fork failed (errno says why). A failed exec ends
// the child with status 127, after a line naming the executable. The child gets SIGTERM when launch dies
// (PR_SET_PDEATHSIG; launch is single-threaded, so its thread's death is its own), a kill -9 of launch
// included; one whose parent is already gone when it asks for that exits 1 at once. `inherit`: a
// descriptor opened close-on-exec that this child keeps (-1: none). SIGINT and SIGTERM are blocked across
// the fork and the child gets their default actions back before it unblocks them: with launch's handlers
// (which only set a flag, lost at exec) a stop or launch's death signalled before the exec was swallowed,
// and the child ran on until launch's SIGKILL 5 s later, or for good.
pid_t spawn(const std::vector<std::string>& argv, int inherit = -1) {
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  sigset_t stop_signals, before;
  sigemptyset(&stop_signals);
  sigaddset(&stop_signals, SIGINT);
  sigaddset(&stop_signals, SIGTERM);
  sigprocmask(SIG_BLOCK, &stop_signals, &before);
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid == 0) {
    // Async-signal-safe calls only until exec. Launch dead before prctl: the signal would never come.
    struct sigaction default_action {};
    default_action.sa_handler = SIG_DFL;
    sigemptyset(&default_action.sa_mask);
    sigaction(SIGINT, &default_action, nullptr);
    sigaction(SIGTERM, &default_action, nullptr);
    sigprocmask(SIG_SETMASK, &before, nullptr);  // a stop already pending ends the child here
    if (prctl(PR_SET_PDEATHSIG, SIGTERM) != 0 || getppid() != parent) _exit(1);
    if (inherit >= 0 && fcntl(inherit, F_SETFD, 0) != 0) _exit(1);
    execv(args[0], args.data());
    std::cerr << "pursuit launch: cannot run " << argv[0] << ": " << std::strerror(errno) << "\n";
    _exit(127);
  }
  const int fork_error = errno;
  sigprocmask(SIG_SETMASK, &before, nullptr);  // launch's own pending stop, if any, is handled now
  errno = fork_error;
  return pid;
}

constexpr auto kStopGrace = std::chrono::seconds(5);    // from SIGTERM to SIGKILL
constexpr auto kAfterWorld = std::chrono::seconds(10);  // agents still running then are stopped
constexpr auto kQuickDeath = std::chrono::seconds(10);  // a restarted agent dead sooner doubles the delay
constexpr auto kMaxRestartDelay = std::chrono::seconds(30);  // the doubling's cap
constexpr auto kPoll = std::chrono::milliseconds(20);
constexpr auto kVerdictSlack =
    std::chrono::milliseconds(250);  // after a lease: the world has missed a dead agent

// One process of the run, started again with the same argv when the restart policy says so.
struct Child {
  Child(std::string name_, std::vector<std::string> argv_) : name(std::move(name_)), argv(std::move(argv_)) {}

  std::string name;               // "world", "pursuer 3", "evader 100 (EXE)" when EXE is an --agent-exe
  std::vector<std::string> argv;  // argv[0]: the executable
  pid_t pid = -1;                 // -1: not running
  Clock::time_point started;
  std::optional<Clock::time_point> restart_at;  // a restart waiting for its time
  std::uint32_t restarts = 0;                   // how often it was started again
  std::uint32_t quick_deaths = 0;               // restarted processes in a row that died within kQuickDeath
  std::optional<std::string> died;              // how it last died during the run (for the summary)
  // Its death without a restart while the run had not begun, said once the consequence is known
  // (Supervisor::reportPending): the line's beginning and when to say it at the latest.
  std::optional<std::pair<std::string, Clock::time_point>> pending_report;
};

// "exited with status 3", "was killed by signal 9 (Killed)".
std::string describeStatus(int status) {
  if (WIFSIGNALED(status))
    return "was killed by signal " + std::to_string(WTERMSIG(status)) + " (" + strsignal(WTERMSIG(status)) +
           ")";
  return "exited with status " + std::to_string(WEXITSTATUS(status));
}

std::string restartCount(std::uint32_t n, const RestartPolicy& policy) {
  return "restart " + std::to_string(n) +
         (policy.max_restarts ? " of " + std::to_string(*policy.max_restarts) : "");
}

// The world and the agents of a launch, from start to the last one's end; on runLaunch's thread only.
class Supervisor {
 public:
  Supervisor(const LaunchArgs& args, std::vector<Child> children)
      : args_(args), children_(std::move(children)) {}

  // Starts every child, then reaps, restarts and stops them until none is left. True when the run
  // completed: the world exited 0 and nothing made the launch fail.
  bool run() {
    const auto begin = Clock::now();
    int begun[2];  // the world writes a byte to [1] when the run begins (its hidden --begun-fd)
    if (pipe2(begun, O_CLOEXEC | O_NONBLOCK) != 0) {
      std::cerr << "launch: cannot create a pipe to the world: " << std::strerror(errno) << "\n";
      return false;
    }
    begun_fd_ = begun[0];
    world().argv.insert(world().argv.end(), {"--begun-fd", std::to_string(begun[1])});
    start(world(), begin, begun[1]);
    close(begun[1]);
    for (Child& c : children_)
      if (!failed_ && &c != &world()) start(c, begin);
    if (!args_.quiet && !failed_)
      std::cerr << "launch: world and " << children_.size() - 1 << " agents started on domain "
                << args_.domain
                << (args_.restart.on_failure ? "; an agent that dies is started again (--restart on-failure)"
                                             : "")
                << "\n";
    if (failed_) stop(begin);
    while (anyRunning() || anyRestartDue()) {
      int status = 0;
      if (const pid_t pid = waitpid(-1, &status, WNOHANG); pid > 0) {
        ended(pid, status, Clock::now());
        continue;
      }
      const auto now = Clock::now();
      reportPending(now);
      if (!stopping_) checkRun(now, begin);
      if (!stopping_) restartDue(now);
      killStragglers(now);
      std::this_thread::sleep_for(kPoll);
    }
    reportPending(Clock::now());
    if (begun_fd_ >= 0) close(begun_fd_);
    summarize();
    return !failed_ && world_status_ && WIFEXITED(*world_status_) && WEXITSTATUS(*world_status_) == 0;
  }

 private:
  Child& world() { return children_.front(); }
  // Not when stopping: a Ctrl-C reaches the children with launch, which may reap one before it sees the flag.
  bool runGoesOn() const { return !stopping_ && !stopRequested() && !world_status_; }
  bool anyRunning() const {
    return std::any_of(children_.begin(), children_.end(), [](const Child& c) { return c.pid > 0; });
  }
  bool anyRestartDue() const {
    return std::any_of(children_.begin(), children_.end(),
                       [](const Child& c) { return c.restart_at.has_value(); });
  }

  void start(Child& c, Clock::time_point now, int inherit = -1) {
    c.pid = spawn(c.argv, inherit);
    c.started = now;
    if (c.pid > 0) return;
    std::cerr << "launch: cannot start " << c.name << ": fork: " << std::strerror(errno) << "\n";
    c.pid = -1;
    failed_ = true;
  }

  void ended(pid_t pid, int status, Clock::time_point now) {
    const auto it =
        std::find_if(children_.begin(), children_.end(), [pid](const Child& c) { return c.pid == pid; });
    if (it == children_.end()) return;  // not one of ours (none other is started)
    Child& c = *it;
    c.pid = -1;
    const bool goes_on = runGoesOn();
    if (&c == &world()) {
      world_status_ = status;
      world_ended_ = now;
      for (Child& a : children_) a.restart_at.reset();  // the run is over: nobody to rejoin
      if (goes_on && !(WIFEXITED(status) && WEXITSTATUS(status) == 0)) {
        std::cerr << "launch: the world (pid " << pid << ") " << describeStatus(status)
                  << ": the run cannot go on; stopping every agent\n";
        failed_ = true;
        stop(now);
      }
      return;
    }
    if (stopping_ || stopRequested() || (WIFEXITED(status) && WEXITSTATUS(status) == 0))
      return;  // stopped, or it heard that the run is over
    const std::string how = describeStatus(status);
    if (!goes_on) {  // after the world: the run is complete, whatever the agent does now
      std::cerr << "launch: " << c.name << " (pid " << pid << ") " << how << " after the world ended\n";
      return;
    }
    const bool cannot_run = WIFEXITED(status) && (WEXITSTATUS(status) == 2 || WEXITSTATUS(status) == 127);
    if (cannot_run) {  // the same arguments would fail the same way: the launch itself is wrong
      std::cerr << "launch: " << c.name << " (pid " << pid << ") " << how
                << (WEXITSTATUS(status) == 2
                        ? " (bad arguments, or it refused to join the world: see its message)"
                        : " (its executable could not be run)")
                << "; stopping the run\n";
      failed_ = true;
      stop(now);
      return;
    }
    c.died = how;
    const RestartPolicy& policy = args_.restart;
    if (!policy.on_failure || (policy.max_restarts && c.restarts >= *policy.max_restarts)) {
      // Said at once when the run has begun; otherwise once it is known whether the world began the run
      // before it missed this agent (one lease after the death, it cannot any more).
      c.pending_report = {"launch: " + c.name + " (pid " + std::to_string(pid) + ") " + how,
                          now + std::chrono::milliseconds(args_.liveness.lease_ms) + kVerdictSlack};
      reportPending(now);
      return;
    }
    c.quick_deaths = c.restarts > 0 && now - c.started < kQuickDeath ? c.quick_deaths + 1 : 0;
    const auto delay = restartDelay(c.quick_deaths);
    c.restart_at = now + delay;
    std::cerr << "launch: " << c.name << " (pid " << pid << ") " << how
              << "; starting it again with the same id in "
              << std::chrono::duration_cast<std::chrono::milliseconds>(delay).count() << " ms ("
              << restartCount(c.restarts + 1, policy) << ")\n";
  }

  // Whether the world has begun the run (it wrote to --begun-fd); once its end of the pipe is closed, final.
  bool begun() {
    if (begun_fd_ < 0) return begun_;
    char byte = 0;
    const ssize_t n = read(begun_fd_, &byte, 1);
    if (n < 0 && (errno == EAGAIN || errno == EINTR)) return false;
    begun_ = n == 1;
    close(begun_fd_);
    begun_fd_ = -1;
    return begun_;
  }

  // The deaths of agents that are not started again, once their consequence is known: after the run began,
  // the world declares the agent lost and plays on; before, it waits for every agent and, without this one,
  // refuses the run at --startup-ms.
  void reportPending(Clock::time_point now) {
    for (Child& c : children_) {
      if (!c.pending_report) continue;
      const auto& [head, due] = *c.pending_report;
      const auto& limit = args_.restart.max_restarts;  // set whenever an on-failure agent gets here
      const std::string used_up = args_.restart.on_failure && limit
                                      ? "--restart on-failure:" + std::to_string(*limit) + " used up"
                                      : "";
      if (begun())
        std::cerr << head << "; the run goes on without it (the world declares it lost after --lease-ms"
                  << (used_up.empty() ? "" : "; " + used_up) << ")\n";
      else if (now >= due)
        std::cerr << head << " before the run began; the world, which waits for every agent, refuses the run "
                  << "without it at --startup-ms, " << args_.startup_ms << " ms after its start"
                  << (used_up.empty() ? "" : " (" + used_up + ")") << "\n";
      else if (world_status_ || stopping_)
        std::cerr << head << " before the run began" << (used_up.empty() ? "" : " (" + used_up + ")") << "\n";
      else
        continue;
      c.pending_report.reset();
    }
  }

  // Twice the lease, so that the world has declared the dead process lost before its successor speaks
  // (docs/decisions.md); doubled for each restarted process in a row that died within kQuickDeath.
  std::chrono::milliseconds restartDelay(std::uint32_t quick_deaths) const {
    auto delay = std::chrono::milliseconds(2 * std::uint64_t{args_.liveness.lease_ms});
    for (std::uint32_t i = 0; i < quick_deaths && delay < kMaxRestartDelay; ++i) delay *= 2;
    return std::min<std::chrono::milliseconds>(delay, kMaxRestartDelay);
  }

  void restartDue(Clock::time_point now) {
    for (Child& c : children_) {
      if (!c.restart_at || now < *c.restart_at) continue;
      c.restart_at.reset();
      ++c.restarts;
      start(c, now);
      if (c.pid < 0) return stop(now);
      std::cerr << "launch: " << c.name << " started again (pid " << c.pid << ", "
                << restartCount(c.restarts, args_.restart) << "); it plays from the next episode start\n";
    }
  }

  // --timeout, Ctrl-C, and agents that outlive the world.
  void checkRun(Clock::time_point now, Clock::time_point begin) {
    if (stopRequested()) return stop(now);
    if (args_.timeout_s > 0 && now - begin > std::chrono::seconds(args_.timeout_s)) {
      std::cerr << "launch: --timeout " << args_.timeout_s << " s reached\n";
      failed_ = true;
      return stop(now);
    }
    // Agents end by themselves once the world announced the end (a restarted one may still wait for a map).
    if (world_ended_ && now - *world_ended_ > kAfterWorld) {
      std::cerr << "launch: agents still running " << kAfterWorld.count()
                << " s after the world ended (the run is over); stopping them\n";
      stop(now);
    }
  }

  void stop(Clock::time_point now) {
    if (stopping_) return;
    stopping_ = true;
    stop_began_ = now;
    for (Child& c : children_) {
      c.restart_at.reset();
      if (c.pid > 0) kill(c.pid, SIGTERM);
    }
  }

  // A child that does not end within the grace period after SIGTERM (stuck inside a DDS call, say) is
  // killed, so that launch never outlives its --timeout by more than that.
  void killStragglers(Clock::time_point now) {
    if (!stop_began_ || killed_ || now - *stop_began_ <= kStopGrace) return;
    killed_ = true;
    for (const Child& c : children_)
      if (c.pid > 0) {
        std::cerr << "launch: " << c.name << " still running " << kStopGrace.count()
                  << " s after SIGTERM; killed\n";
        kill(c.pid, SIGKILL);
      }
  }

  // One line for the agents that died during a run that completed: their losses are in results.json.
  void summarize() const {
    if (failed_ || stopRequested()) return;
    std::ostringstream line;
    for (const Child& c : children_)
      if (c.died) {
        line << (line.tellp() > 0 ? "; " : "") << c.name << " " << *c.died;
        if (c.restarts > 0)
          line << ", started again " << (c.restarts == 1 ? "once" : std::to_string(c.restarts) + " times");
      }
    if (line.tellp() > 0)
      std::cerr << "launch: the run completed; agents died during it: " << line.str() << "; see lost[] in "
                << (args_.out.empty() ? "out/launch" : args_.out) << "/results.json\n";
  }

  const LaunchArgs& args_;
  std::vector<Child> children_;      // the world first
  std::optional<int> world_status_;  // its wait status, once it ended
  std::optional<Clock::time_point> world_ended_, stop_began_;
  bool failed_ = false, stopping_ = false, killed_ = false;
  int begun_fd_ = -1;   // launch's end of the world's --begun-fd pipe, until it is read or closed
  bool begun_ = false;  // the world said that the run has begun
};

}  // namespace

Result<RestartPolicy> parseRestartPolicy(std::string_view text) {
  constexpr std::string_view kOnFailure = "on-failure";
  if (text == "no") return RestartPolicy{};
  if (text == kOnFailure) return RestartPolicy{true, std::nullopt};
  const std::string quoted = "--restart '" + std::string(text) + "': ";
  if (text.substr(0, kOnFailure.size() + 1) != "on-failure:")
    return Error{quoted + "expected no, on-failure or on-failure:N"};
  const std::string_view digits = text.substr(kOnFailure.size() + 1);
  const std::string range =
      "N, the restarts per agent, must be a whole number from 1 to " + std::to_string(kMaxRestartsLimit);
  if (digits.empty() || digits.size() > 7 || digits.find_first_not_of("0123456789") != std::string_view::npos)
    return Error{quoted + range};
  const auto n = static_cast<std::uint32_t>(std::stoul(std::string(digits)));
  if (n < 1 || n > kMaxRestartsLimit) return Error{quoted + range};
  return RestartPolicy{true, n};
}

bool supervise(const LaunchArgs& args, const std::vector<ChildCommand>& children) {
  std::vector<Child> processes;
  for (const ChildCommand& c : children) processes.emplace_back(c.name, c.argv);
  return Supervisor(args, std::move(processes)).run();
}

}  // namespace pursuit::cli
