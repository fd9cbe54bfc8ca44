#!/usr/bin/env bash
# Runs the fuzz targets of a VANTAGE_FUZZ build (docs/fuzzing.md): `make fuzz` and `make fuzz-smoke`.
#   tests/fuzz/run_fuzzers.sh BUILD SECONDS [TARGET...]
# Each target runs SECONDS with the seed corpus tests/fuzz/corpus/<target>/ and the seeds that
# BUILD/bin/fuzz_seeds writes, keeping what it finds in BUILD/corpus/<target>/ (outside the source
# tree; reused by the next run). A crash, leak, sanitizer report, timeout or out-of-memory stops
# that target with its input saved as BUILD/fuzz-artifacts/<target>/crash-* (or leak-, timeout-,
# oom-); the script goes on with the others and exits 1.
set -uo pipefail
cd "$(dirname "$0")/../.."

build=${1:?usage: run_fuzzers.sh BUILD SECONDS [TARGET...]}
seconds=${2:?usage: run_fuzzers.sh BUILD SECONDS [TARGET...]}
shift 2
targets=("$@")
[ ${#targets[@]} -eq 0 ] && targets=(mission_yaml depth_frame mesh point_cloud map flight_area session)

mkdir -p "$build/tmp" "$build/fuzz-logs"
export TMPDIR="$PWD/$build/tmp"  # the targets' scratch folders
rm -rf "$build/seeds"
"$build/bin/fuzz_seeds" "$build/seeds" > /dev/null || exit 1

failed=0
start=$(date +%s)
printf '%-13s %9s %8s %7s  %s\n' target runs exec/s corpus result
for t in "${targets[@]}"; do
  mkdir -p "$build/corpus/$t" "$build/fuzz-artifacts/$t" "$build/seeds/$t"
  dict=()
  [ -f "tests/fuzz/$t.dict" ] && dict=(-dict="tests/fuzz/$t.dict")
  log="$build/fuzz-logs/$t.log"
  "$build/bin/fuzz_$t" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
    -print_final_stats=1 "${dict[@]}" -artifact_prefix="$build/fuzz-artifacts/$t/" \
    "$build/corpus/$t" "tests/fuzz/corpus/$t" "$build/seeds/$t" > "$log" 2>&1
  rc=$?
  runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log")
  speed=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log")
  corpus=$(find "$build/corpus/$t" -type f | wc -l)
  if [ $rc -eq 0 ]; then
    result=ok
  else
    failed=1
    artifact=$(sed -n 's/.*Test unit written to //p' "$log" | tail -1)
    result="FAILED (exit $rc): ${artifact:-see $log}"
  fi
  printf '%-13s %9s %8s %7s  %s\n' "$t" "${runs:-?}" "${speed:-?}" "$corpus" "$result"
  if [ $rc -ne 0 ]; then
    grep -E 'ERROR|SUMMARY|runtime error|what\(\)|terminate' "$log" | head -8 | sed 's/^/    /'
  fi
done
echo "fuzzing took $(( $(date +%s) - start )) s; logs in $build/fuzz-logs/"
exit $failed
