#!/usr/bin/env bash
# Run each libFuzzer harness for a bounded time, seeded from the test vectors,
# then replay the regression inputs.
# usage: fuzz/run.sh BUILD_FUZZ_DIR SECONDS [CORPUS_DIR]   (VXT_FUZZ_PARALLEL=N: N at a time;
# VXT_FUZZ_TIMEOUT=S: an input slower than S seconds is a finding, default 10 -- raise it for a
# long run beside other work, whose wall-clock time a busy machine stretches; libFuzzer's
# clock is the wall's, so a run paused (kill -STOP) for longer than S reports each paused
# harness's input as a timeout and stops that harness: keep pauses shorter;
# VXT_FUZZ_HARNESSES="open part": those alone, default all five)
# CORPUS_DIR (a long, opt-in run): the corpora live there, one folder a harness,
# seeded on first use and kept between runs (fuzz/coverage.sh CORPUS_DIR replays
# them); without it they live in a temporary folder.  Prints each harness's
# executions and executions per second.
set -euo pipefail
bin=$1
secs=$2
here=$(cd "$(dirname "$0")" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
corp=${3:-$work}
harnesses=${VXT_FUZZ_HARNESSES:-open scene nrrd stream part}
mkdir -p "$corp"
for h in $harnesses; do
  [ -d "$corp/$h" ] && [ -n "$(ls -A "$corp/$h")" ] && continue # kept from an earlier run
  mkdir -p "$corp/$h"
  case $h in
    open) python3 "$here/seed_modes.py" "$here/../format-spec/vectors" "$corp/open"
      python3 "$here/seed_modes.py" "$here/seeds/open" "$corp/open" ;;
    stream) cp "$here"/../format-spec/vectors/*.vxt "$corp/stream/" ;;
    scene) cp "$here"/../examples/*.scene "$here"/seeds/scene/* "$corp/scene/" ;;
    nrrd) cp "$here"/seeds/nrrd/* "$corp/nrrd/" ;;
    part) cp "$here"/seeds/part/* "$corp/part/" ;;
  esac
  cp "$here"/regressions/* "$corp/$h/" 2>/dev/null || true
done
# one harness: its run, then its line (executions, rate, corpus); 1 on a finding
fuzz_one() {
  local h=$1 log="$work/$1.log"
  if ! "$bin/fuzz_$h" -max_total_time="$secs" -max_len=65536 -rss_limit_mb=2048 -timeout="${VXT_FUZZ_TIMEOUT:-10}" \
      -dict="$here/vxt.dict" -artifact_prefix="$work/crash-$h-" -print_final_stats=1 "$corp/$h" > "$log" 2>&1; then
    tail -40 "$log"
    echo "fuzz_$h found a failure; inputs: $(ls "$work"/crash-$h-* 2>/dev/null)" >&2
    mkdir -p "$here/regressions-new" && cp "$work"/crash-$h-* "$here/regressions-new/" 2>/dev/null || true
    return 1
  fi
  local runs rate
  runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log" | tail -1)
  echo "fuzz_$h: ${runs:-?} executions, ${rate:-?}/s, corpus $(ls "$corp/$h" | wc -l) inputs"
}
# VXT_FUZZ_PARALLEL=N runs N harnesses at a time (a long run on N cores); default 1
par=${VXT_FUZZ_PARALLEL:-1}
fail=0
running=0
for h in $harnesses; do
  fuzz_one "$h" > "$work/$h.line" 2>&1 &
  running=$((running + 1))
  if [ "$running" -ge "$par" ]; then
    wait -n || fail=1
    running=$((running - 1))
  fi
done
while [ "$running" -gt 0 ]; do
  wait -n || fail=1
  running=$((running - 1))
done
total=0
for h in $harnesses; do
  cat "$work/$h.line"
  runs=$(sed -n "s/^fuzz_$h: \([0-9]*\) executions.*/\1/p" "$work/$h.line")
  total=$((total + ${runs:-0}))
done
echo "fuzz: $total executions in all"
[ "$fail" -eq 0 ] || exit 1
