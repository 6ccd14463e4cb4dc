#!/usr/bin/env bash
# Regenerates docs/figures/: the paper's Figs. 10, 12 and 13 made by inkmat from the scenes in
# scripts/figures/. Needs only the built CLI (make build); runs in about half a minute.
#   usage: scripts/make-figures.sh [path/to/inkmat]
set -euo pipefail
cd "$(dirname "$0")/.."
INKMAT=${1:-build/inkmat}
OUT=docs/figures
SCENES=scripts/figures
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
mkdir -p "$OUT"

render() { "$INKMAT" render -q "$@" >/dev/null; }
# The value of a number in a settings file written beside a drawing ("key": value on its line).
stat() { sed -n "s/.*\"$2\": \([-0-9.e+]*\).*/\1/p" "$1" | head -n 1; }

# --- Fig. 10: rough metal, plain stippling against gloss-preserving placement -------------
"$INKMAT" photoreal -q "$SCENES/rough-metal.json" -o "$TMP/f10_photo.png"
render "$SCENES/rough-metal.json" -o "$TMP/f10_ours.svg" --png "$TMP/f10_ours.png" --debug-dir "$TMP/f10"
echo '{"style": {"texture": {"enabled": false}, "gloss": {"method": "plain"}}}' >"$TMP/threshold.json"
render "$SCENES/rough-metal.json" -o "$TMP/f10_plain.svg" --png "$TMP/f10_plain.png" --settings "$TMP/threshold.json"
"$INKMAT" sheet -o "$OUT/fig10_rough_metal.png" --columns 6 --cell 360 \
  --title "Fig. 10 - rough metal: plain stippling (d) against gloss-preserving placement (e)" \
  "$TMP/f10_photo.png" "photoreal input" \
  "$TMP/f10/1_coverage_target.png" "(a) tone - untextured specular" \
  "$TMP/f10/4_marks_initial.png" "(b) highlight (blue) / tone (red)" \
  "$TMP/f10/5_marks_swapped.png" "(c) after the swap" \
  "$TMP/f10_plain.png" "(d) standard stippling of the tone" \
  "$TMP/f10_ours.png" "(e) gloss-preserving swap"

# --- Fig. 12: texture marks stay dominant over vertical and horizontal tone lines ---------
if [ -f "$SCENES/wood.json" ]; then
  "$INKMAT" photoreal -q "$SCENES/wood.json" -o "$TMP/f12_photo.png"
  for dir in vertical horizontal; do
    echo "{\"style\": {\"marks\": \"hatch\", \"hatch\": {\"direction\": \"$dir\"}}}" >"$TMP/$dir.json"
    render "$SCENES/wood.json" -o "$TMP/f12_$dir.svg" --png "$TMP/f12_$dir.png" --settings "$TMP/$dir.json" \
      --debug-dir "$TMP/f12_$dir"
  done
  "$INKMAT" sheet -o "$OUT/fig12_texture_dominance.png" --columns 4 --cell 420 \
    --title "Fig. 12 - texture marks stay dominant: tone lines keep their distance from them" \
    "$TMP/f12_photo.png" "photoreal input" \
    "$TMP/f12_vertical/3_texture_layer.png" "texture marks (5.2)" \
    "$TMP/f12_vertical.png" "with vertical tone lines" \
    "$TMP/f12_horizontal.png" "with horizontal tone lines"
fi

# --- Fig. 13: rising specular sharpness reads as rising gloss -----------------------------
args=()
for n in 10 60 300 1500 8000; do
  sed "s/@N@/$n/" "$SCENES/gloss-series.json" >"$TMP/gloss_$n.json"
  render "$TMP/gloss_$n.json" -o "$TMP/gloss_$n.svg" --png "$TMP/gloss_$n.png"
  sharp=$(stat "$TMP/gloss_$n.settings.json" specular_sharpness)
  args+=("$TMP/gloss_$n.png" "$(printf 'n = %s, sharpness %.1f' "$n" "$sharp")")
done
"$INKMAT" sheet -o "$OUT/fig13_gloss_series.png" --columns 5 --cell 360 \
  --title "Fig. 13 - rising specular sharpness (demarcation lines above p_sharp = 40)" "${args[@]}"

ls -1 "$OUT"/*.png
