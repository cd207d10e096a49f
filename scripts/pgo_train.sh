#!/usr/bin/env bash
# The training run of the profile-guided build (scripts/build.sh): `kickscope import` of simulated matches as teams
# import them. A Division A log with tracker packets and no telemetry (as the league's official logs: the quick
# camera-frame scan), plain and again (a re-import that replaces the match), gzip; the same with 100 Hz telemetry
# (velocity tracking); and a Division B log without tracker packets (tracking from the raw camera frames).
# Usage: scripts/pgo_train.sh path/to/instrumented/kickscope
set -euo pipefail
kickscope="$1"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
"$kickscope" sim --division A --players 11 --tracker --telemetry-hz 0 --duration 120 --seed 3 --out "$work/a.log" >/dev/null
"$kickscope" sim --division A --players 11 --tracker --telemetry-hz 0 --duration 60 --seed 4 --out "$work/a.log.gz" >/dev/null
"$kickscope" sim --division A --players 11 --tracker --duration 60 --seed 5 --out "$work/t.log.gz" >/dev/null
"$kickscope" sim --division B --players 6 --duration 60 --seed 6 --out "$work/b.log.gz" >/dev/null
for log in a.log a.log a.log.gz t.log.gz b.log.gz; do
  "$kickscope" import "$work/$log" --db "$work/train.db" >/dev/null
done
