#!/usr/bin/env bash
# Runs every libFuzzer harness of a build made with MDNPG_FUZZ (cmake --preset asan) for SECONDS
# each, starting from its seed corpus (tests/fuzz/corpus/<name>, never modified: new inputs go to
# a scratch folder), and prints one line per harness: executions, coverage (libFuzzer's cov:
# edges), corpus size, crashes. Exits 1 if any harness found a crash, leak, timeout or memory
# exhaustion; the offending input is kept under OUT/<name>/ (crash-*, leak-*, timeout-*, oom-*):
# add it to corpus/<name>/ once fixed, which makes it a regression test (fuzz.corpus.<name>).
#
# usage: bash tests/fuzz/run_fuzzers.sh SECONDS [BUILD_DIR (build-asan)] [OUT (BUILD_DIR/fuzz-runs)] [JOBS (1)]
# JOBS > 1 runs that many harnesses at once (each still for SECONDS).
set -euo pipefail
cd "$(dirname "$0")/../.."
seconds=${1:?usage: run_fuzzers.sh SECONDS [BUILD_DIR] [OUT] [JOBS]}
build=${2:-build-asan}
out=${3:-$build/fuzz-runs}
jobs=${4:-1}
[[ $seconds =~ ^[0-9]+$ ]] || { echo "run_fuzzers: SECONDS must be a whole number, got '$seconds'" >&2; exit 2; }
harnesses=(model_json cassandra theta matrix edge_list trace rate_cell report_inputs audit_trace collaborative)
for h in "${harnesses[@]}"; do
  [[ -x $build/bin/fuzz_$h ]] || { echo "run_fuzzers: $build/bin/fuzz_$h missing (cmake --preset asan)" >&2; exit 2; }
  help=$("$build/bin/fuzz_$h" -help=1 2>&1 || true)
  [[ $help == *max_total_time* ]] ||
    { echo "run_fuzzers: $build/bin/fuzz_$h is not a libFuzzer binary (build with MDNPG_FUZZ=ON)" >&2; exit 2; }
done
rm -rf "$out" && mkdir -p "$out"

# A unit slower than 10 s is a hang, per core: with more harnesses than cores each gets a share,
# so the per-input limit grows with the oversubscription (JOBS / cores, rounded up).
cores=$(nproc)
timeout_s=$((10 * ((jobs + cores - 1) / cores)))
run_one() {
  local h=$1 dir="$out/$1"
  mkdir -p "$dir/new"
  # -rss_limit_mb: the harnesses set the project's --max-memory to 32 MiB, so 2 GiB is exhaustion.
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=0 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    "$build/bin/fuzz_$h" -max_total_time="$seconds" -timeout="$timeout_s" -rss_limit_mb=2048 -max_len=65536 \
    -print_final_stats=1 -artifact_prefix="$dir/" "$dir/new" "tests/fuzz/corpus/$h" > "$dir/log.txt" 2>&1 || true
}
export -f run_one
export out build seconds timeout_s
printf '%s\n' "${harnesses[@]}" | xargs -P "$jobs" -I{} bash -c 'run_one {}'

status=0
printf '%-14s %12s %8s %8s %8s\n' harness executions cov corpus findings
for h in "${harnesses[@]}"; do
  dir="$out/$h"
  execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$dir/log.txt" | grep -o '[0-9]*$' | tail -1)
  cov=$(grep -o 'cov: [0-9]*' "$dir/log.txt" | tail -1 | grep -o '[0-9]*$')
  corpus=$(find "$dir/new" "tests/fuzz/corpus/$h" -type f | wc -l)
  findings=$(find "$dir" -maxdepth 1 -type f \( -name 'crash-*' -o -name 'leak-*' -o -name 'timeout-*' -o -name 'oom-*' \) | wc -l)
  printf '%-14s %12s %8s %8s %8s\n' "$h" "${execs:-?}" "${cov:-?}" "$corpus" "$findings"
  if [[ -z ${execs:-} || $findings -gt 0 ]]; then
    status=1
    echo "run_fuzzers: $h: see $dir/log.txt" >&2
    tail -30 "$dir/log.txt" >&2
  fi
done
exit $status
