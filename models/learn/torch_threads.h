// Scoped libtorch intra-op thread count (no libtorch header here: libtorch is
// reached through the plugin, common/torch_plugin.h, which a scope opens).
#pragma once

namespace screener {

// The plugin's entry points for libtorch's thread count (models/torch/plugin.cpp).
inline constexpr char kTorchGetThreadsSymbol[] = "screener_torch_get_num_threads";
inline constexpr char kTorchSetThreadsSymbol[] = "screener_torch_set_num_threads";
using TorchGetThreadsFn = int (*)();
using TorchSetThreadsFn = void (*)(int threads);

// Sets libtorch's intra-op thread count to `threads` (if > 0) for this
// scope and restores it afterwards. With libtorch's OpenMP backend (Debian's
// build; at::get_parallel_info()) the count is per calling thread, so fits on
// other threads and other libtorch users keep theirs; only threads that make
// their first libtorch call meanwhile start from this count. A scope opens the
// libtorch plugin, so that work inside it that reaches libtorch runs at this
// count; when the plugin cannot be opened only OpenBLAS's count is set.
// A scope whose work cannot reach libtorch (the OpenBLAS DQN backend) passes
// Libtorch::kIfOpen: it sets libtorch's count only if the plugin is already
// open, so a program that needs no libtorch never opens it.
class TorchThreadsScope {
 public:
  enum class Libtorch { kOpen, kIfOpen };
  explicit TorchThreadsScope(int threads, Libtorch libtorch = Libtorch::kOpen);
  ~TorchThreadsScope();
  TorchThreadsScope(const TorchThreadsScope&) = delete;
  TorchThreadsScope& operator=(const TorchThreadsScope&) = delete;

 private:
  int previous_ = 0;
  TorchSetThreadsFn restore_ = nullptr;  // set when the plugin's count was changed
};

}  // namespace screener
