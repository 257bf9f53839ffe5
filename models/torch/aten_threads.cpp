#include <ATen/Parallel.h>

#include "models/torch/torch_entries.h"

namespace screener {

AtenThreadsScope::AtenThreadsScope(int threads) {
  if (threads <= 0) return;
  previous_ = at::get_num_threads();
  at::set_num_threads(threads);
}

AtenThreadsScope::~AtenThreadsScope() {
  if (previous_ > 0) at::set_num_threads(previous_);
}

}  // namespace screener
