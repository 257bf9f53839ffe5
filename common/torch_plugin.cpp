#include "common/torch_plugin.h"

#include <dlfcn.h>

#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <system_error>

namespace screener {
namespace {

constexpr char kPluginFile[] = "libscreener-torch.so";

struct Plugin {
  std::mutex mu;
  void* handle = nullptr;  // guarded by mu until loaded is set
  std::string error;       // the first failed open's reason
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

// Opens the module under plugin.mu; "" or the reason it failed.
std::string OpenLocked(Plugin& plugin) {
  if (plugin.handle != nullptr) return "";
  if (!plugin.error.empty()) return plugin.error;
  const std::string path = TorchPluginPath();
  plugin.handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (plugin.handle == nullptr) {
    const char* why = dlerror();
    plugin.error = "cannot open the libtorch plugin " + path + ": " + (why ? why : "unknown") +
                   " (build it with scripts/build, or set SCREENER_TORCH_PLUGIN to its path)";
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
    return Status::FailedPrecondition("the libtorch plugin " + TorchPluginPath() + " has no " +
                                      symbol + " (a module of another build?), needed for " +
                                      needed_for);
  return address;
}

bool TorchPluginLoaded() { return ThePlugin().loaded.load(); }

}  // namespace screener
