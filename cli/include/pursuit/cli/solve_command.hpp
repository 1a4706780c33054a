// `pursuit solve`: one coalition instance, JSON in, JSON out (the contract in the README).
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "pursuit/coordinator/coalition.hpp"
#include "pursuit/core/result.hpp"

namespace pursuit::cli {

// Parses and validates an instance; the error names the field that was wrong.
Result<coordinator::CoalitionProblem> parseCoalitionProblem(const std::string& text);

struct SolveOptions {
  std::string solver = "exact";
  std::string input = "-";  // a file, or - for standard input
  unsigned repeat = 1;
  double max_coalitions = 1e8;
};

// Runs the command; returns the process exit code (0, or 2 for bad input) after printing the result or error.
int runSolveCommand(const SolveOptions& options);

}  // namespace pursuit::cli
