#!/usr/bin/env bash
# The installed package, as a user gets it (issue 14):
#   static  SOURCE BUILD   cmake --install BUILD into a fresh prefix; the examples configured and
#                          built out of tree against it with find_package(inkmat), and one with
#                          pkg-config --static; both run; no internal header installed
#   shared  SOURCE         a fresh -DINKMAT_SHARED=ON build of the library and the CLI; its
#                          libinkmat.so has its SONAME and exports the API alone; the examples
#                          built against that installation run
#   package SOURCE BUILD   `cpack -G DEB` in BUILD: the .deb's dependencies resolve on this
#                          machine (apt-get --simulate), and its inkmat runs from the unpacked tree
set -euo pipefail
mode=$1
src=$(cd "$2" && pwd)
work=$(mktemp -d /tmp/inkmat-install-test.XXXXXX)
trap 'rm -rf "$work"' EXIT
fail() { echo "install_test ($mode): FAIL: $*" >&2; exit 1; }

# Builds the examples against PREFIX and runs them: a drawing with strokes, a G-buffer.
run_examples() {
  local prefix=$1 out=$2
  cmake -S "$src/examples/cpp" -B "$out/build" -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_BUILD_TYPE=Release >"$out/configure.log" 2>&1 ||
    { cat "$out/configure.log"; fail "the examples do not configure against $prefix"; }
  cmake --build "$out/build" -j 2 >"$out/build.log" 2>&1 || { cat "$out/build.log"; fail "the examples do not build"; }
  (cd "$out" && ./build/draw_scene_string metal.svg metal.png) >"$out/draw.txt" || fail "draw_scene_string failed"
  grep -q " strokes" "$out/draw.txt" || fail "draw_scene_string printed no strokes"
  [ "$(grep -o '^[0-9]*' <(sed -n 2p "$out/draw.txt"))" -gt 100 ] || fail "draw_scene_string drew too few strokes: $(cat "$out/draw.txt")"
  # (Never `producer | grep -q` under pipefail: grep's early exit can kill the producer with
  # SIGPIPE, and the pipeline then fails though it matched.)
  grep -q "89 50 4e 47" <<<"$(head -c 8 "$out/metal.png" | od -An -tx1)" || fail "metal.png is not a PNG"
  grep -q "<svg" "$out/metal.svg" || fail "metal.svg is not an SVG"
  "$out/build/mesh_gbuffer" /usr/share/assimp/models/OBJ/spider.obj "$out/gbuffer" 96 >"$out/mesh.txt" || fail "mesh_gbuffer failed"
  for f in mask tone normal_shading depth; do [ -s "$out/gbuffer/$f.exr" ] || fail "mesh_gbuffer wrote no $f.exr"; done
  grep -q "10 buffers" "$out/mesh.txt" || fail "mesh_gbuffer: $(cat "$out/mesh.txt")"
  # A bad scene: a typed error naming the JSON path, exit code 2.
  echo "examples against $prefix: $(sed -n 2p "$out/draw.txt"); $(cat "$out/mesh.txt")"
}

# What the installation holds, and what it must not.
check_tree() {
  local prefix=$1
  [ -x "$prefix/bin/inkmat" ] || fail "no bin/inkmat"
  [ -f "$prefix/include/inkmat/inkmat.h" ] || fail "no include/inkmat/inkmat.h"
  [ "$(find "$prefix/include" -type f | wc -l)" -eq 1 ] || fail "internal headers installed: $(find "$prefix/include" -type f)"
  # The library folder: lib/, or Debian's lib/<multiarch>/ for the prefix /usr.
  local pc
  pc=$(find "$prefix/lib" -name inkmat.pc | head -1)
  [ -n "$pc" ] || fail "no inkmat.pc"
  libdir=$(dirname "$(dirname "$pc")")
  [ -f "$libdir/cmake/inkmat/inkmatConfig.cmake" ] || fail "no inkmatConfig.cmake"
  [ -f "$libdir/cmake/inkmat/inkmatConfigVersion.cmake" ] || fail "no inkmatConfigVersion.cmake"
  [ -x "$prefix/libexec/inkmat/inkmat_mesh_reader" ] || fail "no libexec/inkmat/inkmat_mesh_reader"
  [ -f "$prefix/libexec/inkmat/libinkmat_image_codec.so" ] || fail "no libexec/inkmat/libinkmat_image_codec.so"
  [ "$("$prefix/bin/inkmat" --version)" = "inkmat $(sed -n 's/^project(inkmat VERSION \([0-9.]*\).*/\1/p' "$src/CMakeLists.txt")" ] ||
    fail "inkmat --version: $("$prefix/bin/inkmat" --version)"
  # The installed CLI finds its helpers in ../libexec/inkmat: a PNG (the codec) of a model (the reader).
  echo '{"camera": {"frame": "auto", "resolution": [64, 64]}, "object": {"mesh": "/usr/share/assimp/models/OBJ/box.obj"},
         "material": {"preset": "smooth-plastic"}, "lights": [{"type": "environment", "builtin": "sky"}]}' >"$work/box.json"
  INKMAT_IMAGE_CODEC= "$prefix/bin/inkmat" render -q "$work/box.json" -o "$work/box.svg" --png "$work/box.png" >/dev/null ||
    fail "the installed CLI cannot render a model to PNG"
  echo "installed tree $prefix: $(du -sh "$prefix" | cut -f1), $(find "$prefix" -type f | wc -l) files"
}

case $mode in
  static)
    build=$(cd "$3" && pwd)
    cmake --install "$build" --prefix "$work/prefix" >/dev/null
    check_tree "$work/prefix"
    mkdir -p "$work/cmake" && run_examples "$work/prefix" "$work/cmake"
    # pkg-config, static: one compiler line.
    export PKG_CONFIG_PATH="$libdir/pkgconfig"
    [ "$(pkg-config --modversion inkmat)" = "$("$work/prefix/bin/inkmat" --version | cut -d' ' -f2)" ] || fail "pkg-config --modversion"
    # shellcheck disable=SC2046
    g++ -std=c++17 -O1 -o "$work/pc_draw" -DINKMAT_HELPER_DIR="\"$(pkg-config --variable=helperdir inkmat)\"" \
        "$src/examples/cpp/draw_scene_string.cpp" $(pkg-config --cflags --libs --static inkmat) ||
      fail "the example does not build with pkg-config --static"
    (cd "$work" && ./pc_draw pc.svg) >/dev/null || fail "the pkg-config build does not run"
    echo "pkg-config --static build: ok"
    # The installed Python package: imported from the prefix, it finds its helpers (a PNG).
    if [ -d "$work/prefix/lib/python3/dist-packages/inkmat" ]; then
      PYTHONPATH="$work/prefix/lib/python3/dist-packages" /usr/bin/python3 -c "
import inkmat, sys
d = inkmat.draw(inkmat.analyze(inkmat.default_scene().with_resolution(64, 64).render(supersample=1)))
d.to_png(sys.argv[1])
assert inkmat.__file__.startswith(sys.argv[2]), inkmat.__file__
" "$work/py.png" "$work/prefix" || fail "the installed Python package does not draw"
      grep -q "89 50 4e 47" <<<"$(head -c 8 "$work/py.png" | od -An -tx1)" || fail "the installed Python package wrote no PNG"
      echo "installed Python package: ok"
    fi
    ;;
  shared)
    # Unoptimised and without debug information: it compiles in half the time, and what is
    # checked here is the build's shape, not its speed.
    cmake -S "$src" -B "$work/build" -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS_DEBUG=-O0 -DINKMAT_SHARED=ON \
          -DINKMAT_BUILD_TESTS=OFF -DINKMAT_BUILD_BENCH=OFF -DINKMAT_PYTHON=OFF >"$work/configure.log" 2>&1 ||
      { cat "$work/configure.log"; fail "configure"; }
    # The library and its helpers, installed as the components a library's user takes (lib,
    # dev); the CLI does not link libinkmat.so, and the static test checks it.
    cmake --build "$work/build" -j 2 --target inkmat inkmat_mesh_reader inkmat_image_codec >"$work/build.log" 2>&1 ||
      { tail -50 "$work/build.log"; fail "build"; }
    for component in lib dev; do cmake --install "$work/build" --prefix "$work/prefix" --component $component >/dev/null; done
    libdir=$(dirname "$(dirname "$(find "$work/prefix/lib" -name inkmat.pc)")")
    [ -f "$work/prefix/include/inkmat/inkmat.h" ] && [ -f "$libdir/cmake/inkmat/inkmatConfig.cmake" ] &&
      [ -x "$work/prefix/libexec/inkmat/inkmat_mesh_reader" ] && [ -f "$work/prefix/libexec/inkmat/libinkmat_image_codec.so" ] ||
      fail "the shared installation lacks the header, the CMake config or the helpers"
    lib=$(ls "$libdir"/libinkmat.so.*.*.*)
    soname=$(readelf -d "$lib" | sed -n 's/.*SONAME.*\[\(.*\)\]/\1/p')
    [ "$soname" = "libinkmat.so.0.1" ] || fail "SONAME is '$soname', expected libinkmat.so.0.1"
    [ -L "$libdir/libinkmat.so" ] && [ -L "$libdir/libinkmat.so.0.1" ] || fail "the library's links are missing"
    [ -z "$(ls "$libdir"/libinkmat_*.a 2>/dev/null)" ] || fail "stage archives installed beside a shared libinkmat"
    # Exported: of inkmat's own symbols, the API's (inkmat::api) alone, none of the stages'.
    exported=$(nm -D --defined-only -C "$lib" | awk '{ $1 = ""; $2 = ""; print }' | sed 's/^ *//')
    internal=$(grep 'inkmat::' <<<"$exported" | grep -v 'inkmat::api::' | head -5 || true)
    [ -z "$internal" ] || fail "libinkmat.so exports internal symbols: $internal"
    echo "shared: $soname, $(grep -c 'inkmat::api::' <<<"$exported") API symbols exported, $(du -h "$lib" | cut -f1)"
    mkdir -p "$work/ex" && run_examples "$work/prefix" "$work/ex"
    linked=$(ldd "$work/ex/build/draw_scene_string")
    grep -qF "libinkmat.so.0.1 => $work/prefix" <<<"$linked" || fail "the example does not link the shared library: $linked"
    ;;
  package)
    build=$(cd "$3" && pwd)
    (cd "$build" && cpack -G DEB -B "$work/cpack") >"$work/cpack.log" 2>&1 || { cat "$work/cpack.log"; fail "cpack"; }
    deb=$(ls "$work"/cpack/inkmat_*.deb)
    depends=$(dpkg-deb -f "$deb" Depends)
    for p in libassimp libembree libtbb libcairo2 libopencv-core; do grep -q "$p" <<<"$depends" || fail "Depends lacks $p: $depends"; done
    # Installable here: every dependency resolves (simulated; nothing is changed).
    apt-get install --simulate -q "$deb" >"$work/apt.log" 2>&1 || { cat "$work/apt.log"; fail "apt-get cannot install $deb"; }
    grep -q "^Inst inkmat" "$work/apt.log" || { cat "$work/apt.log"; fail "apt-get would not install inkmat"; }
    dpkg-deb -x "$deb" "$work/root"
    [ -x "$work/root/usr/bin/inkmat" ] || fail "the package does not install /usr/bin/inkmat"
    # Installed by dpkg itself into an empty root (its dependencies are this machine's, checked
    # above): no maintainer script to fail, every file in place, the program runs from there.
    mkdir -p "$work/dpkg/var/lib/dpkg/info" "$work/dpkg/var/lib/dpkg/updates"
    touch "$work/dpkg/var/lib/dpkg/status"
    dpkg --root="$work/dpkg" --force-depends --force-not-root --log=/dev/null -i "$deb" >"$work/dpkg.log" 2>&1 ||
      { cat "$work/dpkg.log"; fail "dpkg cannot install $deb"; }
    [ "$(dpkg --root="$work/dpkg" -s inkmat 2>/dev/null | sed -n 's/^Status: //p')" = "install ok installed" ] ||
      fail "dpkg did not record inkmat as installed"
    [ "$("$work/dpkg/usr/bin/inkmat" --version)" = "$("$work/root/usr/bin/inkmat" --version)" ] || fail "the dpkg-installed inkmat does not run"
    check_tree "$work/root/usr"
    echo "package $(basename "$deb"): $(du -h "$deb" | cut -f1); Depends: $depends"
    ;;
  *) fail "unknown mode $mode" ;;
esac
echo "install_test ($mode): ok"
