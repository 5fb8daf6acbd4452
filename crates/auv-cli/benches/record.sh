#!/usr/bin/env bash
# Recording throughput and peak memory of `auv run` (release build): the figures of the
# "MCAP recording" section of docs/benchmarks.md.
#
#   bash crates/auv-cli/benches/record.sh          # RUNS=3 by default
#   RUNS=5 LONG=0 bash crates/auv-cli/benches/record.sh
#
# 1. the recorder alone (crates/auv-record/benches/record_throughput.rs) on 360 000 synthetic
#    samples (3600 s at 100 Hz), no simulation, with the default settings (zstd level 1 without
#    workers, the writer thread, 1 MiB chunks), then with 4 MiB chunks;
# 2. `auv run` end to end on book-4.3 at 100 Hz for 360 s, 3600 s and (unless LONG=0)
#    36 000 s, with wall and CPU time and peak RSS (/usr/bin/time -v), to show that memory
#    stays flat in the run length.
#
# Each measurement runs RUNS times: on a shared machine, report the range, and the CPU time
# next to the wall clock.
set -euo pipefail
cd "$(dirname "$0")/../../.."
export CARGO_TARGET_DIR="${CARGO_TARGET_DIR:-target}"
runs="${RUNS:-3}"
cargo build --release -q -p auv-cli
cargo bench -q -p auv-record --bench record_throughput --no-run
bin="$CARGO_TARGET_DIR/release/auv"
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT

echo "== recorder alone (synthetic samples)"
for _ in $(seq "$runs"); do
    uptime | sed 's/.*load/load/'
    cargo bench -q -p auv-record --bench record_throughput 2>&1 | grep 'recorder alone'
    AUV_BENCH_ZSTD_THREADS=0 AUV_BENCH_CHUNK_SIZE=4194304 \
        cargo bench -q -p auv-record --bench record_throughput 2>&1 | grep 'recorder alone'
done

ends="360 3600"
[ "${LONG:-1}" = 0 ] || ends="$ends 36000"
for end in $ends; do
    echo "== auv run book-4.3 --set time.end=$end --set time.step=0.01"
    for _ in $(seq "$runs"); do
        uptime | sed 's/.*load/load/'
        /usr/bin/time -v "$bin" run examples/scenarios/book-4.3-approximate-linearization.toml \
            --set time.end="$end" --set time.step=0.01 -q -o "$out/run.mcap" 2> "$out/time.txt"
        grep -E 'Maximum resident set size|Elapsed \(wall|User time|System time' "$out/time.txt"
        ls -l "$out/run.mcap" | awk '{print "file size: " $5 " bytes"}'
    done
done
