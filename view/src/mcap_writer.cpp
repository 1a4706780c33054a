// MCAP (mcap.hpp). Placeholder: the writer and reader follow.
#include "pursuit/view/mcap.hpp"

namespace pursuit::view {

Result<std::unique_ptr<McapWriter>> McapWriter::create(const std::string& path) {
  return Error{"recording to " + path + ": not implemented"};
}
Result<std::unique_ptr<McapReader>> McapReader::open(const std::string& path) {
  return Error{"reading " + path + ": not implemented"};
}

}  // namespace pursuit::view
