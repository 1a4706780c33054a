// Internal to the view: the pieces of MCAP (https://mcap.dev/spec) that the writer (mcap_writer.cpp) and
// the reader (mcap_reader.cpp) share: the magic, the opcodes, little-endian fields, and CRC-32 (the
// ISO-HDLC polynomial zlib uses, which the spec's data_section_crc and summary_crc are).
#pragma once

#include <array>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>

namespace pursuit::view::mcap {

inline constexpr std::string_view kMagic{"\x89MCAP0\r\n", 8};

enum Op : std::uint8_t {
  kHeader = 0x01,
  kFooter = 0x02,
  kSchema = 0x03,
  kChannel = 0x04,
  kMessage = 0x05,
  kChunk = 0x06,
  kStatistics = 0x0b,
  kSummaryOffset = 0x0e,
  kDataEnd = 0x0f,
};

// A record's opcode and content length before its content.
inline constexpr std::size_t kRecordPrefix = 1 + 8;
// Message: channel_id, sequence, log_time, publish_time, then the data.
inline constexpr std::size_t kMessageFields = 2 + 4 + 8 + 8;

template <typename T>
void put(std::string& out, T v) {
  char bytes[sizeof(T)];
  std::memcpy(bytes, &v, sizeof(T));  // the host is little endian (cdr.cpp asserts it)
  out.append(bytes, sizeof(T));
}
inline void putString(std::string& out, std::string_view s) {
  put(out, static_cast<std::uint32_t>(s.size()));
  out.append(s);
}
// Starts a record: its opcode and a length patched by endRecord(). Returns where the record starts.
inline std::size_t beginRecord(std::string& out, Op op) {
  const std::size_t start = out.size();
  out.push_back(static_cast<char>(op));
  put(out, std::uint64_t{0});
  return start;
}
inline void endRecord(std::string& out, std::size_t start) {
  const std::uint64_t length = out.size() - start - kRecordPrefix;
  std::memcpy(out.data() + start + 1, &length, sizeof length);
}

template <typename T>
T get(const char* at) {
  T v;
  std::memcpy(&v, at, sizeof(T));
  return v;
}

// CRC-32 over several pieces: crc = crc32(crc, piece) for each, starting from 0.
inline std::uint32_t crc32(std::uint32_t crc, std::string_view bytes) {
  static const std::array<std::uint32_t, 256> table = [] {
    std::array<std::uint32_t, 256> t{};
    for (std::uint32_t i = 0; i < 256; ++i) {
      std::uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xedb88320u ^ (c >> 1) : c >> 1;
      t[i] = c;
    }
    return t;
  }();
  crc = ~crc;
  for (unsigned char b : bytes) crc = table[(crc ^ b) & 0xff] ^ (crc >> 8);
  return ~crc;
}

}  // namespace pursuit::view::mcap
