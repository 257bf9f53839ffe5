// Scoped libtorch intra-op thread count (no libtorch header here: callers
// that only run work in such a scope need not include libtorch).
#pragma once

namespace screener {

// Sets libtorch's intra-op thread count to `threads` (if > 0) for this
// scope and restores it afterwards. With libtorch's OpenMP backend (Debian's
// build; at::get_parallel_info()) the count is per calling thread, so fits on
// other threads and other libtorch users keep theirs; only threads that make
// their first libtorch call meanwhile start from this count.
class TorchThreadsScope {
 public:
  explicit TorchThreadsScope(int threads);
  ~TorchThreadsScope();
  TorchThreadsScope(const TorchThreadsScope&) = delete;
  TorchThreadsScope& operator=(const TorchThreadsScope&) = delete;

 private:
  int previous_ = 0;
};

}  // namespace screener
