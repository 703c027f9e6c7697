// The controller watchdog: one watching thread for all watchdogs, a stuck call caught within its
// limit, a call that returns in time never reported, the thread kept or ended as asked, and a forked
// child watching its own calls.
#include "flight/watchdog.h"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <dirent.h>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "flight/stop.h"

namespace hummingbird {
namespace {

// The process's threads now (/proc/self/task).
int threads() {
  int n = 0;
  DIR* d = ::opendir("/proc/self/task");
  while (const dirent* e = ::readdir(d)) n += e->d_name[0] != '.';
  ::closedir(d);
  return n;
}

// What on_stuck was told, for the thread that waits on it.
struct Reports {
  std::mutex mutex;
  std::vector<std::string> messages;
  std::atomic<int> count{0};
  ControllerWatchdog::Handler handler() {
    return [this](const std::string& message, int signal) {
      std::lock_guard<std::mutex> lock(mutex);
      messages.push_back(message + " [" + std::to_string(signal) + "]");
      ++count;
    };
  }
  bool wait_for(int n, double seconds) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    while (count < n && std::chrono::steady_clock::now() < end)
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    return count >= n;
  }
};

TEST(ControllerWatchdog, AStuckCallIsReportedOnceWithItsCallAndTime) {
  Reports r;
  {
    ControllerWatchdog w(0.05, r.handler(), "create()");
    const auto t0 = std::chrono::steady_clock::now();
    w.arm(1.25);
    ASSERT_TRUE(r.wait_for(1, 5));
    const double after = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    EXPECT_GE(after, 0.05);
    EXPECT_LT(after, 0.5);  // The limit and a poll (a tenth of it), with room for a loaded machine.
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    w.disarm();
  }
  ASSERT_EQ(r.messages.size(), 1u);  // Not watched again once reported.
  EXPECT_EQ(r.messages[0],
            "controller create() did not return within controller.time_limit = 0.05 s at t = 1.25 s [0]");
}

TEST(ControllerWatchdog, CallsThatReturnInTimeAreNeverReported) {
  Reports r;
  ControllerWatchdog w(0.05, r.handler());
  for (int i = 0; i < 200; ++i) {  // 0.4 s of calls, each well inside the limit.
    w.arm(i * 0.01);
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
    w.disarm();
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  EXPECT_EQ(r.count, 0);
}

TEST(ControllerWatchdog, OnlyTheStuckOneOfTwoIsReported) {
  Reports r;
  ControllerWatchdog quick(0.05, r.handler(), "quick()");
  ControllerWatchdog slow(0.05, r.handler(), "slow()");
  slow.arm(2);
  for (int i = 0; i < 50; ++i) {
    quick.arm(i);
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
    quick.disarm();
  }
  ASSERT_TRUE(r.wait_for(1, 5));
  slow.disarm();
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  ASSERT_EQ(r.count, 1);
  EXPECT_NE(r.messages[0].find("controller slow()"), std::string::npos) << r.messages[0];
}

TEST(ControllerWatchdog, AStopRequestEndsACallAfterTheGrace) {
  Reports r;
  {
    ControllerWatchdog w(100, r.handler());
    w.arm(3);
    const auto t0 = std::chrono::steady_clock::now();
    request_stop(SIGTERM);
    ASSERT_TRUE(r.wait_for(1, 5));
    const double after = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    clear_stop();
    w.disarm();
    EXPECT_GE(after, kStopGrace);
    EXPECT_LT(after, kStopGrace + 0.5);
  }
  EXPECT_NE(r.messages[0].find("inside the controller's update()"), std::string::npos) << r.messages[0];
  EXPECT_NE(r.messages[0].find("[15]"), std::string::npos) << r.messages[0];
}

// The class's point: however many watchdogs come and go, one thread watches, and none is started
// or joined while a KeepWatching lives; without one, the last watchdog ends the thread.
TEST(ControllerWatchdog, OneThreadWatchesThemAllAndEndsWhenNothingIsLeft) {
  ASSERT_FALSE(ControllerWatchdog::watching());
  const int before = threads();
  {
    const ControllerWatchdog::KeepWatching keep;
    EXPECT_TRUE(ControllerWatchdog::watching());
    EXPECT_EQ(threads(), before + 1);
    Reports r;
    std::vector<std::thread> flights;
    std::atomic<int> most{0}, started{0};
    for (int j = 0; j < 4; ++j)
      flights.emplace_back([&] {
        // All four alive at once before any flies (on a loaded machine the first could otherwise
        // finish its 500 before the last starts, and fewer threads would be counted).
        ++started;
        while (started < 4) std::this_thread::yield();
        for (int i = 0; i < 500; ++i) {
          ControllerWatchdog create(1, r.handler(), "create()");
          create.arm(0);
          create.disarm();
          ControllerWatchdog update(1, r.handler());
          update.arm(0);
          update.disarm();
          int n = threads(), m = most;
          while (n > m && !most.compare_exchange_weak(m, n)) {
          }
        }
      });
    for (auto& t : flights) t.join();
    EXPECT_EQ(most, before + 1 + 4);  // The four flights' threads and one watching thread.
    EXPECT_EQ(r.count, 0);
    EXPECT_TRUE(ControllerWatchdog::watching());  // Kept between watchdogs.
  }
  EXPECT_FALSE(ControllerWatchdog::watching());
  EXPECT_EQ(threads(), before);
  {
    ControllerWatchdog w(1, nullptr);
    EXPECT_TRUE(ControllerWatchdog::watching());
  }
  EXPECT_FALSE(ControllerWatchdog::watching());
}

// The child's exit status, or -1 when it had not exited within `seconds` (it is then killed): a child
// hung on a lock it inherited fails the test at once instead of holding it until ctest's timeout.
int exit_status_within(pid_t child, double seconds) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  int status = 0;
  while (::waitpid(child, &status, WNOHANG) == 0) {
    if (std::chrono::steady_clock::now() > end) {
      ::kill(child, SIGKILL);
      ::waitpid(child, &status, 0);
      return -1;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

// A child forked right after the watching thread was started (the window in which the thread is
// still being set up: its stack, the sanitizer's or the allocator's state) starts and uses a
// watching thread of its own. Many times over, each with a thread started afresh, so the window is
// hit often; before the start waited for the thread to be watching, about 3 % of such forks hung
// under ASan and load.
TEST(ControllerWatchdog, AForkJustAfterTheWatchingThreadStartsGivesAWorkingChild) {
  ASSERT_FALSE(ControllerWatchdog::watching());
  for (int k = 0; k < 40; ++k) {
    pid_t child = -1;
    {
      const ControllerWatchdog::KeepWatching keep;
      child = ::fork();
      ASSERT_GE(child, 0);
      if (child == 0) {
        Reports r;
        int code = 0;
        {
          ControllerWatchdog w(0.01, r.handler());
          w.arm(0);
          if (!r.wait_for(1, 5)) code |= 1;
          w.disarm();
        }
        ::_exit(code);
      }
    }
    ASSERT_EQ(exit_status_within(child, 20), 0) << "fork " << k << " of 40";
    ASSERT_FALSE(ControllerWatchdog::watching());
  }
}

// A child forked while the parent's thread watches has no such thread: it starts its own for its
// own calls, and a stuck call there is still caught.
TEST(ControllerWatchdog, AForkedChildWatchesItsOwnCalls) {
  Reports parent_reports;
  const ControllerWatchdog::KeepWatching keep;
  ControllerWatchdog parents(10, parent_reports.handler());
  parents.arm(0);
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    int code = ControllerWatchdog::watching() ? 1 : 0;  // The parent's thread is not here.
    Reports r;
    {
      ControllerWatchdog w(0.05, r.handler());
      if (!ControllerWatchdog::watching()) code |= 2;
      w.arm(7);
      if (!r.wait_for(1, 5)) code |= 4;
      w.disarm();
    }
    if (ControllerWatchdog::watching()) code |= 8;  // Ended with its last watchdog.
    ::_exit(code);
  }
  EXPECT_EQ(exit_status_within(child, 20), 0);
  parents.disarm();
  EXPECT_EQ(parent_reports.count, 0);
  EXPECT_TRUE(ControllerWatchdog::watching());
}

}  // namespace
}  // namespace hummingbird
