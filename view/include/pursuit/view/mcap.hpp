// Recordings in MCAP (https://mcap.dev/spec), written from its specification: the magic, a Header, every
// channel of channels.hpp with its Schema, then one Message record per channel message, unchunked and
// uncompressed, so that a file cut anywhere (Ctrl-C, SIGKILL, a full disk) still reads to its last complete
// record; close() ends it with DataEnd, a summary (schemas, channels, statistics) and the Footer. Read back
// by McapReader for `pursuit replay FILE.mcap`.
#pragma once

#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "pursuit/core/result.hpp"
#include "pursuit/view/channels.hpp"

namespace pursuit::view {

// The writer is used by one thread (the view's feeding thread); it hands the bytes to a thread of its own,
// which writes them with one write(2) of whole records at a time.
class McapWriter {
 public:
  static constexpr std::chrono::milliseconds kFlushPeriod{100};
  static constexpr std::size_t kFlushBytes = 64 * 1024;
  // Creates `path` (replacing a file there), writes the header and every channel with its schema; the
  // error names the file and why.
  static Result<std::unique_ptr<McapWriter>> create(const std::string& path);
  virtual ~McapWriter() = default;  // close() if not yet closed
  // Buffered: complete records reach the file within kFlushPeriod or kFlushBytes, whichever comes first.
  // An error (the disk full) is the file's name and why; the recording is over then, and close() only
  // closes the file.
  virtual Status write(const ChannelMessage& message) = 0;
  virtual Status close() = 0;  // DataEnd, the summary and the footer
  virtual std::uint64_t messages() const = 0;
  virtual const std::string& path() const = 0;
};

class McapReader {
 public:
  // Opens `path`; the error names the file and why (not MCAP, an unknown channel layout).
  static Result<std::unique_ptr<McapReader>> open(const std::string& path);
  virtual ~McapReader() = default;
  // The next message of a known channel in file order; nullopt at the end (or at the last complete record
  // of a cut file); an error for a record that breaks the format.
  virtual Result<std::optional<ChannelMessage>> next() = 0;
  virtual bool truncated() const = 0;  // the file ended without its footer
  // Whether a Channel record read so far names `channel` (a channels.hpp id, matched by topic): open()
  // reads the records before the first message, where a recording of ours has all of them.
  virtual bool hasChannel(std::uint16_t channel) const = 0;
};

}  // namespace pursuit::view
