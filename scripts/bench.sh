#!/usr/bin/env bash
# Reproduces the figures of docs/benchmarks.md: the criterion benches of auv-core
# (RK45 on Arenstorf, per-state transforms, the book's closed loops with their RHS floor), the
# headline (bench/headline.py: book-4.3 cold and warm against a scipy loop, quiet and busy), then
# bench/bench.py (the scenarios, integrate, simulate_many and monte_carlo scaling, growth with
# horizon and tolerance, transforms on 10⁶ states), the latency of one run in Rust and through
# auv.simulate (the Python edge), the cost growth of auv run and auv.simulate to 10⁵ s
# (bench/cost_growth.py), and the MCAP recording throughput (auv-record's record_throughput
# bench) with the peak memory of `auv run` at two run lengths (crates/auv-cli/benches/record.sh,
# once each). CI runs only `bench/headline.py --quick`, which asserts step counts and states.
#
# Needs a Python with auv installed in release mode and the test extra (scipy), e.g.
#   python3 -m venv .venv && .venv/bin/pip install '.[test]'
#   PYTHON=.venv/bin/python scripts/bench.sh            # everything
#   PYTHON=.venv/bin/python scripts/bench.sh --quick    # bench.py with fewer repetitions
# Extra arguments go to bench/bench.py. The markdown tables go to stdout and to
# target/bench/*.txt; the cost-growth plot to target/bench/growth.png (when matplotlib is there).
set -euo pipefail
cd "$(dirname "$0")/.."

PYTHON="${PYTHON:-python3}"
out="${CARGO_TARGET_DIR:-target}/bench"
mkdir -p "$out"

if ! "$PYTHON" -c "import auv, scipy" 2>/dev/null; then
    echo "error: $PYTHON cannot import auv and scipy; install the package first:" >&2
    echo "  python3 -m venv .venv && .venv/bin/pip install '.[test]'" >&2
    echo "  PYTHON=.venv/bin/python $0" >&2
    exit 1
fi

step() { printf '\n==> %s\n' "$*"; }

step "machine"
cpu_field() { grep -m1 "^$1" /proc/cpuinfo | cut -d: -f2- | sed 's/^ //'; }
simd=SSE2
grep -qw avx2 /proc/cpuinfo && simd=AVX2
grep -qw avx512f /proc/cpuinfo && simd=AVX-512
echo "nproc: $(nproc); CPU: $(cpu_field 'model name') (family $(cpu_field 'cpu family'), model $(cpu_field 'model\s'), $simd)"
echo "load average: $(cut -d' ' -f1-3 /proc/loadavg)"
rustc --version

step "cargo bench: integrate, kinematics, closed_loop"
cargo bench -p auv-core --bench integrate --bench kinematics --bench closed_loop 2>&1 |
    tee "$out/criterion.txt" | grep -E '^[a-z_]+/|time:|thrpt:|nfev|^\||µs/solve'

step "the headline: book-4.3 cold and warm against the scipy loop, quiet and under two busy processes"
"$PYTHON" bench/headline.py --load 2 | tee "$out/headline.txt"

step "a call after a pause: ours and json.dumps after spinning or sleeping 0.2-20 ms (bench/cold.py)"
"$PYTHON" bench/cold.py | tee "$out/cold.txt"

step "bench/bench.py $*"
plot=()
if "$PYTHON" -c "import matplotlib" 2>/dev/null; then
    plot=(--plot "$out/growth.png")
fi
"$PYTHON" bench/bench.py "${plot[@]}" "$@" | tee "$out/python.txt"

step "the Python edge: one run in Rust, then one auv.simulate call (call_latency, bench.py --only edge)"
cargo bench -p auv-core --bench call_latency 2>&1 | tee "$out/call_latency.txt" | grep -E '^\|'
"$PYTHON" bench/bench.py --only edge | tee "$out/edge.txt"

step "cost growth: auv run and auv.simulate against simulated time and output rate"
"$PYTHON" bench/cost_growth.py | tee "$out/cost_growth.txt"

step "MCAP recording: the recorder alone (auv-record), then auv run for 360 s and 3600 s at 100 Hz (peak RSS flat)"
RUNS=1 LONG=0 bash crates/auv-cli/benches/record.sh 2>&1 | tee "$out/record.txt" |
    grep -E 'recorder alone|^==|Elapsed|Maximum resident|file size'

if "$PYTHON" -c "import gymnasium" 2>/dev/null; then
    step "auv.gym: environment steps per second, single and vectorized, against auv.simulate calls"
    "$PYTHON" bench/gym.py | tee "$out/gym.txt"
fi
