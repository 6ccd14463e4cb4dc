#!/usr/bin/env bash
# Regenerates docs/figures/: the paper's Figs. 10, 12 and 13, hatching on meshes, real models and the highlights, made by inkmat
# from the scenes in scripts/figures/. Needs only the built CLI (make build); runs in about two minutes.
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

# --- Fig. 12: texture marks stay dominant over the tone lines; the paper's aligned layout
# (vertical, horizontal) beside the flow layout (lines along the grain, crossing families) ---
if [ -f "$SCENES/wood.json" ]; then
  "$INKMAT" photoreal -q "$SCENES/wood.json" -o "$TMP/f12_photo.png"
  for dir in vertical horizontal; do
    echo "{\"style\": {\"marks\": \"hatch\", \"hatch\": {\"layout\": \"aligned\", \"direction\": \"$dir\"}}}" >"$TMP/$dir.json"
    render "$SCENES/wood.json" -o "$TMP/f12_$dir.svg" --png "$TMP/f12_$dir.png" --settings "$TMP/$dir.json" \
      --debug-dir "$TMP/f12_$dir"
  done
  echo '{"style": {"marks": "hatch", "hatch": {"layout": "flow"}}}' >"$TMP/flow.json"
  render "$SCENES/wood.json" -o "$TMP/f12_flow.svg" --png "$TMP/f12_flow.png" --settings "$TMP/flow.json"
  "$INKMAT" sheet -o "$OUT/fig12_texture_dominance.png" --columns 5 --cell 400 \
    --title "Fig. 12 - texture marks stay dominant: tone lines keep their distance from them (aligned, as the paper; flow, the default)" \
    "$TMP/f12_photo.png" "photoreal input" \
    "$TMP/f12_vertical/3_texture_layer.png" "texture marks (5.2)" \
    "$TMP/f12_vertical.png" "aligned: vertical tone lines" \
    "$TMP/f12_horizontal.png" "aligned: horizontal tone lines" \
    "$TMP/f12_flow.png" "flow: along the grain, cross-hatched"
fi

# --- Hatching on shapes: flow lines follow the form on the built-in meshes (and on a real
# OBJ model from Debian's assimp-testmodels when it is installed) -------------------------
shape() {  # shape NAME OBJECT MATERIAL [CAMERA]
  local camera=${4:-'{"projection": "orthographic", "extent": 2.6, "resolution": [640, 640]}'}
  cat >"$TMP/shape_$1.json" <<JSON
{"camera": $camera,
 "object": $2, "material": $3,
 "lights": [{"type": "environment", "builtin": "studio"}],
 "style": {"marks": "hatch"}, "seed": 2}
JSON
  "$INKMAT" photoreal -q "$TMP/shape_$1.json" -o "$TMP/shape_$1_photo.png"
  render "$TMP/shape_$1.json" -o "$TMP/shape_$1.svg" --png "$TMP/shape_$1.png"
}
shape torus '{"mesh": {"builtin": "torus"}}' '{"preset": "smooth-plastic"}'
shape vase '{"mesh": {"builtin": "vase"}}' '{"preset": "lambert-white"}'
shape knot '{"mesh": {"builtin": "knot"}}' '{"preset": "oak"}'
shapes=("$TMP/shape_torus_photo.png" "torus, smooth plastic" "$TMP/shape_torus.png" "flow hatching"
        "$TMP/shape_vase_photo.png" "vase, matte white" "$TMP/shape_vase.png" "flow hatching"
        "$TMP/shape_knot_photo.png" "knot, oak" "$TMP/shape_knot.png" "flow hatching (along the grain)")
OBJ=/usr/share/assimp/models/OBJ/WusonOBJ.obj
if [ -f "$OBJ" ]; then
  shape obj "{\"mesh\": \"$OBJ\"}" '{"preset": "lambert-white"}' \
    '{"projection": "orthographic", "extent": 3.5, "eye": [4, 1.6, 2.5], "target": [0, 0.7, 0], "resolution": [640, 640]}'
  shapes+=("$TMP/shape_obj_photo.png" "WusonOBJ.obj (assimp-testmodels)" "$TMP/shape_obj.png" "flow hatching")
fi
"$INKMAT" sheet -o "$OUT/hatching_on_meshes.png" --columns 4 --cell 360 \
  --title "Flow hatching on meshes: lines follow the form, crossing families in the shadows" "${shapes[@]}"
# --- Real models of several materials (issue 13): each part drawn with its own parameters,
# from Debian's assimp-testmodels when it is installed ---------------------------------------
MODELS=/usr/share/assimp/models
if [ -f "$MODELS/glTF/CesiumMilkTruck/CesiumMilkTruck.gltf" ] && [ -f "$MODELS/glTF2/2CylinderEngine-glTF-Binary/2CylinderEngine.glb" ]; then
  model() {  # model NAME FILE EYE LIGHT
    cat >"$TMP/model_$1.json" <<JSON
{"camera": {"frame": {"margin": 0.02}, "eye": $3, "resolution": [768, 768]},
 "object": {"mesh": "$2"}, "lights": [$4]}
JSON
    "$INKMAT" photoreal -q "$TMP/model_$1.json" -o "$TMP/model_$1_photo.png"
    render "$TMP/model_$1.json" -o "$TMP/model_$1.svg" --png "$TMP/model_$1_stipple.png"
    render "$TMP/model_$1.json" --style hatch -o "$TMP/model_$1_hatch.svg" --png "$TMP/model_$1_hatch.png"
  }
  model truck "$MODELS/glTF/CesiumMilkTruck/CesiumMilkTruck.gltf" "[2, 1, 2.5]" '{"type": "environment", "builtin": "sky"}'
  model engine "$MODELS/glTF2/2CylinderEngine-glTF-Binary/2CylinderEngine.glb" "[1, 0.6, 1.5]" \
    '{"type": "environment", "builtin": "studio"}'
  "$INKMAT" sheet -o "$OUT/real_models.png" --columns 3 --cell 520 \
    --title "Real models, each material its own part: the file's materials mapped to the paper's inputs, parts drawn with their own tone, gloss and texture, a line between them" \
    "$TMP/model_truck_photo.png" "CesiumMilkTruck.gltf: 4 materials (body, glass, trim, wheels)" \
    "$TMP/model_truck_stipple.png" "stipples" \
    "$TMP/model_truck_hatch.png" "flow hatching" \
    "$TMP/model_engine_photo.png" "2CylinderEngine.glb: 34 materials" \
    "$TMP/model_engine_stipple.png" "stipples" \
    "$TMP/model_engine_hatch.png" "flow hatching"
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

# --- Highlights: every highlight of the photoreal image drawn (issue 17) -------------------
# Each picture: photoreal | drawing | match (photoreal highlights red, drawn highlight green,
# both yellow). About a minute: `inkmat eval --highlights` renders the whole series.
"$INKMAT" eval --highlights --figures "$TMP/hl" >/dev/null
"$INKMAT" sheet -o "$OUT/highlights.png" --columns 2 --cell 900 \
  --title "Highlights by local contrast: sun and window reflections drawn at their size (red: photoreal only, green: drawn only, yellow: both)" \
  "$TMP/hl/0_n3000_rs0.1.png" "n = 3000, rho_s 0.1, stipples: the sun demarcated, three windows cleared" \
  "$TMP/hl/1_n1000_rs0.1.png" "n = 1000, rho_s 0.1, flow hatching" \
  "$TMP/hl/0_n300_rs0.03.png" "n = 300, rho_s 0.03, stipples: a faint highlight, small and clean" \
  "$TMP/hl/0_n300_rs0.25.png" "n = 300, rho_s 0.25, stipples: a strong one, large and bold" \
  "$TMP/hl/smooth-plastic_0.png" "smooth-plastic under the sky: the sun's faint spot kept clear and ringed" \
  "$TMP/hl/polished-metal_1.png" "polished-metal, hatching: the sky's reflection is tone, the sun and horizon paper"

ls -1 "$OUT"/*.png
