#!/usr/bin/python3
"""Does every test file include what it uses? The test target `biped_tests` precompiles
GoogleTest's and Eigen's headers (CMakeLists.txt) and GCC force-includes that header into each
test file, so a test file that uses Eigen or GoogleTest without including them still compiles
there. This compiles each test file of the build's compile_commands.json again, syntax only,
without the precompiled header: a missing include fails here.

Usage: /usr/bin/python3 scripts/check_includes.py [BUILD_DIR] [--jobs N]

BUILD_DIR (default build/) must have been configured (CMake exports compile_commands.json).
Prints one line per file, then the number of failures; exit 0 when all compile, 1 when one
does not, 2 on a usage error (no compile_commands.json). About 3 CPU minutes for the 41 files
(the 37 of biped_tests and the benchmarks).
Not part of CI (it would add minutes for a check that only matters when a test file's
includes change).
"""
import argparse
import concurrent.futures
import json
import os
import shlex
import subprocess
import sys


def without_pch(command):
    """The compile command's arguments, syntax only, with the precompiled header left out:
    `-include .../cmake_pch.hxx` (one argument or two), `-Winvalid-pch`, `-c` and `-o FILE`."""
    a = shlex.split(command)
    out, skip = [], False
    for i, x in enumerate(a):
        if skip:
            skip = False
            continue
        if x == "-o" or (x == "-include" and i + 1 < len(a) and "cmake_pch" in a[i + 1]):
            skip = True
            continue
        if (x.startswith("-include") and "cmake_pch" in x) or x in ("-Winvalid-pch", "-c"):
            continue
        out.append(x)
    return out + ["-fsyntax-only"]


def test_files(commands):
    """The entries of compile_commands.json that compile a test file (not the PCH's own)."""
    return [c for c in commands if f"{os.sep}tests{os.sep}" in c["file"] and "cmake_pch" not in c["file"]]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("build", nargs="?", default="build")
    ap.add_argument("--jobs", type=int, default=os.cpu_count() or 1)
    a = ap.parse_args()
    path = os.path.join(a.build, "compile_commands.json")
    try:
        with open(path) as f:
            commands = json.load(f)
    except (OSError, ValueError) as e:
        print(f"check_includes.py: cannot read {path} ({e}); configure the build first", file=sys.stderr)
        sys.exit(2)
    entries = test_files(commands)

    def check(c):
        r = subprocess.run(without_pch(c["command"]), cwd=c["directory"], capture_output=True, text=True)
        return c["file"], r.returncode, r.stderr

    failures = 0
    with concurrent.futures.ThreadPoolExecutor(max_workers=max(1, a.jobs)) as ex:
        for name, rc, err in ex.map(check, entries):
            short = name.split(f"{os.sep}tests{os.sep}", 1)[-1]
            if rc:
                failures += 1
                print(f"FAIL {short}\n{err[:2000]}")
            else:
                print(f"ok   {short}", flush=True)
    print(f"{len(entries)} test files, {failures} failures")
    sys.exit(1 if failures else 0)


if __name__ == "__main__":
    main()
