#!/usr/bin/env bash
# Recording throughput and peak memory of `auv run` (release build).
#
#   bash crates/auv-cli/benches/record.sh
#
# 1. the recorder alone on 360 000 synthetic samples (3600 s at 100 Hz), no simulation;
# 2. `auv run` end to end on book-4.3 for 3600 s at 100 Hz, and for 360 s, with peak RSS
#    (/usr/bin/time -v) to show that memory stays flat in the run length.
set -euo pipefail
cd "$(dirname "$0")/../../.."
export CARGO_TARGET_DIR="${CARGO_TARGET_DIR:-target}"
cargo build --release -q -p auv-cli
bin="$CARGO_TARGET_DIR/release/auv"
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT

echo "== recorder alone (synthetic samples)"
cargo bench -q -p auv-core --bench record_throughput 2>&1 | grep 'recorder alone'

for end in 360 3600; do
    echo "== auv run book-4.3 --set time.end=$end --set time.step=0.01"
    /usr/bin/time -v "$bin" run book-4.3 --set time.end=$end --set time.step=0.01 -o "$out/run.mcap" \
        2> "$out/time.txt"
    grep -E 'Maximum resident set size|Elapsed \(wall' "$out/time.txt"
    ls -l "$out/run.mcap" | awk '{print "file size: " $5 " bytes"}'
done
