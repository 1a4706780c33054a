// What the two type discovery programs (cyclonedds_typeinfo.cpp, fastdds_typeinfo.cpp) look for and how they
// report it: the 7 topics of idl/pursuit.idl by name only (no generated code of ours is linked), and for each
// the furthest stage reached — its writer seen with a type name, its members known from the type object, a
// sample decoded. tests/typeinfo/run_typeinfo.sh reads the lines they print. One thread.
#pragma once

#include <array>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <string_view>
#include <vector>

namespace typeinfo {

inline constexpr std::array<std::string_view, 7> kTopics = {
    "pursuit/world/map",        "pursuit/world/state",        "pursuit/agent/intent",
    "pursuit/coalition/advert", "pursuit/coalition/proposal", "pursuit/coalition/commit",
    "pursuit/agent/status"};

// One topic's discovery, filled in stage by stage.
struct TopicReport {
  std::string topic;
  std::string type_name;             // from the writer's discovery data; empty until a writer is seen
  std::string type_source;           // what the discovery data carried: "type object", "type information"...
  std::vector<std::string> members;  // from the type object; empty until it is resolved
  std::string sample;                // "name=value ..." of the first sample decoded; empty until then
  std::string second;                // the same for a later sample (--second TOPIC only)
  std::string missing;               // why it stopped where it stopped (for the error message)
};

struct Options {
  int domain = 0;
  std::chrono::seconds timeout{30};
  std::string second;  // a topic whose second sample is also decoded
};

// --domain N [--timeout S] [--second TOPIC]; a bad argument: one line naming it, exit 2.
inline Options parseOptions(int argc, char** argv, const char* program) {
  Options o;
  auto bad = [&](const std::string& what) {
    std::fprintf(stderr, "%s: %s (usage: %s --domain N [--timeout SECONDS] [--second TOPIC])\n", program,
                 what.c_str(), program);
    std::exit(2);
  };
  auto number = [&](const char* flag, const char* text, long low, long high) {
    char* end = nullptr;
    const long v = std::strtol(text, &end, 10);
    if (end == text || *end != '\0' || v < low || v > high)
      bad(std::string(flag) + " '" + text + "' is not a number in [" + std::to_string(low) + ", " +
          std::to_string(high) + "]");
    return v;
  };
  for (int i = 1; i < argc; i += 2) {
    const std::string flag = argv[i];
    if (i + 1 >= argc) bad(flag + " needs a value");
    if (flag == "--domain") {
      o.domain = static_cast<int>(number("--domain", argv[i + 1], 0, 232));
    } else if (flag == "--timeout") {
      o.timeout = std::chrono::seconds(number("--timeout", argv[i + 1], 1, 3600));
    } else if (flag == "--second") {
      o.second = argv[i + 1];
      bool known = false;
      for (auto t : kTopics) known = known || t == o.second;
      if (!known) bad("--second '" + o.second + "' is not a topic of idl/pursuit.idl");
    } else {
      bad("unknown argument " + flag);
    }
  }
  return o;
}

inline std::string joined(const std::vector<std::string>& v, char sep) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : std::string(1, sep)) + x;
  return s;
}

inline bool complete(const TopicReport& r, const Options& o) {
  return !r.sample.empty() && (r.topic != o.second || !r.second.empty());
}

// Prints every stage reached ("seen", "members", "sample", "second" lines on stdout); exit 0 when every topic
// was decoded, else 1 with one line naming each topic that was not and where it stopped.
inline int finish(const std::vector<TopicReport>& reports, const Options& o, const char* program) {
  std::string failures;
  for (const auto& r : reports) {
    if (!r.type_name.empty())
      std::printf("seen %s type=%s carried=%s\n", r.topic.c_str(), r.type_name.c_str(),
                  r.type_source.empty() ? "nothing" : r.type_source.c_str());
    if (!r.members.empty()) std::printf("members %s %s\n", r.topic.c_str(), joined(r.members, ',').c_str());
    if (!r.sample.empty()) std::printf("sample %s %s\n", r.topic.c_str(), r.sample.c_str());
    if (!r.second.empty()) std::printf("second %s %s\n", r.topic.c_str(), r.second.c_str());
    if (!complete(r, o)) {
      const std::string stage = r.type_name.empty() ? "no writer seen"
                                : r.members.empty() ? "type name " + r.type_name + " seen, type not resolved"
                                : r.sample.empty()  ? "type resolved, no sample decoded"
                                                    : "no second sample decoded";
      failures += "\n  " + r.topic + ": " + stage + (r.missing.empty() ? "" : " (" + r.missing + ")");
    }
  }
  std::fflush(stdout);
  if (failures.empty()) return 0;
  std::fprintf(stderr, "%s: not discovered and decoded within %lld s:%s\n", program,
               static_cast<long long>(o.timeout.count()), failures.c_str());
  return 1;
}

}  // namespace typeinfo
