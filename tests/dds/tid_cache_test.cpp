// The Fast DDS build's `syscall` (dds/fastdds/tid_cache.cpp): gettid from a per-thread cache that is
// right in every thread and after fork(), every other system call passed on unchanged. The expected
// values come from the C library's own wrappers (gettid(), getpid()), which do not go through `syscall`.
#include "tid_cache.hpp"

#include <gtest/gtest.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

#include <set>
#include <thread>
#include <vector>

namespace {

TEST(TidCache, AnswersEachThreadWithItsOwnId) {
  pursuit::dds::fastdds::installTidCache();
  EXPECT_EQ(syscall(SYS_gettid), gettid());
  EXPECT_EQ(syscall(SYS_gettid), gettid());  // now from the cache
  std::vector<long> seen(4), real(4);
  std::vector<std::thread> threads;
  for (std::size_t i = 0; i < seen.size(); ++i)
    threads.emplace_back([&, i] {
      seen[i] = syscall(SYS_gettid);
      real[i] = gettid();
    });
  for (auto& t : threads) t.join();
  EXPECT_EQ(seen, real);
  std::set<long> distinct(seen.begin(), seen.end());
  distinct.insert(gettid());
  EXPECT_EQ(distinct.size(), seen.size() + 1);
}

TEST(TidCache, PassesOtherCallsOnWithTheirArguments) {
  EXPECT_EQ(syscall(SYS_getpid), getpid());
  int fds[2];
  ASSERT_EQ(pipe(fds), 0);
  const char text[] = "pursuit";
  EXPECT_EQ(syscall(SYS_write, fds[1], text, sizeof text), static_cast<long>(sizeof text));
  char back[sizeof text] = {};
  EXPECT_EQ(read(fds[0], back, sizeof back), static_cast<ssize_t>(sizeof back));
  EXPECT_STREQ(back, text);
  EXPECT_EQ(syscall(SYS_close, fds[0]), 0);
  EXPECT_EQ(syscall(SYS_close, fds[1]), 0);
  EXPECT_EQ(syscall(SYS_close, fds[1]), -1);  // errors come back as from the C library
  EXPECT_EQ(errno, EBADF);
}

TEST(TidCache, ForgetsTheParentsIdInAForkedChild) {
  pursuit::dds::fastdds::installTidCache();
  const long parent = syscall(SYS_gettid);  // cached in this thread
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) _exit(syscall(SYS_gettid) == gettid() && syscall(SYS_gettid) != parent ? 0 : 1);
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0);
}

}  // namespace
