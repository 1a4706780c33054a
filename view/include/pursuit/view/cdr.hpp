// The IDL's CDR of a message (idl/pursuit.idl): plain CDR, little endian, behind the 4-byte encapsulation
// header 00 01 00 00 (CDR_LE), every member aligned to its size (at most 8) counted from the header's end;
// strings as their length with the NUL, the bytes and the NUL; sequences as their count and the elements.
// What both vendors put on the wire for these @final types, and what Foxglove's omgidl decoder reads.
#pragma once

#include <string>
#include <string_view>

#include "pursuit/core/result.hpp"
#include "pursuit/protocol/messages.hpp"

namespace pursuit::view {

std::string encodeCdr(const protocol::Message& message);
// Back from bytes of `topic`'s type; the error names the type and what is wrong (too short, a count past
// the IDL's bound, a bad header, bytes left over).
Result<protocol::Message> decodeCdr(protocol::Topic topic, std::string_view bytes);

}  // namespace pursuit::view
