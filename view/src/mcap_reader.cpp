// The MCAP reader (mcap.hpp): the records in file order, one at a time from a buffered FILE, the
// recording's channels matched to ours by topic. A file that ends inside a record (cut by SIGKILL or a full
// disk) ends at the last complete one, truncated(); a record whose fields do not fit it is an error.
#include <sys/stat.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <map>
#include <set>

#include "mcap_format.hpp"
#include "pursuit/view/mcap.hpp"

namespace pursuit::view {

namespace {

using namespace mcap;  // NOLINT(google-build-using-namespace): the format's pieces

// The fields of one record's content, each read checked against its end.
class Fields {
 public:
  explicit Fields(std::string_view content) : in_(content) {}
  template <typename T>
  bool value(T& v) {
    if (in_.size() - at_ < sizeof(T)) return false;
    v = get<T>(in_.data() + at_);
    at_ += sizeof(T);
    return true;
  }
  bool text(std::string& s) {
    std::uint32_t n = 0;
    if (!value(n) || in_.size() - at_ < n) return false;
    s.assign(in_.data() + at_, n);
    at_ += n;
    return true;
  }
  std::string_view rest() const { return in_.substr(at_); }

 private:
  std::string_view in_;
  std::size_t at_ = 0;
};

class FileReader final : public McapReader {
 public:
  FileReader(std::string path, std::FILE* file, std::uint64_t size)
      : path_(std::move(path)), file_(file), size_(size) {}
  ~FileReader() override { std::fclose(file_); }

  // After the magic: the Header, then the records before the first message (the schemas and channels).
  Status start() {
    offset_ = kMagic.size();
    auto got = readRecord();
    if (!got) return got.error();
    if (got.value() && op_ != kHeader) return broken("the first record is not a Header");
    auto first = next();  // reads up to the first message of ours, or the end
    if (!first) return first.error();
    lookahead_ = std::move(first).value();
    return {};
  }

  Result<std::optional<ChannelMessage>> next() override {
    if (lookahead_) return std::exchange(lookahead_, std::nullopt);
    while (!ended_) {
      auto got = readRecord();
      if (!got) return got.error();
      if (!got.value()) break;
      auto message = take();
      if (!message) return message.error();
      if (message.value()) return message;
    }
    ended_ = true;
    return std::optional<ChannelMessage>{};
  }

  bool truncated() const override { return !footer_; }
  bool hasChannel(std::uint16_t channel) const override {
    for (const auto& [file_id, ours] : channels_)
      if (ours == channel) return true;
    return false;
  }

 private:
  // The next record into op_ and content_: false at the end of the file or inside a record (cut).
  Result<bool> readRecord() {
    record_at_ = offset_;
    char prefix[kRecordPrefix];
    bool whole = readExactly(prefix, sizeof prefix);
    if (whole) {
      op_ = static_cast<std::uint8_t>(prefix[0]);
      const auto length = get<std::uint64_t>(prefix + 1);
      if (op_ == 0) return broken("opcode 0");
      whole = length <= size_ - offset_;  // or cut inside this record
      if (whole && !read(op_)) {
        content_.clear();  // passed over, not read: the schemas are most of a short recording
        whole = std::fseek(file_, static_cast<long>(length), SEEK_CUR) == 0;
        offset_ += length;
      } else if (whole) {
        content_.resize(length);
        whole = readExactly(content_.data(), length);
      }
    }
    ended_ = ended_ || !whole;
    return whole;
  }

  static bool read(std::uint8_t op) {
    return op == kHeader || op == kChannel || op == kMessage || op == kFooter || op == kDataEnd ||
           op == kChunk;
  }

  bool readExactly(char* into, std::size_t n) {
    const std::size_t got = std::fread(into, 1, n, file_);
    offset_ += got;
    return got == n;
  }

  // What the record just read means: a message of ours, nothing (a record to pass over), or an error.
  Result<std::optional<ChannelMessage>> take() {
    switch (op_) {
      case kChannel: {
        if (Status s = onChannel(); !s) return s.error();
        break;
      }
      case kMessage:
        return onMessage();
      case kChunk:
        return broken("a Chunk (chunked or compressed recordings are not read)");
      case kDataEnd:
        data_ended_ = true;
        break;
      case kFooter:
        return onFooter();
      case kHeader:
        return broken("a second Header");
      default:
        break;  // schemas (ours are known), indexes, statistics, attachments, metadata, private
    }
    return std::optional<ChannelMessage>{};
  }

  Status onChannel() {
    Fields f(content_);
    std::uint16_t id = 0, schema_id = 0;
    std::string topic, encoding;
    if (!f.value(id) || !f.value(schema_id) || !f.text(topic) || !f.text(encoding))
      return broken("a Channel record too short for its fields");
    known_.insert(id);
    const Channel* ours = findChannel(topic);
    if (ours == nullptr) return {};  // another tool's channel: its messages are passed over
    if (encoding != ours->encoding)
      return broken("channel '" + topic + "' is encoded '" + encoding + "', not '" + ours->encoding + "'");
    channels_[id] = ours->id;
    return {};
  }

  Result<std::optional<ChannelMessage>> onMessage() {
    if (data_ended_) return broken("a Message after DataEnd");
    Fields f(content_);
    ChannelMessage m;
    std::uint16_t file_channel = 0;
    std::uint32_t sequence = 0;
    if (!f.value(file_channel) || !f.value(sequence) || !f.value(m.log_time_ns) ||
        !f.value(m.publish_time_ns))
      return broken("a Message record too short for its fields");
    if (!known_.contains(file_channel))
      return broken("a Message on channel " + std::to_string(file_channel) + " before its Channel record");
    const auto ours = channels_.find(file_channel);
    if (ours == channels_.end()) return std::optional<ChannelMessage>{};
    m.channel = ours->second;
    m.data.assign(f.rest());
    return std::optional<ChannelMessage>{std::move(m)};
  }

  Result<std::optional<ChannelMessage>> onFooter() {
    char magic[kMagic.size()];
    if (readExactly(magic, sizeof magic) && std::string_view(magic, sizeof magic) == kMagic) footer_ = true;
    ended_ = true;
    return std::optional<ChannelMessage>{};
  }

  Error broken(const std::string& why) const {
    return Error{path_ + ": broken MCAP at byte " + std::to_string(record_at_) + ": " + why};
  }

  const std::string path_;
  std::FILE* const file_;
  const std::uint64_t size_;
  std::uint64_t offset_ = 0, record_at_ = 0;
  std::uint8_t op_ = 0;
  std::string content_;
  std::map<std::uint16_t, std::uint16_t> channels_;  // the file's channel id: ours
  std::set<std::uint16_t> known_;                    // every channel id a Channel record declared
  std::optional<ChannelMessage> lookahead_;          // the first message, read by start()
  bool data_ended_ = false, ended_ = false, footer_ = false;
};

}  // namespace

Result<std::unique_ptr<McapReader>> McapReader::open(const std::string& path) {
  std::FILE* file = std::fopen(path.c_str(), "rbe");
  if (file == nullptr) return Error{"reading " + path + ": " + std::strerror(errno)};
  struct stat st {};
  char magic[kMagic.size()];
  if (fstat(fileno(file), &st) != 0 || !S_ISREG(st.st_mode) ||
      std::fread(magic, 1, sizeof magic, file) != sizeof magic ||
      std::string_view(magic, sizeof magic) != kMagic) {
    std::fclose(file);
    return Error{path + " is not an MCAP file (it does not begin with MCAP's magic)"};
  }
  auto reader = std::make_unique<FileReader>(path, file, static_cast<std::uint64_t>(st.st_size));
  if (Status started = reader->start(); !started) return started.error();
  return std::unique_ptr<McapReader>(std::move(reader));
}

}  // namespace pursuit::view
