#!/usr/bin/python3
"""scripts/check_includes.py: the precompiled header is taken out of a compile command, and a
test file that lacks an include fails where one that has it passes (two one-line files, syntax
only, with the system's c++)."""
import json
import os
import subprocess
import sys
import tempfile

here = os.path.dirname(os.path.abspath(__file__))
root = os.path.dirname(os.path.dirname(here))
sys.path.insert(0, os.path.join(root, "scripts"))
import check_includes  # noqa: E402

script = os.path.join(root, "scripts", "check_includes.py")
cmd = "/usr/bin/c++ -DX -I/a -O1 -Winvalid-pch -include /b/cmake_pch.hxx -o t.o -c /w/tests/x.cpp"
assert check_includes.without_pch(cmd) == ["/usr/bin/c++", "-DX", "-I/a", "-O1", "/w/tests/x.cpp", "-fsyntax-only"]
assert check_includes.without_pch("c++ -include/b/cmake_pch.hxx -c /w/tests/x.cpp -o t.o") == \
    ["c++", "/w/tests/x.cpp", "-fsyntax-only"]
assert check_includes.without_pch("c++ -include /w/other.h -c y.cpp") == ["c++", "-include", "/w/other.h", "y.cpp",
                                                                          "-fsyntax-only"]  # not the PCH: kept
entries = [{"file": "/w/tests/x.cpp"}, {"file": "/w/src/y.cpp"},
           {"file": "/w/build/CMakeFiles/biped_tests.dir/cmake_pch.hxx.cxx"}]
assert check_includes.test_files(entries) == entries[:1]

with tempfile.TemporaryDirectory() as tmp:
    tests = os.path.join(tmp, "tests")
    os.makedirs(tests)
    pch = os.path.join(tmp, "cmake_pch.hxx")
    with open(pch, "w") as f:
        f.write("#include <vector>\n")
    good, bad = os.path.join(tests, "good.cpp"), os.path.join(tests, "bad.cpp")
    with open(good, "w") as f:
        f.write("#include <vector>\nstd::vector<int> v;\n")
    with open(bad, "w") as f:
        f.write("std::vector<int> v;  // compiles only with the precompiled header's <vector>\n")

    def run(files):
        with open(os.path.join(tmp, "compile_commands.json"), "w") as f:
            json.dump([{"directory": tmp, "file": p,
                        "command": f"/usr/bin/c++ -Winvalid-pch -include {pch} -o x.o -c {p}"} for p in files], f)
        return subprocess.run([sys.executable, script, tmp, "--jobs", "2"], capture_output=True, text=True)

    for p in (good, bad):  # both compile with the force-included header, as in the build
        assert subprocess.run(["/usr/bin/c++", "-include", pch, "-fsyntax-only", p]).returncode == 0
    r = run([good])
    assert r.returncode == 0 and "1 test files, 0 failures" in r.stdout, r.stdout + r.stderr
    r = run([good, bad])
    assert r.returncode == 1 and "FAIL bad.cpp" in r.stdout and "1 failures" in r.stdout, r.stdout + r.stderr
r = subprocess.run([sys.executable, script, os.path.join(root, "no-such-build")], capture_output=True, text=True)
assert r.returncode == 2 and "compile_commands.json" in r.stderr, r.stderr
print("ok")
