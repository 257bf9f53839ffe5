"""Prints the C++ sources (of those given on stdin) that clang-tidy can check.

clang 14, which runs clang-tidy here, cannot compile libtorch 1.13's headers
in C++20 mode (libstdc++ 12's constexpr std::vector members need c10::IValue
complete where libtorch has it incomplete; GCC accepts it), so a source that
reaches <torch/...>, <ATen/...> or <c10/...> through its own includes and the
project's headers fails with clang-diagnostic-error before any check runs.
Likewise a source with C++20 coroutines (Boost.Asio's co_spawn/awaitable:
tests/bench/server_load.cpp): clang 14 does not define __cpp_impl_coroutine,
so libstdc++ 12's <coroutine> is empty under it. Those sources are left out,
and their count is printed on stderr; the project headers they include are
still checked through every other source that includes them.

Usage: tidy_files.py < FILES   (paths relative to the repository root)
"""
import os
import re
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
INCLUDE = re.compile(r'^\s*#\s*include\s*([<"])([^>"]+)[>"]', re.M)
TORCH = ("torch/", "ATen/", "c10/")
COROUTINES = ("boost/asio/co_spawn.hpp", "boost/asio/awaitable.hpp", "coroutine")
_memo = {}


def reaches_torch(path, seen):
    """Whether `path` (relative to ROOT) includes libtorch or coroutines, directly or through project headers."""
    if path in _memo:
        return _memo[path]
    if path in seen:
        return False
    seen.add(path)
    try:
        text = open(os.path.join(ROOT, path), encoding="utf-8", errors="replace").read()
    except OSError:
        return False
    found = False
    for kind, name in INCLUDE.findall(text):
        if kind == "<" and (name.startswith(TORCH) or name in COROUTINES):
            found = True
        elif kind == '"' and os.path.exists(os.path.join(ROOT, name)):
            found = reaches_torch(name, seen)
        if found:
            break
    _memo[path] = found
    return found


def main():
    files = [line.strip() for line in sys.stdin if line.strip()]
    keep = [f for f in files if not reaches_torch(f, set())]
    for f in keep:
        print(f)
    skipped = len(files) - len(keep)
    if skipped:
        print(f"tidy_files.py: {skipped} of {len(files)} files reach libtorch's headers or "
              "C++20 coroutines, which clang 14 cannot compile here; not checked", file=sys.stderr)


if __name__ == "__main__":
    main()
