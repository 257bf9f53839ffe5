// Helpers shared by the libFuzzer harnesses (tests/fuzz, docs/reliability.md).
#pragma once

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string_view>

// Aborts (a libFuzzer crash, input kept) when `cond` is false: a harness's
// property check, beyond the sanitizers' own.
#define SCREENER_FUZZ_CHECK(cond)                                                        \
  do {                                                                                   \
    if (!(cond)) {                                                                       \
      std::fprintf(stderr, "%s:%d: fuzz check failed: %s\n", __FILE__, __LINE__, #cond); \
      std::abort();                                                                      \
    }                                                                                    \
  } while (0)

namespace screener::fuzz {

// The input as text (bytes as they are, not necessarily UTF-8).
inline std::string_view AsText(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

}  // namespace screener::fuzz
