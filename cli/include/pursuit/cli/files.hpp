// The files of a run: DIR/trace.jsonl and DIR/results.json, each written under a temporary name and renamed
// when complete, so that an interrupted run never leaves half a file and a failed start creates nothing.
#pragma once

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "pursuit/core/result.hpp"

namespace pursuit::cli {

class OutputFiles {
 public:
  explicit OutputFiles(std::filesystem::path dir) : dir_(std::move(dir)) {}  // empty: write nothing
  // Creates the folder and the temporary trace; the error names the path.
  Status open();
  std::ostream* trace() { return trace_.is_open() ? &trace_ : nullptr; }
  // Renames the trace into place and writes results.json; the error names the file.
  Status finish(const nlohmann::json& results);

 private:
  std::filesystem::path dir_;
  std::ofstream trace_;
};

}  // namespace pursuit::cli
