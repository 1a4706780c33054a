// Internal to the Fast DDS backend: the generated type support of a wire type, with a deserialize() that
// refuses a malformed sample instead of throwing. fastddsgen 2.x catches only NotEnoughMemoryException, so
// a sample with a bad encapsulation header (BadParamException, found by tests/fuzz/wire_fuzz.cpp) would
// leave take_next_sample() on a Fast DDS thread and end the process. Fast DDS drops a sample whose
// deserialize() returns false. Any thread, as the generated type.
#pragma once

#include <fastcdr/exceptions/Exception.h>
#include <fastdds/rtps/common/SerializedPayload.h>

namespace pursuit::dds::fastdds {

template <typename Generated>
class CheckedType final : public Generated {
 public:
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override {
    try {
      return Generated::deserialize(payload, data);
    } catch (const eprosima::fastcdr::exception::Exception&) {
      return false;
    }
  }
};

}  // namespace pursuit::dds::fastdds
