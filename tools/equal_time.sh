#!/usr/bin/env bash
# The equal-time suite (docs/results.md, "Equal time against the path tracer"): for each scene,
# the path tracer and progressive lightcuts (alpha 2/3, the scene's render defaults) for TIME
# seconds each on 2 threads, RMS and relMSE against a long path-traced reference over time,
# one markdown table for all scenes and one log-log plot per scene.
#
# Usage: tools/equal_time.sh [--smoke] [--out DIR] [--time SECONDS] [--ref-time SECONDS] [SCENE_NAME ...]
#   --smoke      a quick check of the suite itself (sunpatch at 32x32, seconds, not minutes)
#   --out DIR    where the CSVs, plots and equal-time.md go (default docs/results); the final
#                images stay in out/equal-time
#   SCENE_NAME   blinds, sunpatch, cornell-box, cornell-glossy (default: all four)
# References are kept in out/refs/<name>-<w>x<h>-ref.exr and made only when missing, by
#   plc render SCENE --integrator path --width W --height H --seed 777 --time REF_TIME -o REF --stats
# with the --stats line (its pass count) beside it in <ref>.json. The reference is the same
# path tracer with another seed, so its own noise is known: with N samples per pixel in the
# reference and n in a path-traced run, that run's MSE is A/n + A/N, which gives A, and A/N is what the
# reference's noise adds to every method's MSE. The ratio table gives RMS as measured and
# with that floor taken out.
# Environment: PLC (default build/plc).
set -euo pipefail
cd "$(dirname "$0")/.."
PLC=${PLC:-build/plc}
OUT=docs/results
TIME=120
REF_TIME=2400
REFS=out/refs
WORK=out/equal-time  # the final images (EXR), too big for docs/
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
  WORK=$OUT/work
  rm -rf "$REFS"  # a fresh reference each time: the smoke test checks that part too
fi
mkdir -p "$OUT" "$REFS" "$WORK"
table=$OUT/equal-time.md
{
  echo "| scene | resolution | method | $(for t in $TIMES; do printf 'RMS %s s | ' "$t"; done)$(for t in $TIMES; do printf 'relMSE %s s | ' "$t"; done)passes |"
  echo "|$(for _ in 1 2 3 $TIMES $TIMES 1; do printf ' --- |'; done)"
} > "$table.tmp"
: > "$table.ratios"
: > "$table.bias"
for entry in $ALL; do
  IFS=: read -r name scene res <<< "$entry"
  if [ ${#names[@]} -gt 0 ] && [[ ! " ${names[*]} " =~ " $name " ]]; then continue; fi
  ref=$REFS/$name-${res}x$res-ref.exr
  if [ ! -f "$ref" ]; then
    echo "equal_time: making the reference $ref ($REF_TIME s)" >&2
    "$PLC" render "$scene" --integrator path --width "$res" --height "$res" --seed 777 --time "$REF_TIME" -q \
      -o "$ref" --stats \
      > "$ref.json"
  fi
  # Samples per pixel: the reference's (its passes times the scene's spp, unless the sidecar
  # says "samples") and a path-traced pass's (the scene's spp).
  spp=$(grep -o '"spp": *[0-9]*' "$scene" | grep -o '[0-9]*$' || echo 1)
  refSamples=$(grep -o '"samples": [0-9]*' "$ref.json" 2>/dev/null | grep -o '[0-9]*$' || true)
  if [ -z "$refSamples" ]; then
    refPasses=$(grep -o '"passes": [0-9]*' "$ref.json" 2>/dev/null | grep -o '[0-9]*$' || echo 0)
    refSamples=$((refPasses * spp))
  fi
  csv=$WORK/equal-time-$name.csv
  # A run before this one may have left an early image of another iteration count.
  rm -f "$WORK/equal-time-$name"-*.exr
  "$PLC" converge "$scene" --width "$res" --height "$res" --threads 2 --reference "$ref" --alphas 0.667 --with-path \
    --time "$TIME" --images -q -o "$csv"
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
  # The reference's noise floor (see above) and the ratios, raw and without the floor.
  awk -F, -v name="$name" -v times="$TIMES" -v N="$refSamples" -v spp="$spp" '
    NR == 1 { for (i = 1; i <= NF; ++i) col[$i] = i; next }
    { c = $col["config"] == "path" ? "p" : "l"; t = $col["seconds"] + 0; nt = split(times, T, " ")
      for (k = 1; k <= nt; ++k) if (t <= T[k] + 0) { rms[c, k] = $col["rms"] + 0; it[c, k] = $col["iteration"] * spp } }
    END {
      floor = 0; m = 0
      if (N > 0) for (k = 1; k <= nt; ++k) if (it["p", k] > 0) { A = rms["p", k] ^ 2 / (1 / it["p", k] + 1 / N); floor += A / N; ++m }
      if (m > 0) floor /= m
      line = "| " name " | " (N > 0 ? N : "?") " | " sprintf("%.5f", sqrt(floor)) " |"
      for (k = 1; k <= nt; ++k) line = line sprintf(" %.2f |", rms["l", k] > 0 ? rms["p", k] / rms["l", k] : 0)
      for (k = 1; k <= nt; ++k) {
        p2 = rms["p", k] ^ 2 - floor; l2 = rms["l", k] ^ 2 - floor
        line = line (p2 > 0 && l2 > 0 ? sprintf(" %.2f |", sqrt(p2 / l2)) : " n/a |")
      }
      print line
    }' "$csv" >> "$table.ratios"
  # Bias against noise of the lightcuts image (tools/bias_check.py), if python3 is there.
  cp "$csv" "$OUT/"
  [ -f "${csv%.csv}.png" ] && cp "${csv%.csv}.png" "$OUT/"
  final=$(ls "$WORK/equal-time-$name"-alpha_*.exr 2>/dev/null | grep -v early | head -1 || true)
  early=$(ls "$WORK/equal-time-$name"-alpha_*-early-*.exr 2>/dev/null | head -1 || true)
  if [ -n "$final" ] && [ -n "$early" ] && command -v python3 > /dev/null; then
    n=$(awk -F, 'NR > 1 && $1 != "path" { n = $4 } END { print n }' "$csv")
    m=${early##*-early-}; m=${m%.exr}
    # The path tracer's final image, independent of the reference, measures the reference's
    # own block noise, which bias_check then takes out of the excess.
    pathArgs=()
    pathImage=$WORK/equal-time-$name-path.exr
    pathPasses=$(awk -F, 'NR > 1 && $1 == "path" { n = $4 } END { print n + 0 }' "$csv")
    if [ -f "$pathImage" ] && [ "$pathPasses" -gt 0 ] && [ "$refSamples" -gt 0 ]; then
      pathArgs=(--path "$pathImage" $((pathPasses * spp)) "$refSamples")
    fi
    echo "- $name: $(python3 tools/bias_check.py --plc "$PLC" "${pathArgs[@]}" "$final" "$n" "$early" "$m" "$ref" | tr '\n' ' ')" \
      >> "$table.bias"
  fi
done
rows=$(grep -c "path tracer" "$table.tmp" || true)
lc=$(grep -c "progressive lightcuts" "$table.tmp" || true)
if [ "$rows" -lt 1 ] || [ "$rows" != "$lc" ] || grep -q "|  |" "$table.tmp"; then
  echo "equal_time: incomplete table $table.tmp" >&2
  exit 1
fi
{
  cat "$table.tmp"
  echo
  echo "| scene | reference samples per pixel | reference noise (RMS) |$(for t in $TIMES; do printf ' RMS(path) / RMS(lightcuts) at %s s |' "$t"; done)$(for t in $TIMES; do printf ' without the reference noise, %s s |' "$t"; done)"
  echo "|$(for _ in 1 2 3 $TIMES $TIMES; do printf ' --- |'; done)"
  cat "$table.ratios"
  if [ -s "$table.bias" ]; then
    echo
    echo "Bias of the lightcuts image against its noise (8x8 blocks, relative; tools/bias_check.py):"
    echo
    cat "$table.bias"
  fi
} > "$table"
rm -f "$table.tmp" "$table.ratios" "$table.bias"
echo "equal_time: wrote $table" >&2
cat "$table"
