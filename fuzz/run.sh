#!/usr/bin/env bash
# Runs every libFuzzer harness for SECONDS seconds each.
#
#   bash fuzz/run.sh SECONDS
#
# Configures and builds the fuzz build first if needed (clang-14, ASan +
# UBSan, libraries instrumented with -fsanitize=fuzzer-no-link) into
# ${FUZZ_BUILD:-fuzz-build}, relative to the repository root unless absolute.
# Each harness runs on a writable copy of its seed corpus
# (fuzz/corpus/<harness>/ is never written to); the copy and any crash files
# stay in the build folder: <build>/fuzz-corpus/<harness>/ and
# <build>/fuzz-artifacts/<harness>/.
#
# Exit status: 0 when no harness found anything, 1 when one did (each is
# named with its crash file and log), 2 on a usage or build error.
set -euo pipefail

usage() {
  echo "usage: bash fuzz/run.sh SECONDS" >&2
  exit 2
}
[ "$#" -eq 1 ] || usage
seconds=$1
case $seconds in
  '' | *[!0-9]*) usage ;;
esac
[ "$seconds" -ge 1 ] || usage

root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${FUZZ_BUILD:-fuzz-build}
case $build in
  /*) ;;
  *) build=$root/$build ;;
esac

# The harnesses are the fuzz_* targets of fuzz/CMakeLists.txt (one
# vsdm_add_fuzzer line each); this list is read from there.
mapfile -t harnesses < <(sed -n 's/^vsdm_add_fuzzer(\(fuzz_[a-z0-9_]*\).*/\1/p' "$root/fuzz/CMakeLists.txt")
[ "${#harnesses[@]}" -gt 0 ] || { echo "fuzz/run.sh: no vsdm_add_fuzzer line in fuzz/CMakeLists.txt" >&2; exit 2; }

if [ ! -f "$build/CMakeCache.txt" ]; then
  echo "== configuring the fuzz build in $build"
  CC=clang-14 CXX=clang++-14 cmake -S "$root" -B "$build" \
    -DVSDM_BUILD_FUZZ=ON -DVSDM_BUILD_TESTS=OFF -DVSDM_BUILD_BENCH=OFF \
    -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_CXX_FLAGS="-fsanitize=address,undefined -fsanitize=fuzzer-no-link -fno-sanitize-recover=undefined" ||
    { echo "fuzz/run.sh: configuring $build failed" >&2; exit 2; }
elif ! grep -q '^VSDM_BUILD_FUZZ:BOOL=ON$' "$build/CMakeCache.txt"; then
  echo "fuzz/run.sh: $build is not a fuzz build (VSDM_BUILD_FUZZ is not ON); set FUZZ_BUILD" >&2
  exit 2
else
  # An existing build learns of harnesses added since it was configured.
  cmake "$build" > /dev/null || { echo "fuzz/run.sh: reconfiguring $build failed" >&2; exit 2; }
fi
echo "== building ${harnesses[*]}"
cmake --build "$build" --target "${harnesses[@]}" -j2 ||
  { echo "fuzz/run.sh: building the harnesses failed" >&2; exit 2; }

# Sanitizer reports with stacks; a user's own settings win.
export ASAN_OPTIONS=${ASAN_OPTIONS:-abort_on_error=0:detect_leaks=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}

failed=()
for h in "${harnesses[@]}"; do
  corpus=$build/fuzz-corpus/$h
  artifacts=$build/fuzz-artifacts/$h
  log=$build/fuzz-artifacts/$h.log
  mkdir -p "$corpus" "$artifacts"
  # Fresh seeds on every run; what earlier runs found stays.
  if [ -d "$root/fuzz/corpus/$h" ]; then
    cp -R "$root/fuzz/corpus/$h"/. "$corpus"/
  fi
  # Crash files of earlier runs are kept; this run reports only its own.
  stamp=$artifacts/.started
  : >"$stamp"
  echo "== $h: ${seconds}s"
  status=0
  "$build/fuzz/$h" "$corpus" \
    -max_total_time="$seconds" -rss_limit_mb=2048 -timeout=10 -max_len=65536 \
    -artifact_prefix="$artifacts/" -print_final_stats=1 >"$log" 2>&1 || status=$?
  runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -n 1)
  files=$(find "$corpus" -type f | wc -l)
  if [ "$status" -eq 0 ]; then
    echo "   ok: ${runs:-?} runs, corpus $files files"
  else
    echo "   FOUND A BUG (exit $status); log: $log"
    find "$artifacts" -type f ! -name .started -newer "$stamp" | while IFS= read -r f; do
      echo "   crash file: $f"
    done
    grep -m 5 -E 'ERROR|SUMMARY|check failed|runtime error|deadly signal|uncaught|terminate' "$log" |
      sed 's/^/   | /' || true
    failed+=("$h")
  fi
done

if [ "${#failed[@]}" -gt 0 ]; then
  echo "fuzz/run.sh: ${#failed[@]} harness(es) found a bug: ${failed[*]}" >&2
  echo "reproduce with: $build/fuzz/<harness> <crash file>" >&2
  exit 1
fi
echo "fuzz/run.sh: all ${#harnesses[@]} harnesses ran ${seconds}s without a finding"
