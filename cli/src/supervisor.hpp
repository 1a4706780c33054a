// The processes of a `pursuit launch`, supervised as a compose file's services are (docs/decisions.md,
// "launch supervises"): an agent that dies is reported and the run goes on, or it is started again under
// its id (--restart on-failure); the world's death, --timeout and Ctrl-C stop every child. For
// launch_command.cpp only; everything runs on the calling thread.
#pragma once

#include <string>
#include <vector>

#include "pursuit/cli/process_commands.hpp"

namespace pursuit::cli {

// One child of a launch: its name in messages ("world", "pursuer 3") and its command line, the same at
// every (re)start (argv[0]: the executable's path).
struct ChildCommand {
  std::string name;
  std::vector<std::string> argv;
};

// Starts `children` (the world first, then the agents) and supervises them until none is left, with
// args.restart, args.timeout_s, args.liveness.lease_ms (the restart delay), args.quiet and args.out (in
// messages). True when the run completed: the world exited 0, and no agent exited 2 or could not be run,
// no fork failed, --timeout was not reached. Reaps every child of this process (waitpid(-1)).
bool supervise(const LaunchArgs& args, const std::vector<ChildCommand>& children);

}  // namespace pursuit::cli
