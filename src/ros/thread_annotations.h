// Clang's thread-safety annotations (https://clang.llvm.org/docs/ThreadSafetyAnalysis.html) and a
// mutex that carries them: with clang and -Wthread-safety, a member marked GUARDED_BY(mutex_)
// that is touched without holding mutex_ is a compile-time warning. Other compilers ignore them.
//
// Classes: Mutex, MutexLock. Threads: any (they are the locks themselves).
#pragma once

#include <chrono>
#include <condition_variable>
#include <mutex>

#if defined(__clang__)
#define YAMABICO_THREAD_ANNOTATION(x) __attribute__((x))
#else
#define YAMABICO_THREAD_ANNOTATION(x)
#endif

#define CAPABILITY(x) YAMABICO_THREAD_ANNOTATION(capability(x))
#define SCOPED_CAPABILITY YAMABICO_THREAD_ANNOTATION(scoped_lockable)
#define GUARDED_BY(x) YAMABICO_THREAD_ANNOTATION(guarded_by(x))
#define REQUIRES(...) YAMABICO_THREAD_ANNOTATION(requires_capability(__VA_ARGS__))
#define ACQUIRE(...) YAMABICO_THREAD_ANNOTATION(acquire_capability(__VA_ARGS__))
#define RELEASE(...) YAMABICO_THREAD_ANNOTATION(release_capability(__VA_ARGS__))
#define EXCLUDES(...) YAMABICO_THREAD_ANNOTATION(locks_excluded(__VA_ARGS__))
#define NO_THREAD_SAFETY_ANALYSIS YAMABICO_THREAD_ANNOTATION(no_thread_safety_analysis)

namespace yamabico_leg {

// std::mutex with the capability annotation (libstdc++'s own has none).
class CAPABILITY("mutex") Mutex {
 public:
  void lock() ACQUIRE() { mutex_.lock(); }
  void unlock() RELEASE() { mutex_.unlock(); }

 private:
  friend class ConditionVariable;
  std::mutex mutex_;
};

// Holds a Mutex for its scope. A ConditionVariable waits on it: the wait releases and re-takes
// the lock, which the analysis cannot see (predicates are marked NO_THREAD_SAFETY_ANALYSIS).
class SCOPED_CAPABILITY MutexLock {
 public:
  explicit MutexLock(Mutex& mutex) ACQUIRE(mutex) : mutex_(mutex) { mutex_.lock(); }
  ~MutexLock() RELEASE() { mutex_.unlock(); }
  MutexLock(const MutexLock&) = delete;
  MutexLock& operator=(const MutexLock&) = delete;

  void lock() NO_THREAD_SAFETY_ANALYSIS { mutex_.lock(); }
  void unlock() NO_THREAD_SAFETY_ANALYSIS { mutex_.unlock(); }

 private:
  friend class ConditionVariable;
  Mutex& mutex_;
};

// std::condition_variable waiting on a MutexLock's std::mutex itself. (Not
// std::condition_variable_any, which takes a mutex of its own and copies a shared_ptr at every
// wait: the control thread waits at every tick, bench/results.md item 8.)
class ConditionVariable {
 public:
  void notify_one() noexcept { cv_.notify_one(); }
  void notify_all() noexcept { cv_.notify_all(); }

  template <typename Predicate>
  void wait(MutexLock& lock, Predicate ready) {
    Adopted native(lock);
    cv_.wait(native.lock, ready);
  }
  // False when `timeout` passed and `ready()` is still false.
  template <typename Rep, typename Period, typename Predicate>
  bool wait_for(MutexLock& lock, const std::chrono::duration<Rep, Period>& timeout,
                Predicate ready) {
    Adopted native(lock);
    return cv_.wait_for(native.lock, timeout, ready);
  }

 private:
  // The MutexLock's mutex as a std::unique_lock for the wait, handed back (still locked) after it.
  struct Adopted {
    explicit Adopted(MutexLock& held) : lock(held.mutex_.mutex_, std::adopt_lock) {}
    ~Adopted() { lock.release(); }
    std::unique_lock<std::mutex> lock;
  };
  std::condition_variable cv_;
};

}  // namespace yamabico_leg
