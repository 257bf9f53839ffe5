#include "models/learn/torch_threads.h"

#include <dlfcn.h>

#include "common/torch_plugin.h"

namespace screener {
namespace {

struct ThreadFns {
  TorchGetThreadsFn get = nullptr;
  TorchSetThreadsFn set = nullptr;
};

// libtorch's thread functions in the plugin, opening it (a kOpen scope's work
// may reach libtorch); both null when it cannot be opened: then nothing here
// runs libtorch, and whatever needs it reports the plugin's error itself.
ThreadFns PluginThreadFns() {
  auto get = TorchPluginFunction<TorchGetThreadsFn>(kTorchGetThreadsSymbol, "libtorch threads");
  auto set = TorchPluginFunction<TorchSetThreadsFn>(kTorchSetThreadsSymbol, "libtorch threads");
  if (!get.ok() || !set.ok()) return {};
  return {*get, *set};
}

}  // namespace

TorchThreadsScope::TorchThreadsScope(int threads, Libtorch libtorch) {
  if (threads <= 0) return;
  const bool open = libtorch == Libtorch::kOpen || TorchPluginLoaded();
  const ThreadFns fns = open ? PluginThreadFns() : ThreadFns{};
  if (fns.set != nullptr) {
    previous_ = fns.get();
    restore_ = fns.set;
    fns.set(threads);
  }
  // libtorch computes matrix products in whatever BLAS libblas.so.3 is;
  // OpenBLAS's pthread build keeps its own pool (one thread per core by
  // default) that at::set_num_threads does not reach. Single-threaded
  // scopes run side by side on worker threads, so they ask OpenBLAS for one
  // thread too (process-wide; not restored, since concurrent scopes would
  // race). Other BLAS builds lack the symbol and are left alone.
  if (threads == 1) {
    using SetThreads = void (*)(int);
    if (auto* set = reinterpret_cast<SetThreads>(dlsym(RTLD_DEFAULT, "openblas_set_num_threads")))
      set(1);
  }
}

TorchThreadsScope::~TorchThreadsScope() {
  if (restore_ != nullptr && previous_ > 0) restore_(previous_);
}

}  // namespace screener
