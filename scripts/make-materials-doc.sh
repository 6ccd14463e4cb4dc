#!/usr/bin/env bash
# Regenerates docs/MATERIALS.md and its thumbnails (docs/materials/NAME.png: photoreal | stipple
# | hatch) for every built-in material, from `inkmat materials`. Needs only the built CLI.
#   usage: scripts/make-materials-doc.sh [path/to/inkmat]
set -euo pipefail
cd "$(dirname "$0")/.."
INKMAT=${1:-build/inkmat}
OUT=docs/materials
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
mkdir -p "$OUT"
DOC="$TMP/MATERIALS.md"
cat >"$DOC" <<'HEAD'
# Built-in materials

Every material below is built in (`material/presets.cpp`, a JSON table): `"preset": NAME` in a
scene's `material` uses it, and any single field may be overridden beside it (a merge patch,
docs/SCENE.md) — for example `{"preset": "oak", "normal_map": {"size": 1024}}`. `inkmat
materials` lists them; `inkmat materials show NAME --out DIR` writes one's maps and parameters.

Where a MERL material fits, the Lafortune parameters are the published one-lobe fits of Ngan,
Durand & Matusik 2005, "Experimental Analysis of BRDF Models" (EGSR), named by their MERL
material; the others were chosen by hand to match the look described, as each row says. All
maps are procedural and tileable, generated when the scene is loaded.

Each row: the photoreal render, the stipple drawing and the hatch drawing of the material on the
default scene's sphere under the built-in sky (256², `scripts/make-materials-doc.sh`).

| material | class | BRDF | description |
|---|---|---|---|
HEAD
"$INKMAT" materials --tsv | tail -n +2 | while IFS=$'\t' read -r name class brdf _normal _diffuse desc; do
  echo "| \`$name\` | $class | $brdf | $desc |" >>"$DOC"
done
echo "" >>"$DOC"
"$INKMAT" materials --tsv | tail -n +2 | while IFS=$'\t' read -r name _; do
  "$INKMAT" default-scene | sed "s/\"preset\": \"glossy-bumps\"/\"preset\": \"$name\"/; s/\[512, 512\]/[256, 256]/" >"$TMP/$name.json"
  "$INKMAT" photoreal -q "$TMP/$name.json" -o "$TMP/${name}_photo.png"
  "$INKMAT" render -q "$TMP/$name.json" -o "$TMP/${name}_s.svg" --png "$TMP/${name}_s.png" >/dev/null
  "$INKMAT" render -q "$TMP/$name.json" -o "$TMP/${name}_h.svg" --png "$TMP/${name}_h.png" --style hatch >/dev/null
  "$INKMAT" sheet -o "$OUT/$name.png" --columns 3 --cell 200 \
    "$TMP/${name}_photo.png" "photoreal" "$TMP/${name}_s.png" "stipples" "$TMP/${name}_h.png" "hatching"
  echo "### \`$name\`" >>"$DOC"
  echo "" >>"$DOC"
  echo "![$name: photoreal, stipples, hatching](materials/$name.png)" >>"$DOC"
  echo "" >>"$DOC"
done
mv "$DOC" docs/MATERIALS.md
echo "docs/MATERIALS.md and $(ls "$OUT" | wc -l) thumbnails in $OUT/"
