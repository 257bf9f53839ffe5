// The Prometheus `process_*` metrics every exporter is expected to offer
// (the client libraries' "process collector"), read from Linux's /proc:
// process_cpu_seconds_total, process_resident_memory_bytes,
// process_virtual_memory_bytes, process_start_time_seconds,
// process_open_fds and process_max_fds.
//
// Errors: a file that cannot be read or parsed leaves its metric out (a
// scrape never fails for it).
// Thread-safety: stateless; safe from any thread.
#pragma once

#include <string>

namespace screener::server {

struct ProcFiles {
  std::string self = "/proc/self";  // stat, statm, fd/, limits
  std::string stat = "/proc/stat";  // btime (boot time, s since the epoch)
  long clock_ticks = 0;             // per second; 0: sysconf(_SC_CLK_TCK)
  long page_size = 0;               // bytes; 0: sysconf(_SC_PAGESIZE)
};

// The metrics in the text exposition format (with # HELP and # TYPE).
std::string ProcessMetricsText(const ProcFiles& files = {});

}  // namespace screener::server
