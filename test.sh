#!/usr/bin/env bash
# Quick start, step 2: build and run every test, then the whole suite again under
# AddressSanitizer and UndefinedBehaviorSanitizer (FORMICA_SANITIZE=ON), and again in a
# Debug build with the engine's invariants checked (FORMICA_CHECKED=ON: FORMICA_ASSERT).
# Set FORMICA_SKIP_SANITIZE=1 or FORMICA_SKIP_CHECKED=1 to skip either pass.
set -euo pipefail
cd "$(dirname "$0")"
scripts/install-deps.sh
scripts/build.sh build
ctest --test-dir build --output-on-failure -j "$(nproc)"
if [ "${FORMICA_SKIP_SANITIZE:-0}" != 1 ]; then
  scripts/build.sh build-sanitize -DFORMICA_SANITIZE=ON -DFORMICA_BENCH=OFF -DFORMICA_STUDIO_WEB=OFF
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    ctest --test-dir build-sanitize --output-on-failure -j "$(nproc)"
fi
if [ "${FORMICA_SKIP_CHECKED:-0}" != 1 ]; then
  scripts/build.sh build-checked Debug -DFORMICA_CHECKED=ON -DFORMICA_BENCH=OFF -DFORMICA_STUDIO_WEB=OFF
  ctest --test-dir build-checked --output-on-failure -j "$(nproc)"
fi
echo "test.sh: all tests passed"
