// Prometheus metrics of the HTTP edge: request counts by (route, status) and
// latency histograms by route, in the text exposition format (version 0.0.4).
// Routes are the route table's labels ("POST /v1/sessions/{id}/turns"),
// "other" or "transport", so the label set stays small.
//
// Thread-safety: Observe and Text may be called concurrently.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "common/mutex.h"

namespace screener::server {

class RequestMetrics {
 public:
  // Counts one request on `route` answered with `status` after `seconds`.
  void Observe(const std::string& route, int status, double seconds) EXCLUDES(mu_);
  // The counters and histograms, then `open_sessions` as a gauge.
  std::string Text(int open_sessions) const EXCLUDES(mu_);

 private:
  mutable Mutex mu_;
  std::map<std::pair<std::string, int>, std::uint64_t> requests_ GUARDED_BY(mu_);
  // Per route: one count per bucket of kLatencyBuckets, then +Inf.
  std::map<std::string, std::vector<std::uint64_t>> latency_ GUARDED_BY(mu_);
  std::map<std::string, double> latency_sum_ GUARDED_BY(mu_);
  std::map<std::string, std::uint64_t> latency_count_ GUARDED_BY(mu_);
};

}  // namespace screener::server
