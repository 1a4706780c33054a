// What every DDS backend shares (dds_backend.hpp): the checks before a write, and makeDdsBus().
#include <spdlog/spdlog.h>

#include "dds_backend.hpp"
#include "pursuit/dds/validate.hpp"

namespace pursuit::dds {

namespace detail {

Status DdsBackend::publish(const protocol::Message& message) {
  const protocol::Topic t = protocol::topicOf(message);
  const std::string topic(protocol::topicName(t));
  if (check_writes_)
    if (Status valid = wellFormed(message); !valid) {
      spdlog::error("{}: not publishing on {}: {}", tag_, topic, valid.error().message);
      return Error{"not publishing on " + topic + ": " + valid.error().message};
    }
  if (!writes(t)) {
    spdlog::warn("{}: no writer on {} (not in DdsOptions::writes)", tag_, topic);
    return Error{"no writer on " + topic + " (not in DdsOptions::writes)"};
  }
  return write(message);
}

}  // namespace detail

Result<std::unique_ptr<Bus>> makeDdsBus(const DdsOptions& options) {
  std::unique_ptr<detail::DdsBackend> bus = detail::newDdsBackend();
  if (Status opened = bus->open(options); !opened) return opened.error();
  return std::unique_ptr<Bus>(std::move(bus));
}

}  // namespace pursuit::dds
