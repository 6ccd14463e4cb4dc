#!/usr/bin/env bash
# The gallery opened in headless Chromium (Debian's `chromium`, installed by
# scripts/install-deps.sh): every page must load every one of its images. Each page marks, on
# its load event, how many images loaded and how many did not (gallery/gallery_pages.h); this
# reads those marks in one Chromium run (a harness page), compares them with the <img> tags in the file,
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

# One Chromium run checks every page: a harness page opens each in an iframe, in turn, and
# reads the marks the page's own load handler left on its <body> (the iframe's load event
# fires after the page's). --allow-file-access-from-files makes the file:// pages readable
# from the harness. Prints "PAGE LOADED BROKEN" per page ("PAGE - -" where the marks are missing).
check_pages() {
  local harness="$DIR/gallery/harness.html" list=""
  for page in "$DIR"/gallery/*.html; do
    [ "$page" = "$harness" ] && continue
    list="$list\"$(basename "$page")\","
  done
  cat >"$harness" <<HTML
<!doctype html><html><body><script>
const pages = [${list}];
const report = [];
function next(i) {
  if (i >= pages.length) { document.body.setAttribute("data-report", report.join(" ")); return; }
  const frame = document.createElement("iframe");
  frame.onload = () => {
    let marks = "- -";
    try {
      const b = frame.contentDocument.body;
      if (b.hasAttribute("data-images-loaded"))
        marks = b.getAttribute("data-images-loaded") + " " + b.getAttribute("data-images-broken");
    } catch (e) {}
    report.push(pages[i] + " " + marks);
    frame.remove();
    next(i + 1);
  };
  frame.src = pages[i];
  document.body.appendChild(frame);
}
next(0);
</script></body></html>
HTML
  "$CHROMIUM" --headless --no-sandbox --disable-gpu --no-first-run --allow-file-access-from-files \
    --user-data-dir="$DIR/profile" --virtual-time-budget=60000 --dump-dom "file://$harness" 2>/dev/null |
    sed -n 's/.*data-report="\([^"]*\)".*/\1/p' | head -1 | xargs -n 3 echo
  rm -f "$harness"
}

failures=0
pages=0
declare -A loaded_of broken_of
while read -r name loaded broken; do
  loaded_of[$name]=$loaded
  broken_of[$name]=$broken
done < <(check_pages)
for page in "$DIR"/gallery/*.html; do
  pages=$((pages + 1))
  name=$(basename "$page")
  expected=$(grep -o '<img ' "$page" | wc -l)
  loaded=${loaded_of[$name]:--}
  broken=${broken_of[$name]:--}
  if [ "$loaded" = "-" ]; then
    echo "FAIL: $name: the page's image check did not run"
    failures=$((failures + 1))
  elif [ "$expected" -eq 0 ] || [ "$loaded" -ne "$expected" ] || [ "$broken" -ne 0 ]; then
    echo "FAIL: $name: $loaded of $expected images loaded, $broken broken"
    failures=$((failures + 1))
  else
    echo "ok: $name: all $loaded images loaded"
  fi
done

# The check must catch a missing picture.
rm "$DIR/gallery/renders/oak/hatch.png"
broken=$(check_pages | sed -n 's/^index.html [0-9-]* \([0-9-]*\)$/\1/p')
if [ "${broken:-0}" != 1 ]; then
  echo "FAIL: with renders/oak/hatch.png removed, index.html reported ${broken:-no} broken images, expected 1"
  failures=$((failures + 1))
else
  echo "ok: a removed picture is reported as broken"
fi

echo "$pages pages checked, $failures failures"
[ "$failures" -eq 0 ] && [ "$pages" -ge 6 ]
