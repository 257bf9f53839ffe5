#include "models/learn/torch_threads.h"

#include <ATen/Parallel.h>
#include <dlfcn.h>

namespace screener {

TorchThreadsScope::TorchThreadsScope(int threads) {
  if (threads <= 0) return;
  previous_ = at::get_num_threads();
  at::set_num_threads(threads);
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
  if (previous_ > 0) at::set_num_threads(previous_);
}

}  // namespace screener
