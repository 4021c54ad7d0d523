#!/usr/bin/env bash
# Fuzz the strict loaders: builds the `fuzz` preset (clang 14, libFuzzer + ASan + UBSan,
# build-fuzz/) and runs fuzz_config (or, with FUZZ_TARGET=sweep, fuzz_sweep) for SECONDS
# (default 600) from the seed corpus tests/fuzz/corpus/<target>, one process at low priority.
# New inputs go to build-fuzz/corpus-<target>, not the repository (the command printed at the
# end adds those that cover new edges). Exit status 0: no crash, hang (> 10 s on one input),
# leak or sanitizer report; 1: a finding, saved as build-fuzz/artifacts/{crash,timeout,leak,
# oom}-<sha1> (replay: build-fuzz/fuzz_<target> FILE); 2: no clang or the build failed.
# Installs what is missing first (scripts/setup.sh --fuzz: the build's packages, clang-14 and
# libclang-rt-14-dev).
#
#   scripts/fuzz.sh                     # fuzz_config, 10 minutes
#   scripts/fuzz.sh 60                  # a one-minute smoke run
#   FUZZ_TARGET=sweep scripts/fuzz.sh   # the sweep loader (tests/fuzz/fuzz_sweep.cpp)
set -euo pipefail
cd "$(dirname "$0")/.."

seconds="${1:-600}"
target="${FUZZ_TARGET:-config}"
case "$target" in config | sweep) ;; *) echo "fuzz.sh: FUZZ_TARGET is config or sweep" >&2; exit 2 ;; esac

# clang 14 and its runtimes are installed here, not by the default setup: only fuzzing needs them
bash scripts/setup.sh --fuzz > /dev/null || { echo "fuzz.sh: scripts/setup.sh --fuzz failed" >&2; exit 2; }
for tool in clang-14 clang++-14; do
  command -v "$tool" > /dev/null || {
    echo "fuzz.sh: $tool not found (scripts/setup.sh --fuzz: clang-14 libclang-rt-14-dev)" >&2
    exit 2
  }
done

cmake --preset fuzz > build-fuzz.log 2>&1 || { cat build-fuzz.log; exit 2; }
nice -n 10 cmake --build --preset fuzz --target "fuzz_$target" -j"$(nproc)" >> build-fuzz.log 2>&1 \
  || { tail -n 40 build-fuzz.log; exit 2; }
rm -f build-fuzz.log

root="$PWD"
work=build-fuzz/corpus-$target
mkdir -p "$work" build-fuzz/artifacts
dict_arg=()
[ -f "tests/fuzz/$target.dict" ] && dict_arg=(-dict="$root/tests/fuzz/$target.dict")

echo "fuzz.sh: fuzz_$target for ${seconds} s (log: build-fuzz/fuzz-$target.log)"
rc=0
# -jobs=1: one fuzzing process, its output in fuzz-0.log; detect_leaks: leaks are findings.
# RSS grows to about 1 GB in 10 minutes: ASan's quarantine of freed memory, not a leak.
( cd build-fuzz && ASAN_OPTIONS="detect_leaks=1:${ASAN_OPTIONS:-}" \
    nice -n 10 "./fuzz_$target" -jobs=1 -workers=1 -max_len=4096 -timeout=10 -rss_limit_mb=3072 \
    -max_total_time="$seconds" -print_final_stats=1 "${dict_arg[@]}" \
    -artifact_prefix=artifacts/ "corpus-$target" "$root/tests/fuzz/corpus/$target" \
    > "fuzz-$target.driver.log" 2>&1 ) || rc=$?
log="build-fuzz/fuzz-$target.log"
mv -f build-fuzz/fuzz-0.log "$log" 2> /dev/null || cp "build-fuzz/fuzz-$target.driver.log" "$log"

# report: the last status line, the final statistics, any finding
grep -E '^#[0-9]+' "$log" | tail -n 1 || true
grep -E '^stat::' "$log" || true
echo "corpus: $(ls "$work" | wc -l) inputs in $work"
if [ "$rc" -ne 0 ] || grep -qE 'ERROR: (libFuzzer|AddressSanitizer|LeakSanitizer)|runtime error:|^fuzz_(config|sweep): ' "$log"; then
  echo "fuzz.sh: FINDING (exit $rc):"
  grep -E -A 12 'ERROR: |runtime error:|^fuzz_(config|sweep): ' "$log" | head -n 60
  ls -1 build-fuzz/artifacts/ 2> /dev/null | sed 's|^|  build-fuzz/artifacts/|'
  exit 1
fi
echo "fuzz.sh: no finding. To add the inputs that cover new edges to the seed corpus:"
echo "  build-fuzz/fuzz_$target -set_cover_merge=1 -use_counters=0 -max_len=4096 tests/fuzz/corpus/$target $work"
