// Prometheus metrics of the HTTP edge: request counts by (method, route,
// status) and latency histograms by (method, route), in the text exposition
// format (version 0.0.4), then screener_build_info, screener_open_sessions
// and the process_* metrics (server/process_metrics.h). Routes are the route
// table's patterns ("/v1/sessions/{id}/turns"), "other" or "transport";
// methods are the standard ones (others count as "other"; "" for the
// transport's own answers), so the label sets stay small.
//
// The same metrics are also served as OpenMetrics 1.0 text to a scraper
// that asks for it (Accept: application/openmetrics-text): counter families
// named without their _total suffix, canonical bucket bounds, and # EOF.
//
// Thread-safety: Observe and Text may be called concurrently.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "common/mutex.h"

namespace screener::server {

enum class MetricsFormat { kPrometheus, kOpenMetrics };

// OpenMetrics when `accept` (a request's Accept header) lists
// application/openmetrics-text with a q above 0; Prometheus text otherwise.
MetricsFormat NegotiateMetricsFormat(std::string_view accept);
// The Content-Type of a body in `format`.
std::string_view MetricsContentType(MetricsFormat format);

class RequestMetrics {
 public:
  // Counts one `method` request on `route` answered with `status` after
  // `seconds`.
  void Observe(const std::string& method, const std::string& route, int status, double seconds)
      EXCLUDES(mu_);
  // The counters and histograms, the build, `open_sessions` as a gauge and
  // the process metrics.
  std::string Text(int open_sessions, MetricsFormat format = MetricsFormat::kPrometheus) const
      EXCLUDES(mu_);

 private:
  // The label text of a (method, route): method="...",route="...".
  using Labels = std::string;
  struct Latency {
    std::vector<std::uint64_t> buckets;  // one per kLatencyBuckets, then +Inf
    double sum = 0;
    std::uint64_t count = 0;
  };
  mutable Mutex mu_;
  std::map<std::pair<Labels, int>, std::uint64_t> requests_ GUARDED_BY(mu_);
  std::map<Labels, Latency> latency_ GUARDED_BY(mu_);
};

}  // namespace screener::server
