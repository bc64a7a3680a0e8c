#!/usr/bin/env bash
# Runs every bench/*_bench program built in $MORPHFQ_BENCH_DIR on one core and writes the
# medians to the Markdown file given as $1 (bench/RESULTS.md), with machine, date, command.
set -euo pipefail
out=${1:?usage: run_all.sh RESULTS.md}
dir=${MORPHFQ_BENCH_DIR:?set MORPHFQ_BENCH_DIR to the build directory of bench/}
here=$(cd "$(dirname "$0")" && pwd)
tmp=$(mktemp)
trap 'rm -f "$tmp" "$tmp.json"' EXIT
cpu=$(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //')
{
  echo "# Benchmark results"
  echo
  echo "- date: $(date -u '+%Y-%m-%d %H:%M UTC')"
  echo "- machine: $(uname -m), ${cpu}, $(nproc) cores"
  echo "- command: \`cmake --build build --target bench-results\` (bench/run_all.sh: each program pinned to core 0 with taskset, 5 repetitions, medians)"
  echo
  echo "| program | benchmark | median wall time | median CPU time | counters |"
  echo "|---|---|---|---|---|"
} > "$tmp"
for program in "$dir"/*_bench; do
  [ -x "$program" ] || continue
  taskset -c 0 "$program" --benchmark_repetitions=5 --benchmark_report_aggregates_only=true \
    --benchmark_format=json > "$tmp.json" 2>/dev/null
  python3 "$here/summarize.py" "$tmp.json" "$(basename "$program")" >> "$tmp"
done
mv "$tmp" "$out"
chmod 644 "$out"  # mktemp made it private
trap - EXIT
rm -f "$tmp.json"
echo "wrote $out"
