#include "pursuit/cli/files.hpp"

namespace pursuit::cli {

std::optional<std::string> OutputFiles::open() {
  if (dir_.empty()) return std::nullopt;
  std::error_code ec;
  std::filesystem::create_directories(dir_, ec);
  if (ec) return "--out '" + dir_.string() + "': cannot create the folder: " + ec.message();
  trace_.open(dir_ / "trace.jsonl.tmp", std::ios::binary | std::ios::trunc);
  if (!trace_) return "cannot write '" + (dir_ / "trace.jsonl").string() + "'";
  return std::nullopt;
}

std::optional<std::string> OutputFiles::finish(const nlohmann::json& results) {
  if (dir_.empty()) return std::nullopt;
  trace_.close();
  std::error_code ec;
  std::filesystem::rename(dir_ / "trace.jsonl.tmp", dir_ / "trace.jsonl", ec);
  if (ec) return "cannot write '" + (dir_ / "trace.jsonl").string() + "': " + ec.message();
  const auto temporary = dir_ / "results.json.tmp";
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    if (!(out << results.dump(1) << "\n")) return "cannot write '" + temporary.string() + "'";
  }
  std::filesystem::rename(temporary, dir_ / "results.json", ec);
  if (ec) return "cannot write '" + (dir_ / "results.json").string() + "': " + ec.message();
  return std::nullopt;
}

}  // namespace pursuit::cli
