#include "common/torch_plugin.h"

#include <dlfcn.h>

#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <system_error>
#include <utility>

namespace screener {
namespace {

constexpr char kPluginFile[] = "libscreener-torch.so";

struct Plugin {
  std::mutex mu;
  void* handle = nullptr;  // guarded by mu until loaded is set
  std::string path;        // where it was opened from
  std::string error;       // the first failed open's reason
  std::string expected_build;
  std::atomic<bool> loaded{false};
};

Plugin& ThePlugin() {
  static Plugin* plugin = new Plugin;  // never destroyed: the module is never closed
  return *plugin;
}

std::string ExecutableDir() {
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) return ".";
  return exe.parent_path().string();
}

// The loader's reason without the path it starts with (the message names it).
std::string LoaderReason(const std::string& path) {
  const char* why = dlerror();
  std::string reason = why ? why : "unknown";
  if (reason.rfind(path + ": ", 0) == 0) reason.erase(0, path.size() + 2);
  return reason;
}

// "" when the module's build is the one the program expects, else why not.
std::string CheckBuildLocked(const Plugin& plugin) {
  if (plugin.expected_build.empty()) return "";
  auto* build = reinterpret_cast<TorchPluginBuildFn>(dlsym(plugin.handle, kTorchPluginBuildSymbol));
  const std::string got = build ? build() : "unknown (it does not say)";
  if (got == plugin.expected_build) return "";
  return "the libtorch plugin " + plugin.path + " is from another build (" + got +
         "; this program: " + plugin.expected_build + "): install the two together";
}

// Opens the module under plugin.mu; "" or the reason it failed.
std::string OpenLocked(Plugin& plugin) {
  if (plugin.handle != nullptr) return "";
  if (!plugin.error.empty()) return plugin.error;
  plugin.path = TorchPluginPath();
  void* handle = dlopen(plugin.path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (handle == nullptr) {
    plugin.error = "cannot open the libtorch plugin " + plugin.path + ": " +
                   LoaderReason(plugin.path) +
                   " (build it with scripts/build, reinstall the package, or set "
                   "SCREENER_TORCH_PLUGIN to its path)";
    return plugin.error;
  }
  plugin.handle = handle;
  plugin.error = CheckBuildLocked(plugin);
  if (!plugin.error.empty()) {
    plugin.handle = nullptr;  // left open (a module's initialisers have run), never used
    return plugin.error;
  }
  plugin.loaded = true;
  return "";
}

}  // namespace

std::string TorchPluginPath() {
  if (const char* env = std::getenv("SCREENER_TORCH_PLUGIN"); env != nullptr && *env != '\0')
    return env;
  return ExecutableDir() + "/../lib/screener/" + kPluginFile;
}

Result<void*> TorchPluginSymbol(const char* symbol, const char* needed_for) {
  Plugin& plugin = ThePlugin();
  std::lock_guard<std::mutex> lock(plugin.mu);
  if (std::string why = OpenLocked(plugin); !why.empty())
    return Status::FailedPrecondition(std::string(needed_for) + " needs libtorch: " + why);
  void* address = dlsym(plugin.handle, symbol);
  if (address == nullptr)
    return Status::FailedPrecondition("the libtorch plugin " + plugin.path + " has no " + symbol +
                                      " (a module of another build?), needed for " + needed_for);
  return address;
}

bool TorchPluginLoaded() { return ThePlugin().loaded.load(); }

void ExpectTorchPluginBuild(std::string build) {
  Plugin& plugin = ThePlugin();
  std::lock_guard<std::mutex> lock(plugin.mu);
  plugin.expected_build = std::move(build);
}

}  // namespace screener
