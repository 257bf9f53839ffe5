"""Writes a copy of a compile_commands.json without GCC's precompiled-header
flags, for clang tools (clang-tidy cannot read GCC's .gch files, and the
-include of CMake's cmake_pch.hxx would make every check see the precompiled
headers as the file's first lines).

usage: compile_db_without_pch.py IN_compile_commands.json OUT_DIR
"""
import json
import os
import shlex
import sys


def strip(argv):
    out, skip = [], False
    for a in argv:
        if skip:
            skip = False
            continue
        if a == "-include":
            skip = True  # the next argument is the cmake_pch.hxx to force-include
            continue
        if a in ("-fpch-preprocess", "-Winvalid-pch") or a.startswith("-include"):
            continue
        out.append(a)
    return out


def main():
    src, out_dir = sys.argv[1], sys.argv[2]
    with open(src) as f:
        entries = json.load(f)
    for e in entries:
        argv = e.get("arguments") or shlex.split(e["command"])
        e.pop("arguments", None)
        e["command"] = shlex.join(strip(argv))
    os.makedirs(out_dir, exist_ok=True)
    with open(os.path.join(out_dir, "compile_commands.json"), "w") as f:
        json.dump(entries, f, indent=1)


if __name__ == "__main__":
    main()
