// What a sample must be to be read at all (issue: hostile input): within the IDL's bounds, every enum a
// known value, every number finite and in its range. A sample that is not is refused, never converted
// into something that is (an unknown phase is not "run over", a long sequence is not cut). The readers
// check what depends on the run (who may write, which agents exist); this is what the wire type alone says.
#pragma once

#include "pursuit/core/result.hpp"
#include "pursuit/protocol/messages.hpp"

namespace pursuit::dds {

// Success when `m` is well formed, else an Error saying why it is refused ("WorldState.phase 7 is not a
// phase"). The writers check their own samples with it too: a publish that would break the contract fails.
Status wellFormed(const protocol::Message& m);

}  // namespace pursuit::dds
