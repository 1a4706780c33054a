// A 64-bit value as 16 hex digits ("00000000000000ab"): how digests and run ids are written for people and
// for JSON (whose numbers lose precision past 2^53). Header-only; any thread.
#pragma once

#include <cstdint>
#include <cstdio>
#include <string>

namespace pursuit {

inline std::string hex16(std::uint64_t v) {
  char text[17];
  std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(v));
  return text;
}

}  // namespace pursuit
