// Clang's thread-safety annotations (https://clang.llvm.org/docs/ThreadSafetyAnalysis.html) and a
// mutex that carries them: with clang and -Wthread-safety, a member marked GUARDED_BY(mutex_)
// that is touched without holding mutex_ is a compile-time warning. Other compilers ignore them.
//
// Classes: Mutex, MutexLock. Threads: any (they are the locks themselves).
#pragma once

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
  std::mutex mutex_;
};

// Holds a Mutex for its scope. A condition variable waits on it (std::condition_variable_any):
// the wait releases and re-takes the lock, which the analysis cannot see, hence the
// NO_THREAD_SAFETY_ANALYSIS on the two methods it calls.
class SCOPED_CAPABILITY MutexLock {
 public:
  explicit MutexLock(Mutex& mutex) ACQUIRE(mutex) : mutex_(mutex) { mutex_.lock(); }
  ~MutexLock() RELEASE() { mutex_.unlock(); }
  MutexLock(const MutexLock&) = delete;
  MutexLock& operator=(const MutexLock&) = delete;

  void lock() NO_THREAD_SAFETY_ANALYSIS { mutex_.lock(); }
  void unlock() NO_THREAD_SAFETY_ANALYSIS { mutex_.unlock(); }

 private:
  Mutex& mutex_;
};

using ConditionVariable = std::condition_variable_any;

}  // namespace yamabico_leg
