// 64-bit FNV-1a, the one hash of every digest of the project (trajectory, scenario, view, coalition, the
// agreement's state). Fields of variable length are length-prefixed (text(), ids()), so that two different
// inputs cannot hash alike by shifting bytes from one field to the next; bytes() is for one whole input.
// Header-only; a value type, no shared state.
#pragma once

#include <cstdint>
#include <cstring>
#include <string_view>
#include <vector>

namespace pursuit {

class Fnv1a {
 public:
  // A 64-bit word, as its 8 bytes least significant first.
  Fnv1a& word(std::uint64_t v) {
    for (int b = 0; b < 8; ++b) byte(static_cast<std::uint8_t>(v >> (8 * b)));
    return *this;
  }
  // A double, as the word of its bits.
  Fnv1a& real(double v) {
    std::uint64_t bits = 0;
    std::memcpy(&bits, &v, sizeof bits);
    return word(bits);
  }
  // The bytes of one whole input, without a length: only for an input that is the only field.
  Fnv1a& bytes(std::string_view s) {
    for (unsigned char c : s) byte(c);
    return *this;
  }
  // A string field: its length, then its bytes.
  Fnv1a& text(std::string_view s) { return word(s.size()).bytes(s); }
  // A list of ids: its length, then each id as a word.
  Fnv1a& ids(const std::vector<std::uint32_t>& v) {
    word(v.size());
    for (std::uint32_t id : v) word(id);
    return *this;
  }
  std::uint64_t value() const { return h_; }

 private:
  void byte(std::uint8_t c) {
    h_ ^= c;
    h_ *= 0x100000001b3ULL;
  }
  std::uint64_t h_ = 0xcbf29ce484222325ULL;
};

}  // namespace pursuit
