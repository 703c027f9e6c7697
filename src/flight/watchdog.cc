// One watching thread for all of the process's controller watchdogs. A sweep flight used to start
// and join two threads of its own (create()'s watchdog and update()'s); with both cores flying, each
// join waited for the ending thread to get a core, about 1 ms a flight (perf sched, docs/sweeps.md).
#include "flight/watchdog.h"

#include <pthread.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <new>
#include <sstream>
#include <system_error>
#include <vector>

#include "flight/flight.h"
#include "flight/stop.h"

namespace hummingbird {

using Clock = std::chrono::steady_clock;

struct ControllerWatchdog::Impl {
  Clock::duration limit, poll;
  Handler on_stuck;
  double time_limit_s = 0;
  std::string call;
  std::atomic<Clock::rep> armed_at{0};
  std::atomic<double> armed_t{0};
  // The watcher's, under its mutex.
  Clock::rep stop_seen_at = 0;
  bool firing = false;  // on_stuck is running
  bool fired = false;   // on_stuck ran: not watched again
  unsigned long fork_generation = 0;

  // Whether the armed call is stuck at time now; then the message and the stop's signal (0: the
  // time limit). Allocates only then: the watching thread is never inside malloc when the process
  // forks (prepare holds its mutex), which a sanitizer's allocator would not survive in the child.
  bool stuck(Clock::rep now, std::string* message, int* signal) {
    const auto since = armed_at.load(std::memory_order_acquire);
    if (since == 0) {
      stop_seen_at = 0;
      return false;
    }
    const bool over_time = now - since > limit.count();
    const int sig = over_time ? 0 : stop_signal();
    if (!over_time) {
      if (!sig) return false;
      if (!stop_seen_at) stop_seen_at = now;
      const auto grace = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(kStopGrace));
      if (now - stop_seen_at <= grace.count()) return false;
    }
    std::ostringstream msg;
    msg.precision(6);
    if (over_time) {
      msg << "controller " << call << " did not return within controller.time_limit = " << time_limit_s
          << " s at t = " << armed_t.load() << " s";
      *message = msg.str();
    } else {
      msg << "at t = " << armed_t.load() << " s, inside the controller's " << call;
      *message = stop_message(sig, msg.str());
    }
    *signal = sig;
    return true;
  }
};

namespace {

constexpr Clock::duration kLongestPoll = std::chrono::milliseconds(20);

// The watching thread and the watchdogs it watches. Made on first use and never destroyed: at exit
// the thread may still be inside an on_stuck that ends the process.
class Watcher {
 public:
  static Watcher& get() {
    static Watcher* watcher = new Watcher;
    return *watcher;
  }

  void add(ControllerWatchdog::Impl* e) {
    std::unique_lock<std::mutex> lock(mutex_);
    start_locked(lock);
    e->fork_generation = generation_;
    entries_.push_back(e);
    if (e->poll < poll_) wake_.notify_one();  // Its first look comes sooner than the current wait ends.
  }

  void remove(ControllerWatchdog::Impl* e) {
    std::unique_lock<std::mutex> lock(mutex_);
    if (e->fork_generation != generation_) return;  // Made before a fork, in the parent's list.
    fired_.wait(lock, [&] { return !e->firing; });
    entries_.erase(std::remove(entries_.begin(), entries_.end(), e), entries_.end());
    stop_if_idle(lock);
  }

  unsigned long keep() {
    std::unique_lock<std::mutex> lock(mutex_);
    start_locked(lock);
    ++keeps_;
    return generation_;
  }

  void release(unsigned long generation) {
    std::unique_lock<std::mutex> lock(mutex_);
    if (generation != generation_) return;
    --keeps_;
    stop_if_idle(lock);
  }

  bool running() {
    std::lock_guard<std::mutex> lock(mutex_);
    return running_;
  }

 private:
  Watcher() {
    ::pthread_atfork([] { get().mutex_.lock(); }, [] { get().mutex_.unlock(); }, [] { get().forked(); });
  }

  // In the child of a fork, which has none of the parent's threads: the lists start empty.
  void forked() {
    mutex_.unlock();  // Locked by this thread before the fork.
    new (&wake_) std::condition_variable;   // The parent's waiters are not in this process.
    new (&fired_) std::condition_variable;
    new (&started_) std::condition_variable;
    entries_.clear();
    keeps_ = 0;
    running_ = false;
    ++run_;
    ++generation_;
  }

  // Starts the watching thread and waits until it has begun watching (under the mutex, so a fork
  // never catches it in its start-up: inside the sanitizer's thread set-up or the allocator, whose
  // locks the child would inherit held; a test that forked just after KeepWatching hung so under
  // ASan). The thread's number travels by value, nothing is allocated for it. The wait lets go of
  // the mutex: if the last watchdog went meanwhile and ended the new thread, another is started.
  void start_locked(std::unique_lock<std::mutex>& lock) {
    while (!running_) {
      const unsigned long run = ++run_;
      const int error = ::pthread_create(
          &thread_, nullptr,
          [](void* p) -> void* {
            get().watch(reinterpret_cast<unsigned long>(p));
            return nullptr;
          },
          reinterpret_cast<void*>(run));
      if (error)
        throw std::system_error(error, std::generic_category(), "starting the controller watchdog's thread");
      running_ = true;
      started_.wait(lock, [&] { return started_run_ >= run; });
    }
  }

  // Nothing to watch and nobody keeping the thread: it ends, and this thread waits for it. (Never
  // the watching thread itself: while it runs an on_stuck, that watchdog is still in the list.)
  void stop_if_idle(std::unique_lock<std::mutex>& lock) {
    if (!entries_.empty() || keeps_ > 0 || !running_) return;
    ++run_;
    running_ = false;
    const pthread_t ending = thread_;
    lock.unlock();
    wake_.notify_all();
    ::pthread_join(ending, nullptr);
  }

  void watch(unsigned long run) {
    std::unique_lock<std::mutex> lock(mutex_);
    started_run_ = run;
    started_.notify_all();
    while (run == run_) {
      poll_ = kLongestPoll;
      for (const auto* e : entries_) poll_ = std::min(poll_, e->poll);
      wake_.wait_for(lock, poll_);
      if (run != run_) break;
      const auto now = Clock::now().time_since_epoch().count();
      for (auto* e : entries_) {
        std::string message;
        int signal = 0;
        if (e->fired || !e->stuck(now, &message, &signal)) continue;
        e->firing = true;
        lock.unlock();
        e->on_stuck(message, signal);
        lock.lock();
        e->firing = false;
        e->fired = true;
        fired_.notify_all();
        break;  // The list may have changed meanwhile.
      }
    }
  }

  std::mutex mutex_;
  std::condition_variable wake_;   // the thread: a shorter poll, or its end
  std::condition_variable fired_;  // a destructor: on_stuck returned
  std::condition_variable started_;  // start_locked: the thread is watching
  unsigned long started_run_ = 0;    // the number of the last thread to begin watching (they grow)
  std::vector<ControllerWatchdog::Impl*> entries_;
  Clock::duration poll_ = kLongestPoll;
  int keeps_ = 0;
  bool running_ = false;
  pthread_t thread_{};
  unsigned long run_ = 0;         // the running thread's number; a change tells it to end
  unsigned long generation_ = 0;  // counts forks into this process
};

}  // namespace

ControllerWatchdog::ControllerWatchdog(double time_limit_s, Handler on_stuck, const char* call)
    : impl_(std::make_unique<Impl>()) {
  impl_->call = call;
  // The scene caps time_limit far below what a nanosecond count can hold; clamp all the same.
  const double limit = std::min(std::max(time_limit_s, 1e-6), 1e7);
  impl_->time_limit_s = time_limit_s;
  impl_->limit = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(limit));
  impl_->poll = std::min(impl_->limit / 10, kLongestPoll);
  impl_->on_stuck = std::move(on_stuck);
  Watcher::get().add(impl_.get());
}

ControllerWatchdog::~ControllerWatchdog() { Watcher::get().remove(impl_.get()); }

void ControllerWatchdog::arm(double t) {
  impl_->armed_t.store(t);
  impl_->armed_at.store(Clock::now().time_since_epoch().count(), std::memory_order_release);
}
void ControllerWatchdog::disarm() { impl_->armed_at.store(0, std::memory_order_release); }

bool ControllerWatchdog::watching() { return Watcher::get().running(); }

ControllerWatchdog::KeepWatching::KeepWatching() : fork_generation_(Watcher::get().keep()) {}
ControllerWatchdog::KeepWatching::~KeepWatching() { Watcher::get().release(fork_generation_); }

}  // namespace hummingbird
