#include "pursuit/cli/files.hpp"

namespace pursuit::cli {

Status OutputFiles::open() {
  if (dir_.empty()) return {};
  std::error_code ec;
  std::filesystem::create_directories(dir_, ec);
  if (ec) return Error{"--out '" + dir_.string() + "': cannot create the folder: " + ec.message()};
  trace_.open(dir_ / "trace.jsonl.tmp", std::ios::binary | std::ios::trunc);
  if (!trace_) return Error{"cannot write '" + (dir_ / "trace.jsonl").string() + "'"};
  return {};
}

Status OutputFiles::finish(const nlohmann::json& results) {
  if (dir_.empty()) return {};
  trace_.close();
  std::error_code ec;
  std::filesystem::rename(dir_ / "trace.jsonl.tmp", dir_ / "trace.jsonl", ec);
  if (ec) return Error{"cannot write '" + (dir_ / "trace.jsonl").string() + "': " + ec.message()};
  const auto temporary = dir_ / "results.json.tmp";
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    if (!(out << results.dump(1) << "\n")) return Error{"cannot write '" + temporary.string() + "'"};
  }
  std::filesystem::rename(temporary, dir_ / "results.json", ec);
  if (ec) return Error{"cannot write '" + (dir_ / "results.json").string() + "': " + ec.message()};
  return {};
}

}  // namespace pursuit::cli
