// The MCAP writer (mcap.hpp). The feeding thread appends whole records to `pending_`; a flusher thread
// takes them every kFlushPeriod, or at once past kFlushBytes, and writes them with one write(2), so the file
// only ever ends between records unless the kernel cuts a write short (a full disk). The data section's
// CRC-32 is counted by the flusher as it writes.
#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <condition_variable>
#include <cstring>
#include <mutex>
#include <thread>

#include "mcap_format.hpp"
#include "pursuit/view/mcap.hpp"

namespace pursuit::view {

namespace {

using namespace mcap;  // NOLINT(google-build-using-namespace): the format's pieces

constexpr std::size_t kMaxPending = 64u << 20;  // past this the feeding thread waits for the disk

std::string headerRecords() {
  std::string out(kMagic);
  const std::size_t header = beginRecord(out, kHeader);
  putString(out, "");  // profile: none of the well-known ones
  putString(out, std::string("pursuit ") + PURSUIT_VERSION);
  endRecord(out, header);
  return out;
}

void schemaRecord(std::string& out, const Channel& c) {
  const std::size_t at = beginRecord(out, kSchema);
  put(out, c.id);  // one schema per channel, of the same id
  putString(out, c.schema_name);
  putString(out, c.schema_encoding);
  putString(out, c.schema);  // uint32 length-prefixed bytes
  endRecord(out, at);
}

void channelRecord(std::string& out, const Channel& c) {
  const std::size_t at = beginRecord(out, kChannel);
  put(out, c.id);
  put(out, c.id);  // schema_id
  putString(out, c.topic);
  putString(out, c.encoding);
  put(out, std::uint32_t{0});  // metadata: an empty map
  endRecord(out, at);
}

struct Statistics {
  std::uint64_t messages = 0;
  std::uint64_t first_ns = 0, last_ns = 0;
  std::array<std::uint64_t, 16> per_channel{};  // by channel id
};

void statisticsRecord(std::string& out, const Statistics& s) {
  const std::size_t at = beginRecord(out, kStatistics);
  put(out, s.messages);
  put(out, static_cast<std::uint16_t>(channels().size()));  // schema_count
  put(out, static_cast<std::uint32_t>(channels().size()));  // channel_count
  put(out, std::uint32_t{0});                               // attachments
  put(out, std::uint32_t{0});                               // metadata
  put(out, std::uint32_t{0});                               // chunks
  put(out, s.first_ns);
  put(out, s.last_ns);
  put(out, static_cast<std::uint32_t>(channels().size() * (2 + 8)));  // the map's byte length
  for (const Channel& c : channels()) {
    put(out, c.id);
    put(out, s.per_channel[c.id]);
  }
  endRecord(out, at);
}

class FileWriter final : public McapWriter {
 public:
  FileWriter(std::string path, int fd) : path_(std::move(path)), fd_(fd) {
    static_assert(sizeof(Statistics::per_channel) / sizeof(std::uint64_t) >
                  protocol::kTopicCount + kDerivedCount);
    pending_ = headerRecords();
    for (const Channel& c : channels()) schemaRecord(pending_, c);
    for (const Channel& c : channels()) channelRecord(pending_, c);
    flusher_ = std::thread([this] { flushLoop(); });
  }
  ~FileWriter() override {
    if (Status closed = close(); !closed) (void)closed;  // the owner closes first to hear the error
  }

  Status write(const ChannelMessage& m) override {
    std::unique_lock lock(mutex_);
    if (error_) return Error{*error_};
    if (closed_) return Error{"recording to " + path_ + ": already closed"};
    if (findChannel(m.channel) == nullptr)
      return Error{"recording to " + path_ + ": channel " + std::to_string(m.channel) + " is none of ours"};
    if (pending_.size() > kMaxPending)
      drained_.wait(lock, [&] { return pending_.size() <= kMaxPending || error_; });
    const std::uint32_t sequence = static_cast<std::uint32_t>(stats_.per_channel[m.channel]++);
    pending_.push_back(static_cast<char>(kMessage));
    put(pending_, static_cast<std::uint64_t>(kMessageFields + m.data.size()));
    put(pending_, m.channel);
    put(pending_, sequence);
    put(pending_, m.log_time_ns);
    put(pending_, m.publish_time_ns);
    pending_.append(m.data);
    if (stats_.messages++ == 0) stats_.first_ns = m.log_time_ns;
    stats_.first_ns = std::min(stats_.first_ns, m.log_time_ns);
    stats_.last_ns = std::max(stats_.last_ns, m.log_time_ns);
    if (pending_.size() >= kFlushBytes) wake_.notify_one();
    return {};
  }

  Status close() override {
    {
      std::lock_guard lock(mutex_);
      if (closed_) return {};
      closed_ = true;
    }
    wake_.notify_one();
    flusher_.join();  // it wrote what was pending
    Status status = error_ ? Status(Error{*error_}) : writeAll(summary());
    if (::close(fd_) != 0 && status) status = Error{"recording to " + path_ + ": " + std::strerror(errno)};
    return status;
  }

  std::uint64_t messages() const override {
    std::lock_guard lock(mutex_);
    return stats_.messages;
  }
  const std::string& path() const override { return path_; }

 private:
  void flushLoop() {
    std::unique_lock lock(mutex_);
    while (true) {
      wake_.wait_for(lock, kFlushPeriod, [&] { return closed_ || pending_.size() >= kFlushBytes; });
      std::string batch;
      batch.swap(pending_);
      const bool last = closed_;
      drained_.notify_all();
      if (!batch.empty() && !error_) {
        lock.unlock();
        Status written = writeAll(batch);
        lock.lock();
        if (!written) error_ = written.error().message;
      }
      if (last) return;
    }
  }

  // Write(2)s `bytes`, again for what a short write left; counts the data section's CRC. Flusher, or
  // close() after it stopped.
  Status writeAll(std::string_view bytes) {
    if (!summarizing_) data_crc_ = crc32(data_crc_, bytes);
    offset_ += bytes.size();
    while (!bytes.empty()) {
      const ssize_t n = ::write(fd_, bytes.data(), bytes.size());
      if (n < 0 && errno == EINTR) continue;
      if (n < 0) return Error{"recording to " + path_ + ": " + std::strerror(errno)};
      bytes.remove_prefix(static_cast<std::size_t>(n));
    }
    return {};
  }

  // DataEnd, the summary (schemas, channels, statistics, each group found by a Summary Offset), the
  // footer and the magic.
  std::string summary() {
    summarizing_ = true;
    std::string out;
    const std::size_t data_end = beginRecord(out, kDataEnd);
    put(out, data_crc_);
    endRecord(out, data_end);
    const std::uint64_t summary_start = offset_ + out.size();
    std::array<std::pair<Op, std::size_t>, 3> groups{};  // opcode, start in `out`
    groups[0] = {kSchema, out.size()};
    for (const Channel& c : channels()) schemaRecord(out, c);
    groups[1] = {kChannel, out.size()};
    for (const Channel& c : channels()) channelRecord(out, c);
    groups[2] = {kStatistics, out.size()};
    statisticsRecord(out, stats_);
    const std::size_t summary_end = out.size();
    for (std::size_t g = 0; g < groups.size(); ++g) {
      const std::size_t at = beginRecord(out, kSummaryOffset);
      out.push_back(static_cast<char>(groups[g].first));
      put(out, static_cast<std::uint64_t>(offset_ + groups[g].second));
      put(out, static_cast<std::uint64_t>((g + 1 < groups.size() ? groups[g + 1].second : summary_end) -
                                          groups[g].second));
      endRecord(out, at);
    }
    out.push_back(static_cast<char>(kFooter));  // its length first: the CRC covers it
    put(out, std::uint64_t{8 + 8 + 4});
    put(out, summary_start);
    put(out, static_cast<std::uint64_t>(offset_ + summary_end));  // summary_offset_start
    // From the summary's start through summary_offset_start: everything but the crc field itself.
    const std::size_t summary_in_out = summary_start - offset_;
    put(out, crc32(0, std::string_view(out).substr(summary_in_out)));
    out.append(kMagic);
    return out;
  }

  const std::string path_;
  const int fd_;
  mutable std::mutex mutex_;  // guards pending_, stats_, closed_, error_
  std::condition_variable wake_, drained_;
  std::string pending_;
  Statistics stats_;
  bool closed_ = false;
  std::optional<std::string> error_;
  // The flusher's (then close()'s): bytes written, the data section's CRC.
  std::uint64_t offset_ = 0;
  std::uint32_t data_crc_ = 0;
  bool summarizing_ = false;
  std::thread flusher_;
};

}  // namespace

Result<std::unique_ptr<McapWriter>> McapWriter::create(const std::string& path) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) return Error{"recording to " + path + ": " + std::strerror(errno)};
  return std::unique_ptr<McapWriter>(new FileWriter(path, fd));
}

}  // namespace pursuit::view
