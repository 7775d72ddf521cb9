#!/usr/bin/env bash
# Run each libFuzzer harness for a bounded time, seeded from the test vectors,
# then replay the regression inputs.  usage: fuzz/run.sh BUILD_FUZZ_DIR SECONDS
set -euo pipefail
bin=$1
secs=$2
here=$(cd "$(dirname "$0")" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mkdir -p "$work/open" "$work/scene" "$work/nrrd" "$work/stream" "$work/part"
cp "$here"/../format-spec/vectors/*.vxt "$work/open/"
cp "$here"/../format-spec/vectors/*.vxt "$work/stream/"
cp "$here"/../examples/*.scene "$work/scene/"
cp "$here"/seeds/nrrd/* "$work/nrrd/"
cp "$here"/seeds/part/* "$work/part/"
for h in open scene nrrd stream part; do cp "$here"/regressions/* "$work/$h/" 2>/dev/null || true; done
for h in open scene nrrd stream part; do
  log="$work/$h.log"
  if ! "$bin/fuzz_$h" -max_total_time="$secs" -max_len=65536 -rss_limit_mb=2048 -timeout=10 \
      -dict="$here/vxt.dict" -artifact_prefix="$work/crash-$h-" "$work/$h" > "$log" 2>&1; then
    tail -40 "$log"
    echo "fuzz_$h found a failure; inputs: $(ls "$work"/crash-$h-* 2>/dev/null)" >&2
    mkdir -p "$here/regressions-new" && cp "$work"/crash-$h-* "$here/regressions-new/" 2>/dev/null || true
    exit 1
  fi
  grep -E "^#[0-9]+.*DONE|stat::number_of_executed_units" "$log" | tail -1 | sed "s/^/fuzz_$h: /"
done
