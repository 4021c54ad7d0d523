#!/usr/bin/env bash
# The fast tests under AddressSanitizer + UndefinedBehaviorSanitizer: configures and builds the
# `asan` preset (GCC; RelWithDebInfo with -O1 -g1 and assertions on, build-asan/) and runs the
# `asan` test preset, every CTest test but those below. Any sanitizer report fails
# its test: UB aborts (-fno-sanitize-recover), ASan aborts, LeakSanitizer fails the test at
# exit. From scratch on 2 cores, session 19's clean clones: 5.4 min on the quiet machine, the 318
# tests 58 s of it; 9.3 min beside another tenant's load (UBSan's alignment and null checks are
# off, cmake/sanitize.cmake: with them, under that load, the build took 3 min more).
#
#   scripts/test_sanitized.sh                   # build + fast tests
#   SANITIZE_ALL=1 scripts/test_sanitized.sh    # every test, the slow ones too (+1 minute)
#
# Left out by the test preset's exclude regex: the slow end-to-end runs, whose code the fast
# tests cover too,
#   SweepRun.*        sweeps of walking points into HDF5 (20-40 s each under ASan)
#   GaitWalk.*        walks the basic gait (QDMC every sample; 10 s)
#   ScriptPlotGait    the Python figure script on two simulations (14 s; Python is unsanitized)
#   ScriptKillTrial   the sweep killed 20 times (scripts/kill_trial.sh; minutes under ASan)
#   ScriptStrideMap   scripts/stride_map.py's 49 walks at tolerance 1e-10 (minutes under ASan;
#                     the perturbed start it asks for is WalkStart.ConfigPerturbsTheRecordedStart)
#   ScriptWalkRobustness  walk_robustness.py's Python around `biped simulate --set` starts
#                     (49 s under ASan; the CLI's runs with --set are SimulateCli.*)
#   ScriptSwingReport swing_report.py's Python on a one- and a five-cycle walk of the basic
#                     gait (44 s under ASan in session 18's CI, the longest of the fast set
#                     then; the walks' code is SimulateCli.*'s)
#   ScriptReproduce   scripts/reproduce.py's quick runs of the basic gait and three experiments
#                     (146 s under ASan in session 15's CI, the longest of the set; its
#                     walks' code is SimulateCli.* and WalkStart.*'s)
#   BenchCli.AgainstABaseline  six timed walks against baselines (68 s under ASan, where the
#                     timing means nothing; the bench command's report is BenchCli.JsonReport*
#                     and BenchCli.TableNames*)
# LinearizeAutodiff.DoesNotAllocate skips itself under ASan: it reads glibc's mallinfo2(),
# which does not see ASan's allocator (its own probe would see 0 bytes).
# The allocation-counting tests run as they are: test_qp.cpp's global operator new/delete
# replacement works under ASan (it forwards to malloc/free, which ASan intercepts) and its
# malloc/calloc/realloc interposition is compiled out (#if !__SANITIZE_ADDRESS__), so
# QpAllocation.* pass; test_qdmc_alloc.cpp's free() hook is compiled out the same way and
# QdmcAllocation.*, DiscretizeAllocation.* skip.
set -euo pipefail
cd "$(dirname "$0")/.."

bash scripts/setup.sh > /dev/null
cmake --preset asan > build-asan.log 2>&1 || { cat build-asan.log; exit 1; }
cmake --build --preset asan -j"$(nproc)" >> build-asan.log 2>&1 || { tail -n 40 build-asan.log; exit 1; }
rm -f build-asan.log

# The test preset `asan` (CMakePresets.json) holds the exclusion regex and the sanitizer
# options: detect_leaks (LeakSanitizer at exit), abort_on_error and halt_on_error (a report is
# a failed test, never a pass).
if [ -z "${SANITIZE_ALL:-}" ]; then
  ctest --preset asan -j"$(nproc)"
else
  export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:strict_string_checks=1:detect_stack_use_after_return=1"
  export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
  ctest --test-dir build-asan --output-on-failure -j"$(nproc)" --timeout 900
fi
