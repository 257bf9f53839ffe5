// The libtorch plugin: every use of libtorch (the "mlp" classifier, the
// per-participant user simulators' training, the libtorch DQN backend, the
// TorchScript encoder) is compiled into one shared module,
// libscreener-torch.so (models/torch), which the programs open on first use.
// A program that never needs libtorch (the server with a bundle of a plain
// encoder, `screener-lab synth`, `import`, `report`, ...) does not load its
// 280 shared libraries or run its initialisers (about 0.8 s of CPU a start).
//
// Where it is looked for: $SCREENER_TORCH_PLUGIN when set, else
// <the executable's folder>/../lib/screener/libscreener-torch.so (the build
// tree's build/lib/screener, an installed prefix's lib/screener).
//
// Errors: kFailedPrecondition when the module cannot be opened (the message
// names the path, the loader's reason and what needs it), comes from another
// build than the program (when the program said which, ExpectTorchPluginBuild)
// or lacks a symbol. A failed open is not retried within the process.
//
// Thread-safety: all functions may be called from any thread; the module is
// opened at most once per process and never closed (objects it made may
// live until exit).
#pragma once

#include <string>

#include "common/status.h"

namespace screener {

// The path the plugin is (or would be) opened from.
std::string TorchPluginPath();

// The address of `symbol` in the plugin, opening it on first use. `needed_for`
// names the feature in the error ("the mlp classifier").
Result<void*> TorchPluginSymbol(const char* symbol, const char* needed_for);

// As TorchPluginSymbol, as a function pointer of type Fn.
template <typename Fn>
Result<Fn> TorchPluginFunction(const char* symbol, const char* needed_for) {
  SCREENER_ASSIGN_OR_RETURN(void* address, TorchPluginSymbol(symbol, needed_for));
  return reinterpret_cast<Fn>(address);
}

// True once the plugin has been opened (never opens it).
bool TorchPluginLoaded();

// The build the plugin must come from (the programs pass their BuildInfo's
// version, commit and build type, common/build_info.h, before anything opens
// it). Unset (tests): any plugin with the entry points is used.
void ExpectTorchPluginBuild(std::string build);

// The plugin's entry point that names its build (models/torch/plugin.cpp).
inline constexpr char kTorchPluginBuildSymbol[] = "screener_torch_build";
using TorchPluginBuildFn = const char* (*)();

}  // namespace screener
