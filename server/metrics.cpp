#include "server/metrics.h"

#include <algorithm>
#include <cstdlib>
#include <iterator>
#include <sstream>
#include <string_view>

#include "common/build_info.h"
#include "server/process_metrics.h"

namespace screener::server {
namespace {

constexpr double kLatencyBuckets[] = {0.0005, 0.001, 0.0025, 0.005, 0.01,
                                      0.025,  0.05,  0.1,    0.25,  1.0};

// The method label: a standard method as it is, "" as it is (the
// transport's answers), anything else "other" (clients choose the method
// token; the label set must stay small).
std::string MethodLabel(const std::string& method) {
  static constexpr std::string_view kMethods[] = {"GET",    "HEAD",    "POST",  "PUT",
                                                  "DELETE", "OPTIONS", "PATCH", ""};
  for (std::string_view m : kMethods)
    if (method == m) return method;
  return "other";
}

// A label value in the exposition format: \, " and newline escaped.
std::string Escaped(const std::string& v) {
  std::string out;
  for (char c : v) {
    if (c == '\\' || c == '"') out += '\\';
    out += c == '\n' ? std::string("\\n") : std::string(1, c);
  }
  return out;
}

// A bucket bound: as printed by default in Prometheus text; with a decimal
// point in OpenMetrics, which wants the canonical form ("1.0", not "1").
std::string BoundText(double bound, MetricsFormat format) {
  std::ostringstream o;
  o << bound;
  std::string s = o.str();
  if (format == MetricsFormat::kOpenMetrics && s.find_first_of(".e") == std::string::npos)
    s += ".0";
  return s;
}

// Prometheus text as OpenMetrics: a counter family is named without its
// _total suffix in # HELP and # TYPE (its samples keep it), and # EOF ends it.
std::string ToOpenMetrics(const std::string& text) {
  std::istringstream in(text);
  std::vector<std::string> lines;
  std::vector<std::string> counters;
  for (std::string line; std::getline(in, line);) {
    constexpr std::string_view kType = "# TYPE ";
    if (line.starts_with(kType) && line.ends_with("_total counter"))
      counters.push_back(line.substr(kType.size(), line.size() - kType.size() - 8));
    lines.push_back(std::move(line));
  }
  std::string out;
  for (std::string& line : lines) {
    for (const std::string& name : counters) {
      for (std::string_view prefix : {"# HELP ", "# TYPE "}) {
        const std::string head = std::string(prefix) + name + " ";
        if (line.starts_with(head)) line.erase(prefix.size() + name.size() - 6, 6);
      }
    }
    out += line + "\n";
  }
  return out + "# EOF\n";
}

std::string BuildInfoText() {
  const BuildInfo& b = GetBuildInfo();
  return "# HELP screener_build_info The build of this server (always 1).\n"
         "# TYPE screener_build_info gauge\n"
         "screener_build_info{version=\"" +
         Escaped(b.version) + "\",commit=\"" + Escaped(b.commit) + "\",build_type=\"" +
         Escaped(b.build_type) + "\"} 1\n";
}

}  // namespace

MetricsFormat NegotiateMetricsFormat(std::string_view accept) {
  std::size_t at = accept.find("application/openmetrics-text");
  while (at != std::string_view::npos) {
    const std::size_t end = std::min(accept.find(',', at), accept.size());
    const std::string_view item = accept.substr(at, end - at);
    const std::size_t q = item.find("q=");
    if (q == std::string_view::npos ||
        std::strtod(std::string(item.substr(q + 2)).c_str(), nullptr) > 0)
      return MetricsFormat::kOpenMetrics;
    at = accept.find("application/openmetrics-text", end);
  }
  return MetricsFormat::kPrometheus;
}

std::string_view MetricsContentType(MetricsFormat format) {
  return format == MetricsFormat::kOpenMetrics
             ? "application/openmetrics-text; version=1.0.0; charset=utf-8"
             : "text/plain; version=0.0.4; charset=utf-8";
}

void RequestMetrics::Observe(const std::string& method, const std::string& route, int status,
                             double seconds) {
  const Labels labels = "method=\"" + MethodLabel(method) + "\",route=\"" + Escaped(route) + "\"";
  MutexLock lock(&mu_);
  ++requests_[{labels, status}];
  Latency& l = latency_[labels];
  l.buckets.resize(std::size(kLatencyBuckets) + 1, 0);
  std::size_t i = 0;
  while (i < std::size(kLatencyBuckets) && seconds > kLatencyBuckets[i]) ++i;
  ++l.buckets[i];
  l.sum += seconds;
  ++l.count;
}

std::string RequestMetrics::Text(int open_sessions, MetricsFormat format) const {
  std::ostringstream o;
  {
    MutexLock lock(&mu_);
    o << "# HELP screener_http_requests_total Requests by method, route and status code.\n"
         "# TYPE screener_http_requests_total counter\n";
    for (const auto& [k, n] : requests_)
      o << "screener_http_requests_total{" << k.first << ",code=\"" << k.second << "\"} " << n
        << "\n";
    o << "# HELP screener_http_request_duration_seconds Request latency by method and route.\n"
         "# TYPE screener_http_request_duration_seconds histogram\n";
    for (const auto& [labels, l] : latency_) {
      std::uint64_t cum = 0;
      for (std::size_t i = 0; i < std::size(kLatencyBuckets); ++i) {
        cum += l.buckets[i];
        o << "screener_http_request_duration_seconds_bucket{" << labels << ",le=\""
          << BoundText(kLatencyBuckets[i], format) << "\"} " << cum << "\n";
      }
      cum += l.buckets.back();
      o << "screener_http_request_duration_seconds_bucket{" << labels << ",le=\"+Inf\"} " << cum
        << "\n";
      o << "screener_http_request_duration_seconds_sum{" << labels << "} " << l.sum << "\n";
      o << "screener_http_request_duration_seconds_count{" << labels << "} " << l.count << "\n";
    }
  }
  o << BuildInfoText();
  o << "# HELP screener_open_sessions Sessions not yet ended.\n"
       "# TYPE screener_open_sessions gauge\n"
    << "screener_open_sessions " << open_sessions << "\n";
  o << ProcessMetricsText();
  return format == MetricsFormat::kOpenMetrics ? ToOpenMetrics(o.str()) : o.str();
}

}  // namespace screener::server
