// Internal to dds/: the vendor-neutral half of a DDS backend (dds_bus.hpp). A backend derives from it,
// opens its entities in open() and writes in write(); publish() checks the sample and the writer first,
// and receiving is the listeners' Inbox. publish() from any thread; receive() from the owner's loop.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "inbox.hpp"
#include "pursuit/dds/dds_bus.hpp"

namespace pursuit::dds::detail {

class DdsBackend : public Bus {
 public:
  // `tag` prefixes the backend's log lines ("fastdds", "cyclonedds").
  explicit DdsBackend(const char* tag) : tag_(tag) {}
  DdsBackend(const DdsBackend&) = delete;
  DdsBackend& operator=(const DdsBackend&) = delete;

  // The participant with its topics, readers and writers; an Error names what the vendor refused.
  virtual Status open(const DdsOptions& options) = 0;

  // Refuses what is not well formed (unless DdsOptions::check_writes is off) or has no writer; logs why.
  Status publish(const protocol::Message& message) final;
  std::optional<Delivery> receive(Clock::time_point deadline) final { return inbox_.pop(deadline); }
  std::size_t receiveAll(Clock::time_point deadline, std::vector<Delivery>& out) final {
    return inbox_.popAll(deadline, out);
  }
  std::string vendor() const final { return ddsVendor(); }

 protected:
  virtual bool writes(protocol::Topic t) const = 0;            // a writer on `t` was created
  virtual Status write(const protocol::Message& message) = 0;  // well formed, on a topic it writes

  Inbox inbox_;  // filled by the backend's listeners; outlives them (the derived class's members)
  bool check_writes_ = true;

 private:
  const char* tag_;
};

// The backend of the vendor chosen at build time, not yet opened (one definition per dds/<vendor>/).
std::unique_ptr<DdsBackend> newDdsBackend();

}  // namespace pursuit::dds::detail
