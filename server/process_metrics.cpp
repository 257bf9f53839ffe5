#include "server/process_metrics.h"

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <limits>
#include <optional>
#include <sstream>
#include <vector>

namespace screener::server {
namespace {

std::optional<std::string> ReadText(const std::string& path) {
  std::ifstream in(path);
  if (!in) return std::nullopt;
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// The fields of /proc/PID/stat after the command name (which may hold
// spaces and parentheses: it ends at the last ')'). Field 3 (state) is [0].
std::vector<std::string> StatFields(const std::string& text) {
  std::vector<std::string> out;
  const std::size_t close = text.rfind(')');
  if (close == std::string::npos) return out;
  std::istringstream in(text.substr(close + 1));
  for (std::string f; in >> f;) out.push_back(f);
  return out;
}

std::optional<double> BootTimeSeconds(const std::string& proc_stat) {
  auto text = ReadText(proc_stat);
  if (!text) return std::nullopt;
  std::istringstream in(*text);
  for (std::string key; in >> key;) {
    if (key == "btime") {
      double v = 0;
      if (in >> v) return v;
      return std::nullopt;
    }
    in.ignore(std::numeric_limits<std::streamsize>::max(), '\n');
  }
  return std::nullopt;
}

std::optional<double> MaxOpenFiles(const std::string& limits_path) {
  auto text = ReadText(limits_path);
  if (!text) return std::nullopt;
  std::istringstream in(*text);
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("Max open files", 0) != 0) continue;
    std::istringstream f(line.substr(14));
    std::string soft;
    f >> soft;
    if (soft == "unlimited") return std::nullopt;
    try {
      return std::stod(soft);
    } catch (const std::exception&) {
      return std::nullopt;
    }
  }
  return std::nullopt;
}

std::optional<double> OpenFds(const std::string& fd_dir) {
  std::error_code ec;
  std::filesystem::directory_iterator it(fd_dir, ec);
  if (ec) return std::nullopt;
  double n = 0;
  for (; it != std::filesystem::directory_iterator(); it.increment(ec)) {
    if (ec) return std::nullopt;
    ++n;
  }
  return n;
}

void Metric(std::ostringstream& o, const char* name, const char* type, const char* help,
            std::optional<double> value) {
  if (!value) return;
  o.precision(15);
  o << "# HELP " << name << " " << help << "\n# TYPE " << name << " " << type << "\n"
    << name << " " << *value << "\n";
}

}  // namespace

std::string ProcessMetricsText(const ProcFiles& files) {
  const double ticks =
      static_cast<double>(files.clock_ticks > 0 ? files.clock_ticks : sysconf(_SC_CLK_TCK));
  const double page =
      static_cast<double>(files.page_size > 0 ? files.page_size : sysconf(_SC_PAGESIZE));
  // stat fields (1-based as in proc(5)): 14 utime, 15 stime, 22 starttime,
  // 23 vsize (bytes), 24 rss (pages); [i] here is field i + 3.
  std::optional<double> cpu, start, vsize, rss;
  if (auto text = ReadText(files.self + "/stat")) {
    const std::vector<std::string> f = StatFields(*text);
    try {
      if (f.size() > 21) {
        cpu = (std::stod(f[11]) + std::stod(f[12])) / ticks;
        if (auto boot = BootTimeSeconds(files.stat)) start = *boot + std::stod(f[19]) / ticks;
        vsize = std::stod(f[20]);
        rss = std::stod(f[21]) * page;
      }
    } catch (const std::exception&) {
      cpu = start = vsize = rss = std::nullopt;
    }
  }
  std::ostringstream o;
  Metric(o, "process_cpu_seconds_total", "counter", "Total user and system CPU time in seconds.",
         cpu);
  Metric(o, "process_resident_memory_bytes", "gauge", "Resident memory size in bytes.", rss);
  Metric(o, "process_virtual_memory_bytes", "gauge", "Virtual memory size in bytes.", vsize);
  Metric(o, "process_start_time_seconds", "gauge",
         "Start time of the process since unix epoch in seconds.", start);
  Metric(o, "process_open_fds", "gauge", "Number of open file descriptors.",
         OpenFds(files.self + "/fd"));
  Metric(o, "process_max_fds", "gauge", "Maximum number of open file descriptors.",
         MaxOpenFiles(files.self + "/limits"));
  return o.str();
}

}  // namespace screener::server
