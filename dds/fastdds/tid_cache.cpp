// Fast DDS 2.9 calls syscall(SYS_gettid) on every heartbeat and data submessage it receives
// (WriterProxy::get_thread_id), ~290 system calls per lockstep tick of the paper scenario; in a
// virtualised guest each one is a costly exit to the kernel. This process provides `syscall` itself: a
// thread's id is asked of the kernel once and then answered from a thread-local cache; every other
// system call is passed to the C library's `syscall` unchanged. Measured here: 8–11 % more lockstep
// ticks/s and ~30 % lower agreement latency on Fast DDS (docs/benchmarks.md).
#include "tid_cache.hpp"

#include <dlfcn.h>
#include <pthread.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <atomic>
#include <cstdarg>

namespace {

thread_local long t_tid = 0;  // 0: not asked yet

using SyscallFn = long (*)(long, ...);
std::atomic<SyscallFn> g_next{nullptr};  // the C library's syscall

SyscallFn next() {
  SyscallFn fn = g_next.load(std::memory_order_acquire);
  if (!fn) {  // a race only looks the same symbol up twice
    fn = reinterpret_cast<SyscallFn>(dlsym(RTLD_NEXT, "syscall"));
    g_next.store(fn, std::memory_order_release);
  }
  return fn;
}

void forgetInChild() { t_tid = 0; }  // the forking thread is the child's only thread, with a new id

}  // namespace

// The system call number and up to six arguments, as the C library's own `syscall` takes them.
extern "C" long syscall(long number, ...) noexcept {
  if (number == SYS_gettid) {  // the hot case: no arguments to read
    if (t_tid == 0) t_tid = next()(SYS_gettid);
    return t_tid;
  }
  std::va_list ap;
  va_start(ap, number);
  long a[6];
  for (long& x : a) x = va_arg(ap, long);
  va_end(ap);
  return next()(number, a[0], a[1], a[2], a[3], a[4], a[5]);
}

namespace pursuit::dds::fastdds {

void installTidCache() {
  static const bool installed = [] { return pthread_atfork(nullptr, nullptr, forgetInChild) == 0; }();
  (void)installed;
}

}  // namespace pursuit::dds::fastdds
