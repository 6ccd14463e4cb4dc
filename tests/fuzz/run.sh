#!/usr/bin/env bash
# Runs every libFuzzer target of tests/fuzz over its seed corpus for SECONDS each, two at a time
# (the machine's two cores), and fails if any finds a crash, a sanitizer report, a leak, an
# input slower than 1 s, an allocation over 512 MB or a resident size over 2 GB.
#   usage: tests/fuzz/run.sh BUILD_DIR SECONDS [TARGET...]
# New inputs go to a scratch corpus under $FUZZ_WORK (default: a temporary folder), never into
# tests/fuzz/corpus, which only the maintainers change. The last lines of each log (executions,
# coverage) are printed; crash inputs are kept in $FUZZ_WORK/TARGET/ to reproduce with
#   BUILD_DIR/fuzz_TARGET FILE
# FUZZ_SEED (default 1) fixes libFuzzer's random seed, so that make test explores the same way
# each time and a failure there can be replayed; the long runs take their seed from the clock.
# A failure prints the report's stack and each failing input (up to 4 KiB) in base64, so that a
# CI log alone is enough to reproduce it: base64 -d > crash; BUILD_DIR/fuzz_TARGET crash.
# FUZZ_LONG=1 (the long runs, on a machine doing other work): libFuzzer's fork mode, which goes on
# past a timeout; afterwards each timeout input is run again alone, and only one still over 1 s
# there counts (a timeout measured on a busy machine is wall time, not the input's).
set -euo pipefail
build=${1:?usage: run.sh BUILD_DIR SECONDS [TARGET...]}
seconds=${2:?usage: run.sh BUILD_DIR SECONDS [TARGET...]}
shift 2
here=$(cd "$(dirname "$0")" && pwd)
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(scene abstraction settings mesh png jpeg exr hdr)
work=${FUZZ_WORK:-$(mktemp -d /tmp/inkmat-fuzz-run.XXXXXX)}
mkdir -p "$work"

run_one() {
  local t=$1 dir="$work/$1"
  mkdir -p "$dir/corpus"
  local mode=()
  if [ "${FUZZ_LONG:-0}" = 1 ]; then mode=(-fork=1 -ignore_timeouts=1); else mode=(-seed="${FUZZ_SEED:-1}"); fi
  # ASan: leaks are findings; UBSan stops at the first report (-fno-sanitize-recover).
  if ASAN_OPTIONS=detect_leaks=1:allocator_may_return_null=0 LSAN_OPTIONS="suppressions=$here/lsan.supp" \
     "$build/fuzz_$t" "${mode[@]}" -max_total_time="$seconds" -timeout=1 -malloc_limit_mb=512 -rss_limit_mb=2048 \
       -print_final_stats=1 -artifact_prefix="$dir/" "$dir/corpus" "$here/corpus/$t" > "$dir/log" 2>&1; then
    local runs cov slow=0
    runs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$dir/log" | grep -o '[0-9]*$' ||
           grep -o '^#[0-9]*' "$dir/log" | tail -1 | tr -d '#' || echo "?")
    cov=$(grep -o 'cov: [0-9]*' "$dir/log" | tail -1 | grep -o '[0-9]*' || echo "?")
    for f in "$dir"/timeout-*; do
      [ -e "$f" ] || continue
      local ms
      # After a seed: the first input of a process also pays for loading the image codec.
      ms=$("$build/fuzz_$t" "$(ls "$here/corpus/$t"/* | head -1)" "$f" 2>&1 | grep -o 'Executed .* in [0-9]* ms' | tail -1 |
           grep -o '[0-9]* ms' | grep -o '[0-9]*')
      echo "fuzz_$t: timeout input $(basename "$f") takes ${ms:-?} ms alone"
      [ "${ms:-0}" -gt 1000 ] && slow=1
    done
    local corpus_size
    corpus_size=$(ls "$dir/corpus" | wc -l)
    echo "fuzz_$t: $([ $slow = 0 ] && echo ok || echo SLOW INPUT), $runs inputs in ${seconds} s, coverage $cov edges, corpus $corpus_size new inputs"
    [ $slow = 0 ]
  else
    echo "fuzz_$t: FAILED (log: $dir/log)"
    # The report: from its first line (==PID==ERROR, or libFuzzer's own) to its summary.
    awk '/^==[0-9]+==|^ERROR:|deadly signal|^terminate called|what\(\):/ {on=1} on {print; n++} /^SUMMARY/ {exit} n>=80 {exit}' "$dir/log"
    for f in "$dir"/crash-* "$dir"/leak-* "$dir"/oom-* "$dir"/timeout-* "$dir"/slow-unit-*; do
      [ -e "$f" ] || continue
      if [ "$(stat -c %s "$f")" -le 4096 ]; then echo "fuzz_$t: input $(basename "$f"), base64: $(base64 -w0 "$f")"
      else echo "fuzz_$t: input $(basename "$f") ($(stat -c %s "$f") bytes, kept in $dir)"; fi
    done
    return 1
  fi
}
export -f run_one
export build seconds here work
printf '%s\n' "${targets[@]}" | xargs -P 2 -I{} bash -c 'run_one {}'
