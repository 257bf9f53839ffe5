// The request log's sink: spdlog's stderr sinks write and flush every line,
// one write(2) per request; this one gathers the formatted lines of many
// requests into one buffer and writes it to a file descriptor when the
// buffer passes `batch_bytes`, when spdlog asks it to flush (the server asks
// once a second and on every warning or error: spdlog::flush_every and
// logger::flush_on) and when it is destroyed.
//
// Contract: lines reach the descriptor whole and in the order they were
// logged (a batch holds only whole lines; a short write(2) is continued). At
// most one second of info lines is lost if the process dies with no chance
// to flush (kill -9, a crash); warnings and errors are written at once.
// Errors: a failed or short write(2) is retried for EINTR and partial writes;
// any other failure drops the rest of that batch (the log must never stop the server)
// and is counted (dropped_bytes()).
// Ownership: does not own `fd` (stderr by default); the descriptor must
// outlive the sink.
// Threading: base_sink<std::mutex> serialises sink_it_ and flush_; safe
// from any thread (the server's async logger calls it from its one worker).
#pragma once

#include <spdlog/sinks/base_sink.h>

#include <atomic>
#include <cstddef>
#include <mutex>
#include <string>

namespace screener::server {

class BatchedFdSink final : public spdlog::sinks::base_sink<std::mutex> {
 public:
  explicit BatchedFdSink(int fd = 2, std::size_t batch_bytes = std::size_t{64} * 1024);
  ~BatchedFdSink() override;

  BatchedFdSink(const BatchedFdSink&) = delete;
  BatchedFdSink& operator=(const BatchedFdSink&) = delete;

  // Bytes of log lines that a failed write(2) dropped since construction.
  std::size_t dropped_bytes() const { return dropped_.load(std::memory_order_relaxed); }

 protected:
  void sink_it_(const spdlog::details::log_msg& msg) override;
  void flush_() override;

 private:
  void WriteOut();  // writes and empties buffer_; the sink's mutex is held

  int fd_;
  std::size_t batch_bytes_;
  std::string buffer_;
  std::atomic<std::size_t> dropped_{0};
};

}  // namespace screener::server
