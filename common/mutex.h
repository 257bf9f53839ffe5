// Mutexes that clang's thread-safety analysis can check (-Wthread-safety),
// after leveldb's port::Mutex and thread_annotations.h.
//
// Declare what a mutex guards and what a function needs, and clang proves it
// at compile time (tests/lint/thread_safety.py runs the analysis):
//
//   Mutex mu_;
//   std::vector<int> items_ GUARDED_BY(mu_);
//   void AddLocked(int x) REQUIRES(mu_);
//   void Add(int x) {
//     MutexLock lock(&mu_);
//     AddLocked(x);
//   }
//
// The macros expand to nothing on compilers without the attributes (gcc), so
// they cost nothing there. The types add no behaviour to std::mutex and
// std::shared_mutex.
//
// Thread-safety: as std::mutex / std::shared_mutex. Not copyable or movable.
#pragma once

#include <condition_variable>
#include <mutex>
#include <shared_mutex>

#if defined(__clang__)
#define SCREENER_THREAD_ANNOTATION_(x) __attribute__((x))
#else
#define SCREENER_THREAD_ANNOTATION_(x)
#endif

// A type that is a lock (a capability named `x`, e.g. "mutex").
#define CAPABILITY(x) SCREENER_THREAD_ANNOTATION_(capability(x))
// An RAII type that holds a capability for its lifetime.
#define SCOPED_CAPABILITY SCREENER_THREAD_ANNOTATION_(scoped_lockable)
// A member that may be read or written only with the capability held.
#define GUARDED_BY(x) SCREENER_THREAD_ANNOTATION_(guarded_by(x))
// A pointer whose pointee may be used only with the capability held.
#define PT_GUARDED_BY(x) SCREENER_THREAD_ANNOTATION_(pt_guarded_by(x))
// The caller must hold the capability exclusively / at least shared.
#define REQUIRES(...) SCREENER_THREAD_ANNOTATION_(requires_capability(__VA_ARGS__))
#define REQUIRES_SHARED(...) SCREENER_THREAD_ANNOTATION_(requires_shared_capability(__VA_ARGS__))
// The function acquires / releases the capability (exclusive or shared).
#define ACQUIRE(...) SCREENER_THREAD_ANNOTATION_(acquire_capability(__VA_ARGS__))
#define ACQUIRE_SHARED(...) SCREENER_THREAD_ANNOTATION_(acquire_shared_capability(__VA_ARGS__))
#define RELEASE(...) SCREENER_THREAD_ANNOTATION_(release_capability(__VA_ARGS__))
#define RELEASE_SHARED(...) SCREENER_THREAD_ANNOTATION_(release_shared_capability(__VA_ARGS__))
#define RELEASE_GENERIC(...) SCREENER_THREAD_ANNOTATION_(release_generic_capability(__VA_ARGS__))
// The caller must not hold the capability (the function takes it).
#define EXCLUDES(...) SCREENER_THREAD_ANNOTATION_(locks_excluded(__VA_ARGS__))
// Opts a function out of the analysis; say why next to it.
#define NO_THREAD_SAFETY_ANALYSIS SCREENER_THREAD_ANNOTATION_(no_thread_safety_analysis)

namespace screener {

// An exclusive lock (std::mutex).
class CAPABILITY("mutex") Mutex {
 public:
  Mutex() = default;
  Mutex(const Mutex&) = delete;
  Mutex& operator=(const Mutex&) = delete;

  void Lock() ACQUIRE() { mu_.lock(); }
  void Unlock() RELEASE() { mu_.unlock(); }

 private:
  friend class CondVar;
  std::mutex mu_;
};

// A condition variable over a Mutex (std::condition_variable): Wait()
// releases `mu` while it sleeps and holds it again when it returns; wake-ups
// may be spurious, so wait in a loop on the condition.
class CondVar {
 public:
  CondVar() = default;
  CondVar(const CondVar&) = delete;
  CondVar& operator=(const CondVar&) = delete;

  void Wait(Mutex* mu) REQUIRES(mu) {
    std::unique_lock<std::mutex> lock(mu->mu_, std::adopt_lock);
    cv_.wait(lock);
    lock.release();  // still held: the caller's MutexLock releases it
  }
  void Signal() { cv_.notify_one(); }
  void SignalAll() { cv_.notify_all(); }

 private:
  std::condition_variable cv_;
};

// A reader-writer lock (std::shared_mutex): one writer or many readers.
class CAPABILITY("shared_mutex") SharedMutex {
 public:
  SharedMutex() = default;
  SharedMutex(const SharedMutex&) = delete;
  SharedMutex& operator=(const SharedMutex&) = delete;

  void Lock() ACQUIRE() { mu_.lock(); }
  void Unlock() RELEASE() { mu_.unlock(); }
  void LockShared() ACQUIRE_SHARED() { mu_.lock_shared(); }
  void UnlockShared() RELEASE_SHARED() { mu_.unlock_shared(); }

 private:
  std::shared_mutex mu_;
};

// Holds `mu` from construction to destruction.
class SCOPED_CAPABILITY MutexLock {
 public:
  explicit MutexLock(Mutex* mu) ACQUIRE(mu) : mu_(mu) { mu_->Lock(); }
  ~MutexLock() RELEASE() { mu_->Unlock(); }
  MutexLock(const MutexLock&) = delete;
  MutexLock& operator=(const MutexLock&) = delete;

 private:
  Mutex* const mu_;
};

// Holds `mu` exclusively from construction to destruction.
class SCOPED_CAPABILITY WriterMutexLock {
 public:
  explicit WriterMutexLock(SharedMutex* mu) ACQUIRE(mu) : mu_(mu) { mu_->Lock(); }
  ~WriterMutexLock() RELEASE() { mu_->Unlock(); }
  WriterMutexLock(const WriterMutexLock&) = delete;
  WriterMutexLock& operator=(const WriterMutexLock&) = delete;

 private:
  SharedMutex* const mu_;
};

// Holds `mu` shared from construction to destruction.
class SCOPED_CAPABILITY ReaderMutexLock {
 public:
  explicit ReaderMutexLock(SharedMutex* mu) ACQUIRE_SHARED(mu) : mu_(mu) { mu_->LockShared(); }
  ~ReaderMutexLock() RELEASE() { mu_->UnlockShared(); }
  ReaderMutexLock(const ReaderMutexLock&) = delete;
  ReaderMutexLock& operator=(const ReaderMutexLock&) = delete;

 private:
  SharedMutex* const mu_;
};

}  // namespace screener
