#!/usr/bin/env bash
# The README's test command: set up, build, run the whole CTest suite; then the fast tests
# again under AddressSanitizer + UndefinedBehaviorSanitizer (scripts/test_sanitized.sh,
# the `asan` preset in build-asan/). About 10 minutes from scratch on 2 cores.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
ctest --test-dir build --output-on-failure -j"$(nproc)"
bash scripts/test_sanitized.sh
