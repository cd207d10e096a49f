#!/usr/bin/env bash
# Where a build's minutes went, from Ninja's own log (BUILD_DIR/.ninja_log of the last build of each output):
# seconds per target folder and kind of step, then the slowest steps. Steps ran two at a time on 2 cores, so the
# sums are CPU-ish seconds, not wall time (that is the span printed first).
# Usage: scripts/build_times.sh [BUILD_DIR] [N]
set -euo pipefail
dir="${1:-build}"
n="${2:-15}"
log="$dir/.ninja_log"
[ -f "$log" ] || { echo "build_times.sh: $log: no Ninja log (configure with -G Ninja)" >&2; exit 2; }
# Ninja keeps one line per output of the newest build; several outputs of one step share start and end times.
awk -F'\t' 'NR > 1 && !seen[$1 FS $2 FS $5]++ { print }' "$log" >"$dir/.ninja_log.steps"
awk -F'\t' 'NR == 1 { lo = $1; hi = $2 } { if ($1 < lo) lo = $1; if ($2 > hi) hi = $2 }
  END { printf "span of the logged steps: %.1f s\n", (hi - lo) / 1000 }' "$dir/.ninja_log.steps"
echo "== seconds by folder and kind"
awk -F'\t' '{
    t = ($2 - $1) / 1000; out = $4; folder = out; sub(/\/.*/, "", folder)
    kind = "link"; if (out ~ /\.o$/) kind = "compile"; else if (out ~ /\.a$/) kind = "archive"
    else if (out ~ /\.(cmake|h|cc)$/) kind = "generate"
    s[folder " " kind] += t; c[folder " " kind]++
  } END { for (k in s) printf "%8.1f  %4d  %s\n", s[k], c[k], k }' "$dir/.ninja_log.steps" | sort -rn
echo "== the $n slowest steps (seconds)"
awk -F'\t' '{ printf "%8.1f  %s\n", ($2 - $1) / 1000, $4 }' "$dir/.ninja_log.steps" | sort -rn | awk -v n="$n" 'NR <= n'
rm -f "$dir/.ninja_log.steps"
