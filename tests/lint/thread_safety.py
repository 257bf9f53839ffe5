#!/usr/bin/env python3
"""Clang's thread-safety analysis of the server's annotated locking.

For every .cpp under server/ (the store, the service, the edge and transport)
found in the compile database, runs
    clang++ -fsyntax-only -Wthread-safety -Werror=thread-safety
with the include paths, defines and language standard of its compile command
(gcc-only flags that clang rejects are dropped), and prints each finding.
The annotations are common/mutex.h's GUARDED_BY, REQUIRES, ... which expand
to nothing under gcc, so only this check enforces them.

Usage: thread_safety.py BUILD_DIR/compile_commands.json [SOURCE_PREFIX ...]
(default prefix: server/). Exit 0 when clean, 1 on any finding or failure.
"""
import concurrent.futures
import json
import os
import shlex
import subprocess
import sys

CLANG = os.environ.get("CLANGXX", "clang++")
# Flags worth keeping from the gcc command line; everything else (warnings,
# optimisation, output, gcc-only switches) is dropped.
KEEP_PREFIXES = ("-I", "-D", "-U", "-std=", "-isystem", "-include")
TAKES_VALUE = {"-I", "-D", "-U", "-isystem", "-include"}


def clang_args(entry):
    argv = entry.get("arguments") or shlex.split(entry["command"])
    out = []
    it = iter(argv[1:])
    for a in it:
        if a in TAKES_VALUE:
            out += [a, next(it)]
        elif a.startswith(KEEP_PREFIXES):
            out.append(a)
    return out


def main():
    if len(sys.argv) < 2:
        print(__doc__.strip().splitlines()[-2], file=sys.stderr)
        return 2
    db_path = sys.argv[1]
    prefixes = sys.argv[2:] or ["server/"]
    with open(db_path) as f:
        entries = json.load(f)
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    root = os.path.dirname(root)  # tests/lint -> the source root
    jobs, seen = [], set()
    for e in entries:
        path = os.path.normpath(os.path.join(e["directory"], e["file"]))
        rel = os.path.relpath(path, root)
        if not rel.endswith(".cpp") or not rel.startswith(tuple(prefixes)) or rel in seen:
            continue
        seen.add(rel)
        cmd = [CLANG, "-fsyntax-only", "-Wthread-safety", "-Werror=thread-safety",
               "-Wno-unknown-warning-option", *clang_args(e), path]
        jobs.append((rel, cmd, e["directory"]))
    # One clang per core: each file's check is independent.
    with concurrent.futures.ThreadPoolExecutor(max_workers=os.cpu_count() or 1) as pool:
        results = list(pool.map(
            lambda j: subprocess.run(j[1], cwd=j[2], capture_output=True, text=True), jobs))
    checked, findings = len(jobs), 0
    for (rel, _, _), r in zip(jobs, results):
        lines = [l for l in r.stderr.splitlines() if "thread-safety" in l or "error:" in l]
        if r.returncode != 0 or lines:
            findings += max(1, len(lines))
            print(r.stderr.rstrip() or f"{rel}: clang++ exited {r.returncode}")
    print(f"thread_safety.py: {checked} files, {findings} findings")
    if checked == 0:
        print("thread_safety.py: no server sources in " + db_path, file=sys.stderr)
        return 1
    return 1 if findings else 0


if __name__ == "__main__":
    sys.exit(main())
