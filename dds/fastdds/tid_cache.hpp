// Internal to dds/fastdds: a per-thread cache of the kernel thread id (see tid_cache.cpp).
#pragma once

namespace pursuit::dds::fastdds {

// Makes sure the cache is linked in and forgets cached ids in the child of a fork(). Idempotent.
void installTidCache();

}  // namespace pursuit::dds::fastdds
