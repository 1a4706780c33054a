// The IDL's CDR (cdr.hpp). Placeholder: the codec follows.
#include "pursuit/view/cdr.hpp"

namespace pursuit::view {

std::string encodeCdr(const protocol::Message&) { return std::string("\0\1\0\0", 4); }

Result<protocol::Message> decodeCdr(protocol::Topic topic, std::string_view) {
  return Error{"decoding " + std::string(protocol::topicName(topic)) + ": not implemented"};
}

}  // namespace pursuit::view
