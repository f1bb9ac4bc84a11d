#!/usr/bin/env bash
# The io/ tests (every reader of untrusted files) under AddressSanitizer +
# UBSan, plus the libFuzzer targets (README "Reliability"): a second build
# with clang in ${SANITIZE_BUILD_DIR:-build-sanitize} (-DSSLI_SANITIZE=ON:
# io/ only, -O1), then every ctest entry there, fuzz.<target>.corpus and
# fuzz.<target>.run (SSLI_FUZZ_SECONDS each, default 30) included. Run by
# scripts/test.
set -euo pipefail
cd "$(dirname "$0")/.."
dir=${SANITIZE_BUILD_DIR:-build-sanitize}
generator=()
command -v ninja >/dev/null && generator=(-G Ninja)
if [ ! -f "$dir/CMakeCache.txt" ]; then
  CC=clang CXX=clang++ cmake -S . -B "$dir" "${generator[@]}" -DSSLI_SANITIZE=ON \
    -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_FLAGS_RELEASE="-O1 -gline-tables-only -DNDEBUG" \
    -DCMAKE_C_FLAGS_RELEASE="-O1 -gline-tables-only -DNDEBUG" \
    -DSSLI_FUZZ_SECONDS="${SSLI_FUZZ_SECONDS:-30}"
fi
cmake --build "$dir" -j"$(nproc)"
# Any sanitizer report fails its test: ASan aborts, UBSan halts on the first error.
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=0:abort_on_error=1:strict_string_checks=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
cd "$dir"
ctest --output-on-failure -j"$(nproc)" --timeout 900
