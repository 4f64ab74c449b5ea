#!/usr/bin/env bash
# The equal-time suite (docs/results.md, "Equal time against the path tracer"): for each scene,
# the path tracer and progressive lightcuts (alpha 2/3, the scene's render defaults) for TIME
# seconds each on 2 threads, RMS and relMSE against a long path-traced reference over time,
# one markdown table for all scenes and one log-log plot per scene.
#
# Usage: tools/equal_time.sh [--smoke] [--out DIR] [--time SECONDS] [--ref-time SECONDS] [SCENE_NAME ...]
#   --smoke      a quick check of the suite itself (sunpatch at 32x32, seconds, not minutes)
#   --out DIR    where the CSVs, plots and equal-time.md go (default docs/results)
#   SCENE_NAME   blinds, sunpatch, cornell-box, cornell-glossy (default: all four)
# References are kept in out/refs/<name>-<w>x<h>-ref.exr and made only when missing, by
#   plc reference SCENE --width W --height H --seed 777 --time REF_TIME -o REF
# Environment: PLC (default build/plc).
set -euo pipefail
cd "$(dirname "$0")/.."
PLC=${PLC:-build/plc}
OUT=docs/results
TIME=120
REF_TIME=2400
REFS=out/refs
TIMES="30 60 120"
smoke=0
names=()
while [ $# -gt 0 ]; do
  case "$1" in
    --smoke) smoke=1 ;;
    --out) OUT=$2; shift ;;
    --time) TIME=$2; shift ;;
    --ref-time) REF_TIME=$2; shift ;;
    -h|--help) sed -n '2,13p' "$0"; exit 0 ;;
    -*) echo "equal_time: unknown option $1" >&2; exit 2 ;;
    *) names+=("$1") ;;
  esac
  shift
done
# name scene resolution
ALL="blinds:scenes/blinds/blinds.json:512 sunpatch:scenes/sunpatch/sunpatch.json:256
cornell-box:scenes/cornell-box/cornell-box.json:256 cornell-glossy:scenes/cornell-glossy/cornell-glossy.json:256"
if [ $smoke = 1 ]; then
  ALL="sunpatch:scenes/sunpatch/sunpatch.json:32"; TIME=3; REF_TIME=4; TIMES="1 2 3"; REFS=$OUT/refs
  names=()
fi
mkdir -p "$OUT" "$REFS"
table=$OUT/equal-time.md
{
  echo "| scene | resolution | method | $(for t in $TIMES; do printf 'RMS %s s | ' "$t"; done)$(for t in $TIMES; do printf 'relMSE %s s | ' "$t"; done)passes |"
  echo "|$(for _ in 1 2 3 $TIMES $TIMES 1; do printf ' --- |'; done)"
} > "$table.tmp"
ratios=""
for entry in $ALL; do
  IFS=: read -r name scene res <<< "$entry"
  if [ ${#names[@]} -gt 0 ] && [[ ! " ${names[*]} " =~ " $name " ]]; then continue; fi
  ref=$REFS/$name-${res}x$res-ref.exr
  if [ ! -f "$ref" ]; then
    echo "equal_time: making the reference $ref ($REF_TIME s)" >&2
    "$PLC" reference "$scene" --width "$res" --height "$res" --seed 777 --time "$REF_TIME" -q -o "$ref"
  fi
  csv=$OUT/equal-time-$name.csv
  "$PLC" converge "$scene" --width "$res" --height "$res" --threads 2 --reference "$ref" --alphas 0.667 --with-path \
    --time "$TIME" -q -o "$csv"
  # Each cell: the running average's error after the last pass that ended by that time.
  awk -F, -v name="$name" -v res="${res}x$res" -v times="$TIMES" '
    NR == 1 { for (i = 1; i <= NF; ++i) col[$i] = i; next }
    { c = $col["config"]; if (!(c in seen)) { seen[c] = 1; order[++n] = c }
      t = $col["seconds"] + 0; nt = split(times, T, " ")
      for (k = 1; k <= nt; ++k) if (t <= T[k] + 0) { rms[c, k] = $col["rms"]; rel[c, k] = $col["relmse"] }
      passes[c] = $col["iteration"] }
    END {
      for (j = 1; j <= n; ++j) {
        c = order[j]; line = "| " name " | " res " | " (c == "path" ? "path tracer" : "progressive lightcuts, " c) " |"
        for (k = 1; k <= nt; ++k) line = line " " ((c, k) in rms ? sprintf("%.5f", rms[c, k]) : "") " |"
        for (k = 1; k <= nt; ++k) line = line " " ((c, k) in rel ? sprintf("%.5f", rel[c, k]) : "") " |"
        print line " " passes[c] " |"
      }
    }' "$csv" >> "$table.tmp"
done
rows=$(grep -c "path tracer" "$table.tmp" || true)
lc=$(grep -c "progressive lightcuts" "$table.tmp" || true)
if [ "$rows" -lt 1 ] || [ "$rows" != "$lc" ] || grep -q "|  |" "$table.tmp"; then
  echo "equal_time: incomplete table $table.tmp" >&2
  exit 1
fi
# Then RMS(path) / RMS(lightcuts) per scene and time.
{
  cat "$table.tmp"
  echo
  echo "| scene |$(for t in $TIMES; do printf ' RMS(path) / RMS(lightcuts) at %s s |' "$t"; done)"
  echo "|$(for _ in 1 $TIMES; do printf ' --- |'; done)"
  awk -F'|' -v times="$TIMES" 'BEGIN { nt = split(times, T, " ") }
    NR > 2 && NF > 4 { s = $2; gsub(/^ +| +$/, "", s); p = ($4 ~ /path tracer/)
      if (!(s in idx)) { idx[s] = ++n; nm[n] = s }
      for (k = 1; k <= nt; ++k) v[s, p, k] = $(4 + k) + 0 }
    END { for (j = 1; j <= n; ++j) { s = nm[j]; line = "| " s " |"
            for (k = 1; k <= nt; ++k) line = line sprintf(" %.2f |", v[s, 0, k] > 0 ? v[s, 1, k] / v[s, 0, k] : 0)
            print line } }' "$table.tmp"
} > "$table"
rm -f "$table.tmp"
echo "equal_time: wrote $table" >&2
cat "$table"
