#include "server/log_sink.h"

#include <unistd.h>

#include <cerrno>

namespace screener::server {

BatchedFdSink::BatchedFdSink(int fd, std::size_t batch_bytes) : fd_(fd), batch_bytes_(batch_bytes) {
  buffer_.reserve(batch_bytes_ + 512);
}

BatchedFdSink::~BatchedFdSink() {
  std::lock_guard<std::mutex> lock(mutex_);
  WriteOut();
}

void BatchedFdSink::sink_it_(const spdlog::details::log_msg& msg) {
  spdlog::memory_buf_t formatted;
  formatter_->format(msg, formatted);
  if (!buffer_.empty() && buffer_.size() + formatted.size() > batch_bytes_) WriteOut();
  buffer_.append(formatted.data(), formatted.size());
  if (buffer_.size() >= batch_bytes_) WriteOut();
}

void BatchedFdSink::flush_() { WriteOut(); }

void BatchedFdSink::WriteOut() {
  std::size_t done = 0;
  while (done < buffer_.size()) {
    const ssize_t n = ::write(fd_, buffer_.data() + done, buffer_.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      dropped_.fetch_add(buffer_.size() - done, std::memory_order_relaxed);
      break;
    }
    done += static_cast<std::size_t>(n);
  }
  buffer_.clear();
}

}  // namespace screener::server
