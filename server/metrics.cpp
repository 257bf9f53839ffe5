#include "server/metrics.h"

#include <iterator>
#include <sstream>

namespace screener::server {
namespace {

constexpr double kLatencyBuckets[] = {0.0005, 0.001, 0.0025, 0.005, 0.01,
                                      0.025,  0.05,  0.1,    0.25,  1.0};

}  // namespace

void RequestMetrics::Observe(const std::string& route, int status, double seconds) {
  MutexLock lock(&mu_);
  ++requests_[{route, status}];
  auto& b = latency_[route];
  b.resize(std::size(kLatencyBuckets) + 1, 0);
  std::size_t i = 0;
  while (i < std::size(kLatencyBuckets) && seconds > kLatencyBuckets[i]) ++i;
  ++b[i];
  latency_sum_[route] += seconds;
  ++latency_count_[route];
}

std::string RequestMetrics::Text(int open_sessions) const {
  std::ostringstream o;
  MutexLock lock(&mu_);
  o << "# HELP screener_http_requests_total Requests by route and status code.\n"
       "# TYPE screener_http_requests_total counter\n";
  for (const auto& [k, n] : requests_)
    o << "screener_http_requests_total{route=\"" << k.first << "\",code=\"" << k.second << "\"} "
      << n << "\n";
  o << "# HELP screener_http_request_duration_seconds Request latency by route.\n"
       "# TYPE screener_http_request_duration_seconds histogram\n";
  for (const auto& [route, b] : latency_) {
    const std::string label = "route=\"" + route + "\"";
    std::uint64_t cum = 0;
    for (std::size_t i = 0; i < std::size(kLatencyBuckets); ++i) {
      cum += b[i];
      o << "screener_http_request_duration_seconds_bucket{" << label << ",le=\""
        << kLatencyBuckets[i] << "\"} " << cum << "\n";
    }
    cum += b.back();
    o << "screener_http_request_duration_seconds_bucket{" << label << ",le=\"+Inf\"} " << cum
      << "\n";
    o << "screener_http_request_duration_seconds_sum{" << label << "} " << latency_sum_.at(route)
      << "\n";
    o << "screener_http_request_duration_seconds_count{" << label << "} "
      << latency_count_.at(route) << "\n";
  }
  o << "# HELP screener_open_sessions Sessions not yet ended.\n"
       "# TYPE screener_open_sessions gauge\n"
    << "screener_open_sessions " << open_sessions << "\n";
  return o.str();
}

}  // namespace screener::server
