#!/usr/bin/env bash
# The gallery opened in headless Chromium (Debian's `chromium`, installed by
# scripts/install-deps.sh): every page must load every one of its images. Each page marks, on
# its load event, how many images loaded and how many did not (gallery/gallery_pages.h); this
# reads those marks from the DOM Chromium dumps, compares them with the <img> tags in the file,
# and then removes one picture to check that the check itself catches a missing image.
#   usage: gallery_browser_test.sh path/to/inkmat
set -euo pipefail
INKMAT=$1
CHROMIUM=$(command -v chromium || command -v chromium-browser || true)
if [ -z "$CHROMIUM" ]; then
  echo "FAIL: chromium is not installed (scripts/install-deps.sh installs Debian's chromium)"
  exit 1
fi
DIR=$(mktemp -d)
trap 'rm -rf "$DIR"' EXIT
# Under the sanitizers a render is ~10x slower: three materials (one per look) and the figures.
MATERIALS=()
if [ -n "${INKMAT_SANITIZED:-}" ]; then MATERIALS=(--materials polished-metal,oak,burlap); fi
"$INKMAT" gallery -q --out "$DIR/gallery" --resolution 48 "${MATERIALS[@]}" >/dev/null

# Prints "LOADED BROKEN" for a page, as the page's own script counted them.
count_images() {
  "$CHROMIUM" --headless --no-sandbox --disable-gpu --no-first-run --user-data-dir="$DIR/profile" \
    --virtual-time-budget=3000 --dump-dom "file://$1" 2>/dev/null |
    sed -n 's/.*<body data-images-loaded="\([0-9]*\)" data-images-broken="\([0-9]*\)".*/\1 \2/p' | head -1
}

failures=0
pages=0
for page in "$DIR"/gallery/*.html; do
  pages=$((pages + 1))
  expected=$(grep -o '<img ' "$page" | wc -l)
  read -r loaded broken <<<"$(count_images "$page")" || true
  if [ -z "${loaded:-}" ]; then
    echo "FAIL: $(basename "$page"): the page's image check did not run"
    failures=$((failures + 1))
  elif [ "$expected" -eq 0 ] || [ "$loaded" -ne "$expected" ] || [ "$broken" -ne 0 ]; then
    echo "FAIL: $(basename "$page"): $loaded of $expected images loaded, $broken broken"
    failures=$((failures + 1))
  else
    echo "ok: $(basename "$page"): all $loaded images loaded"
  fi
  loaded=""
done

# The check must catch a missing picture.
rm "$DIR/gallery/renders/oak/hatch.png"
read -r loaded broken <<<"$(count_images "$DIR/gallery/index.html")" || true
if [ "${broken:-0}" -ne 1 ]; then
  echo "FAIL: with renders/oak/hatch.png removed, index.html reported ${broken:-no} broken images, expected 1"
  failures=$((failures + 1))
else
  echo "ok: a removed picture is reported as broken"
fi

echo "$pages pages checked, $failures failures"
[ "$failures" -eq 0 ] && [ "$pages" -ge 6 ]
