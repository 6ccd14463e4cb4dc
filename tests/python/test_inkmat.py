"""Tests of the Python module `inkmat` (python/inkmat_module.cpp), against the CLI.

The maps and the abstraction must equal the CLI's, bit for bit, for the same scene: the
CLI's EXR files are read with OpenImageIO's own Python module, independent of inkmat's reader.

Run with pytest (tests/python/run_tests.sh BUILD_DIR does), or as a plain script:
    PYTHONPATH=BUILD/python INKMAT_CLI=BUILD/inkmat /usr/bin/python3 tests/python/test_inkmat.py
INKMAT_CLI defaults to the CLI of the build tree the module was imported from.
"""
import atexit
import gc
import json
import os
import shutil
import subprocess
import sys
import tempfile
import threading
import time
import traceback

import numpy as np

import inkmat

RES = 128  # the view of the CLI comparisons (the default scene is 512²: too slow for a test)
SMALL = 96  # the view of the other tests

_tmp_root = tempfile.mkdtemp(prefix="inkmat_pytest_")
atexit.register(shutil.rmtree, _tmp_root, ignore_errors=True)
_cache = {}


def _tmp(name):
    path = os.path.join(_tmp_root, name)
    os.makedirs(path, exist_ok=True)
    return path


def _cli():
    cli = os.environ.get("INKMAT_CLI")
    if not cli:  # BUILD/python/inkmat/__init__.py -> BUILD/inkmat
        cli = os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(inkmat.__file__)))), "inkmat")
    assert os.access(cli, os.X_OK), f"no inkmat CLI at {cli} (set INKMAT_CLI)"
    return cli


def _run_cli(*args):
    done = subprocess.run([_cli(), *args], capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, f"inkmat {' '.join(args)} failed ({done.returncode}): {done.stderr}"
    return done.stdout


def _read_exr(path):
    import OpenImageIO as oiio

    inp = oiio.ImageInput.open(path)
    assert inp is not None, f"OpenImageIO cannot open {path}: {oiio.geterror()}"
    try:
        pixels = inp.read_image("float")
    finally:
        inp.close()
    assert pixels is not None, f"OpenImageIO cannot read {path}"
    return pixels  # (height, width, channels) float32


def _assert_bit_equal(ours, path, what):
    theirs = _read_exr(path)
    if ours.ndim == 2:
        theirs = theirs.squeeze(-1)
    assert ours.dtype == np.float32 and theirs.dtype == np.float32, (what, ours.dtype, theirs.dtype)
    assert ours.shape == theirs.shape, (what, ours.shape, theirs.shape)
    # Bit for bit: the float comparison, and the bits themselves (NaN and -0 too).
    assert np.array_equal(ours, theirs, equal_nan=True), f"{what}: values differ from {path}"
    assert np.array_equal(np.ascontiguousarray(ours).view(np.uint32), np.ascontiguousarray(theirs).view(np.uint32)), (
        f"{what}: bits differ from {path}"
    )


def _scene_file():
    """The built-in default scene at RES², as a file (`inkmat default-scene`, resolution changed)."""
    if "scene_file" not in _cache:
        scene = json.loads(_run_cli("default-scene"))
        scene["camera"]["resolution"] = [RES, RES]
        path = os.path.join(_tmp("scene"), "default_%d.json" % RES)
        with open(path, "w") as f:
            json.dump(scene, f)
        _cache["scene_file"] = path
    return _cache["scene_file"]


def _cli_scene_args(command):
    """The CLI's arguments for the default scene at RES²: --default --resolution where the
    command has that flag, else the scene file."""
    if "--resolution" in _run_cli(command, "--help"):
        return ["--default", "--resolution", "%dx%d" % (RES, RES)], True
    return [_scene_file()], False


def _cli_gbuffer():
    if "cli_gbuffer" not in _cache:
        out = _tmp("cli_gbuffer")
        args, default = _cli_scene_args("gbuffer")
        _run_cli("gbuffer", "-q", *args, "--out", out)
        _cache["cli_gbuffer"] = (out, default)
    return _cache["cli_gbuffer"]


def _cli_analyze():
    if "cli_analyze" not in _cache:
        out = _tmp("cli_analyze")
        args, default = _cli_scene_args("analyze")
        _run_cli("analyze", "-q", "--no-figures", *args, "--out", out)
        _cache["cli_analyze"] = (out, default)
    return _cache["cli_analyze"]


def _gbuffer():
    """The default scene at RES², rendered by the module."""
    if "gbuffer" not in _cache:
        _cache["gbuffer"] = inkmat.default_scene().with_resolution(RES, RES).render()
    return _cache["gbuffer"]


def _abstraction():
    if "abstraction" not in _cache:
        _cache["abstraction"] = inkmat.analyze(_gbuffer())
    return _cache["abstraction"]


def _small_abstraction():
    if "small" not in _cache:
        _cache["small"] = inkmat.analyze(inkmat.default_scene().with_resolution(SMALL, SMALL).render())
    return _cache["small"]


BAD_SCENE = {
    "camera": {"resolution": [0, 5]},
    "object": {"sphere": {}},
    "material": {"preset": "glossy-bumps"},
    "lights": [{"type": "environment", "builtin": "sky"}],
}


# --- the module ---------------------------------------------------------------------------------


def test_version_and_materials():
    assert inkmat.__version__ == inkmat.version()
    assert inkmat.version().count(".") == 2
    cli_version = subprocess.run([_cli(), "--version"], capture_output=True, text=True).stdout
    assert inkmat.version() in cli_version, (inkmat.version(), cli_version)
    names = inkmat.material_names()
    listed = [line.split()[0] for line in _run_cli("materials").splitlines()[1:] if line.strip()]
    assert names == listed, (names, listed)
    assert "glossy-bumps" in names


def test_docstrings_everywhere():
    assert inkmat.__doc__ and inkmat._inkmat.__doc__
    missing = []
    for name in inkmat.__all__:
        obj = getattr(inkmat, name)
        if isinstance(obj, str):
            continue
        if not (obj.__doc__ or "").strip():
            missing.append(name)
        if isinstance(obj, type) and obj.__module__.startswith("inkmat") and not issubclass(obj, Exception):
            for attr, member in vars(obj).items():
                if attr in ("__init__", "__doc__", "__module__", "__dict__") or attr.startswith("_pybind11"):
                    continue  # Python's own, and pybind11's
                doc = member.__doc__ if not isinstance(member, staticmethod) else member.__func__.__doc__
                # a pybind11 signature line alone is no docstring
                lines = [ln for ln in (doc or "").splitlines() if ln.strip() and not ln.startswith(attr + "(")]
                if not lines:
                    missing.append(f"{name}.{attr}")
    assert not missing, f"without docstrings: {missing}"


def test_scene_basics():
    scene = inkmat.default_scene()
    assert (scene.width, scene.height) == (512, 512)
    small = scene.with_resolution(128, 96)
    assert (small.width, small.height) == (128, 96)
    assert (scene.width, scene.height) == (512, 512)  # a value: unchanged
    assert scene.part_count == 1 and isinstance(scene.part_name(0), str)
    assert isinstance(scene.style, dict)
    styled = dict(BAD_SCENE, camera={"resolution": [64, 48]}, style={"marks": "hatch"})
    s = inkmat.Scene.from_dict(styled)
    assert (s.width, s.height) == (64, 48)
    assert s.style == {"marks": "hatch"}
    try:
        scene.part_name(1)
        raise AssertionError("part_name(1) of a one-part scene did not raise")
    except inkmat.InputError:
        pass
    try:
        scene.with_resolution(0, 5)
        raise AssertionError("with_resolution(0, 5) did not raise")
    except inkmat.InputError as e:
        assert e.json_path == "camera.resolution", e.json_path
    assert "512x512" in repr(scene)


# --- bit equality with the CLI ------------------------------------------------------------------


def test_gbuffer_matches_cli_bit_for_bit():
    out, _ = _cli_gbuffer()
    g = _gbuffer()
    assert (g.width, g.height) == (RES, RES)
    cli_maps = sorted(f[:-4] for f in os.listdir(out) if f.endswith(".exr"))
    assert sorted(g.names) == cli_maps, (g.names, cli_maps)
    for name in g.names:
        _assert_bit_equal(g[name], os.path.join(out, name + ".exr"), "gbuffer " + name)
    # and the comparison can tell one bit
    bumped = g["tone"].copy()
    bumped[RES // 2, RES // 2] = np.nextafter(bumped[RES // 2, RES // 2], np.float32(np.inf))
    try:
        _assert_bit_equal(bumped, os.path.join(out, "tone.exr"), "bumped tone")
        raise RuntimeError("the bit comparison missed a one-ulp change")
    except AssertionError:
        pass
    # the scene file itself, through Scene.from_file
    gf = inkmat.Scene.from_file(_scene_file()).render()
    for name in g.names:
        assert np.array_equal(gf[name].view(np.uint32), g[name].view(np.uint32)), name


def test_gbuffer_write_matches_cli():
    out, _ = _cli_gbuffer()
    mine = _tmp("py_gbuffer")
    _gbuffer().write(mine)
    for name in _gbuffer().names:
        for ext in (".exr", ".png"):
            with open(os.path.join(mine, name + ext), "rb") as a, open(os.path.join(out, name + ext), "rb") as b:
                assert a.read() == b.read(), f"{name}{ext} differs from the CLI's"
    assert _gbuffer().exposure > 0
    assert _gbuffer().scene.width == RES


def test_analyze_matches_cli_bit_for_bit():
    out, default = _cli_analyze()
    a = _abstraction()
    with open(os.path.join(out, "abstraction.json")) as f:
        cli = json.load(f)
    # every map, bit for bit
    assert set(a.names) == set(cli["images"]), (a.names, cli["images"])
    for name in a.names:
        _assert_bit_equal(a[name], os.path.join(out, cli["images"][name]), "abstraction " + name)
    # the scalars, exactly
    assert a.specular_sharpness == cli["specular_sharpness"]
    assert a.specular_contrast == cli["specular_contrast"]
    assert a.exposure == cli["exposure"]
    assert a.roughness_px == cli["roughness_px"]
    assert a.dominant_orientations_rad == cli["dominant_orientations_rad"]
    assert a.part_count == 1
    lines = a.feature_lines
    assert len(lines) == len(cli["feature_lines"]) > 0
    for ours, theirs in zip(lines, cli["feature_lines"]):
        assert ours.dtype == np.float64 and ours.ndim == 2 and ours.shape[1] == 2
        assert np.array_equal(ours, np.array(theirs["points"], dtype=np.float64))
    # the whole document; the scene's name aside where the CLI read the file
    mine = a.to_dict()
    assert json.loads(a.to_json()) == mine
    if not default:
        assert mine["inputs"].pop("scene_file") != cli["inputs"].pop("scene_file")
        whole = inkmat.analyze(inkmat.Scene.from_file(_scene_file()).render()).to_dict()
        with open(os.path.join(out, "abstraction.json")) as f:
            assert whole == json.load(f)
    assert mine == cli


def test_abstraction_attributes_from_json():
    a = _abstraction()
    d = a.to_dict()
    assert {"gloss", "texture", "inputs", "parameters"} <= set(d)
    for key, value in d.items():
        assert hasattr(a, key), key
        got = getattr(a, key)
        if key == "feature_lines":  # the property: arrays
            assert len(got) == len(value)
        elif key == "roughness_px" and value is None:
            assert got is None
        else:
            assert got == value, key
        assert key in dir(a)
    assert isinstance(a.gloss, dict) and a.gloss == d["gloss"]
    a.gloss["band_limit"] = -1  # a fresh copy each time
    assert a.gloss["band_limit"] == d["gloss"]["band_limit"]
    for missing in ("no_such_parameter", "__array_interface__", "_private"):
        assert not hasattr(a, missing), missing
    try:
        a.no_such_parameter
        raise AssertionError("an unknown attribute did not raise")
    except AttributeError as e:
        assert "no_such_parameter" in str(e)


def test_abstraction_save_and_load():
    a = _abstraction()
    folder = _tmp("saved_abstraction")
    a.save(folder)
    for path in (folder, os.path.join(folder, "abstraction.json")):
        b = inkmat.Abstraction.load(path)
        assert b.names == a.names
        for name in a.names:
            assert np.array_equal(a.map(name).view(np.uint32), b.map(name).view(np.uint32)), name
        assert b.specular_sharpness == a.specular_sharpness
        assert b.to_dict() == a.to_dict()
    try:
        inkmat.Abstraction.load(os.path.join(folder, "missing"))
        raise AssertionError("loading a missing folder did not raise")
    except inkmat.InputError as e:
        assert "missing" in str(e)


TWO_PART_OBJ = """mtllib two.mtl
v -1 -1 0
v 0 -1 0.3
v 0 1 0.3
v -1 1 0
v 1 -1 0
v 1 1 0
usemtl matte_left
f 1 2 3
f 1 3 4
usemtl glossy_right
f 2 5 6
f 2 6 3
"""
TWO_PART_MTL = """newmtl matte_left
Kd 0.6 0.3 0.2
Ks 0 0 0
newmtl glossy_right
Kd 0.1 0.1 0.2
Ks 0.3 0.3 0.3
Ns 80
"""


def test_a_model_of_two_parts():
    folder = _tmp("two_parts")
    for name, text in (("two.obj", TWO_PART_OBJ), ("two.mtl", TWO_PART_MTL)):
        with open(os.path.join(folder, name), "w") as f:
            f.write(text)
    scene_dict = {"camera": {"resolution": [64, 64], "frame": "auto"}, "object": {"mesh": "two.obj"},
                  "lights": [{"type": "environment", "builtin": "studio"}]}
    path = os.path.join(folder, "scene.json")
    with open(path, "w") as f:
        json.dump(scene_dict, f)
    scene = inkmat.Scene.from_file(path)
    assert scene.part_count == 2 and [scene.part_name(k) for k in range(2)] == ["matte_left", "glossy_right"]
    # base_dir resolves the model for a scene given as text
    assert inkmat.Scene.from_dict(scene_dict, base_dir=folder).part_count == 2
    _raises(inkmat.InputError, inkmat.Scene.from_dict, scene_dict)  # two.obj is not in the current folder
    g = scene.render()
    ids = np.unique(g["material_id"][g["mask"] > 0])
    assert len(ids) == 2, ids
    a = inkmat.analyze(g)
    assert a.part_count == 2 and "material_id" in a.names
    assert len(a.further_materials) == 1  # part 1's parameters: a key of to_json() as an attribute
    # the CLI agrees, bit for bit
    out = _tmp("two_parts_cli")
    _run_cli("analyze", "-q", "--no-figures", path, "--out", out)
    with open(os.path.join(out, "abstraction.json")) as f:
        cli = json.load(f)
    assert a.to_dict() == cli
    # an untextured material has no intensity image: an empty array here, no file there
    assert a["intensity"].shape == (0, 0)
    assert set(n for n in a.names if a[n].size) == set(cli["images"]), (a.names, cli["images"])
    for name in cli["images"]:
        _assert_bit_equal(a[name], os.path.join(out, cli["images"][name]), "two parts " + name)


# --- zero copy ----------------------------------------------------------------------------------


def _address(a):
    return a.__array_interface__["data"][0]


def test_maps_are_zero_copy_views():
    g = inkmat.default_scene().with_resolution(SMALL, 80).render()
    h, w = 80, SMALL
    tone1, tone2 = g["tone"], g.map("tone")
    assert tone1 is not tone2
    assert tone1.base is not None and not tone1.flags.owndata
    assert np.shares_memory(tone1, tone2) and _address(tone1) == _address(tone2)
    assert _address(g.maps["tone"]) == _address(tone1)
    assert tone1.shape == (h, w) and tone1.dtype == np.float32 and tone1.strides == (w * 4, 4)
    normal = g["normal_shading"]
    assert normal.shape == (h, w, 3) and normal.strides == (w * 4, 4, h * w * 4)
    # planar: channel c is the c-th plane of h*w floats
    for c in range(3):
        assert _address(normal[:, :, c]) == _address(normal) + c * h * w * 4
        assert normal[:, :, c].flags.c_contiguous
    assert g["uv"].shape == (h, w, 2) and g["photoreal"].shape == (h, w, 3)
    # read-only
    assert not tone1.flags.writeable and not normal.flags.writeable
    try:
        tone1[0, 0] = 1.0
        raise AssertionError("a map was writeable")
    except ValueError:
        pass
    # the array keeps the pixels alive on its own
    copy = tone1.copy()
    del g, tone2, normal
    gc.collect()
    _ = [np.ones(w * h, np.float32) for _ in range(8)]  # reuse freed memory, if it had been freed
    assert np.array_equal(tone1, copy)
    # the abstraction's maps too
    a = _small_abstraction()
    assert np.shares_memory(a["tone"], a.map("tone")) and not a["tone"].flags.writeable
    assert a["normal"].shape == (SMALL, SMALL, 3) and a["normal"].strides == (SMALL * 4, 4, SMALL * SMALL * 4)
    assert set(a.maps) == set(a.names) and "tone" in a and "nope" not in a


# --- drawings -----------------------------------------------------------------------------------


def test_default_drawing_has_dots_and_layers():
    d = inkmat.draw(_small_abstraction())
    assert (d.width, d.height) == (SMALL, SMALL) and d.pen_width_px > 0
    assert d.style["marks"] == "stipple"
    dots = d.dots
    assert dots.dtype == np.float64 and dots.ndim == 2 and dots.shape[1] == 2 and len(dots) > 100
    assert np.all((dots >= 0) & (dots <= SMALL))
    ids = [layer.id for layer in d.layers]
    assert ids == ["contour", "texture", "tone", "highlight"], ids
    assert sum(len(layer.dots) for layer in d.layers) == len(dots)
    assert np.array_equal(np.concatenate([layer.dots for layer in d.layers]), dots)
    strokes = d.strokes
    assert len(strokes) == sum(len(layer.strokes) for layer in d.layers)
    for s in strokes:
        assert s.dtype == np.float64 and s.ndim == 2 and s.shape[1] == 2 and not s.flags.writeable
    assert isinstance(d.stats, dict) and "stats" in d.stats
    assert d.svg.lstrip().startswith("<")


def test_hatch_style_gives_strokes():
    a = _small_abstraction()
    d = inkmat.draw(a, style={"marks": "hatch"})
    tone = [layer for layer in d.layers if layer.id == "tone"][0]
    assert len(tone.strokes) > 20 and len(tone.dots) == 0
    assert d.style["marks"] == "hatch"
    assert len(d.strokes) > len(inkmat.draw(a).strokes)
    assert inkmat.draw(a, style='{"marks": "hatch"}').svg == d.svg  # JSON text works too


def test_seed_determines_the_drawing():
    a = _small_abstraction()
    first, again = inkmat.draw(a, seed=3), inkmat.draw(a, seed=3)
    assert first.svg == again.svg
    assert inkmat.draw(a, seed=4).svg != first.svg
    assert inkmat.draw(a).svg == inkmat.draw(a, seed=1).svg  # the default scene's seed


def test_python_pipeline_matches_cli_render():
    out = _tmp("cli_render")
    svg = os.path.join(out, "r.svg")
    _run_cli("render", "-q", "--default", "--resolution", str(RES), "-o", svg)
    with open(svg) as f:
        assert inkmat.draw(_abstraction()).svg == f.read()


def test_files_are_written():
    d = inkmat.draw(_small_abstraction())
    out = _tmp("drawing")
    d.to_png(os.path.join(out, "d.png"))
    d.to_png(os.path.join(out, "d300.png"), dpi=300)
    d.to_svg(os.path.join(out, "d.svg"))
    d.to_pdf(os.path.join(out, "d.pdf"))
    for png in ("d.png", "d300.png"):
        with open(os.path.join(out, png), "rb") as f:
            head = f.read(24)
        assert head[:8] == b"\x89PNG\r\n\x1a\n", head
        assert head[12:16] == b"IHDR"
    with open(os.path.join(out, "d.png"), "rb") as f:
        head = f.read(24)
    assert int.from_bytes(head[16:20], "big") == SMALL and int.from_bytes(head[20:24], "big") == SMALL
    with open(os.path.join(out, "d.svg")) as f:
        assert f.read() == d.svg
    with open(os.path.join(out, "d.pdf"), "rb") as f:
        assert f.read(5) == b"%PDF-"
    try:
        d.to_png(os.path.join(out, "no_such_folder", "d.png"))
        raise AssertionError("writing into a missing folder did not raise")
    except inkmat.Error:
        pass


# --- errors -------------------------------------------------------------------------------------


def _raises(cls, f, *args, **kwargs):
    try:
        f(*args, **kwargs)
    except cls as e:
        return e
    raise AssertionError(f"{f.__name__} did not raise {cls.__name__}")


def test_errors_carry_the_json_path():
    assert issubclass(inkmat.InputError, inkmat.Error) and issubclass(inkmat.BudgetError, inkmat.Error)
    assert issubclass(inkmat.Error, ValueError) and not issubclass(inkmat.BudgetError, inkmat.InputError)
    e = _raises(inkmat.InputError, inkmat.Scene.from_dict, BAD_SCENE)
    assert e.json_path == "camera.resolution[0]", e.json_path
    assert e.file == "<dict>" and "[1, 8192]" in e.message
    assert str(e) == "<dict>: camera.resolution[0]: " + e.message == e.args[0]
    e = _raises(inkmat.InputError, inkmat.Scene.from_json, json.dumps(BAD_SCENE), name="mine.json")
    assert (e.file, e.json_path) == ("mine.json", "camera.resolution[0]")
    # the CLI says the same of the same file
    path = os.path.join(_tmp("errors"), "bad.json")
    with open(path, "w") as f:
        json.dump(BAD_SCENE, f)
    e = _raises(inkmat.InputError, inkmat.Scene.from_file, path)
    assert e.file == path and e.json_path == "camera.resolution[0]"
    done = subprocess.run([_cli(), "gbuffer", path, "--out", _tmp("errors_out")], capture_output=True, text=True)
    assert done.returncode == 2 and str(e) in done.stderr, done.stderr
    # a lobe's field
    lobes = dict(BAD_SCENE, camera={}, material={"brdf": {"model": "lafortune", "form": "ngan", "rho_d": [0.1, 0.1, 0.1],
                                                          "lobes": [{"cxy": -1, "cz": 1, "n": -3, "rho_s": 0.3}]}})
    e = _raises(inkmat.InputError, inkmat.Scene.from_dict, lobes)
    assert e.json_path == "material.brdf.lobes[0].n", e.json_path
    # a missing file, malformed JSON
    e = _raises(inkmat.InputError, inkmat.Scene.from_file, os.path.join(_tmp("errors"), "missing.json"))
    assert e.file.endswith("missing.json")
    _raises(inkmat.InputError, inkmat.Scene.from_json, "{ not json")
    # the style's errors name the style's keys
    e = _raises(inkmat.InputError, inkmat.draw, _small_abstraction(), {"marks": "crayon"})
    assert e.json_path == "style.marks", e.json_path
    _raises(TypeError, inkmat.draw, _small_abstraction(), 42)
    _raises(ValueError, inkmat.Scene.from_dict, dict(BAD_SCENE, seed=float("nan")))
    # the arguments the bindings check
    e = _raises(inkmat.InputError, inkmat.default_scene().render, supersample=99)
    assert e.json_path == "supersample"
    e = _raises(inkmat.InputError, _gbuffer().map, "no_such_map")
    assert e.json_path == "no_such_map"
    _raises(inkmat.InputError, lambda: _gbuffer()["no_such_map"])
    _raises(inkmat.InputError, inkmat.set_memory_budget, 0)


def test_budget_error():
    scene = inkmat.default_scene()
    try:
        inkmat.set_memory_budget(1 << 20)  # 1 MiB: the default scene does not fit
        e = _raises(inkmat.BudgetError, scene.render)
        assert isinstance(e, inkmat.Error) and not isinstance(e, inkmat.InputError)
        assert e.message and str(e).endswith(e.message)
        e = _raises(inkmat.BudgetError, inkmat.default_scene)  # its 512² normal map, at load
        assert e.json_path == "material.normal_map", e.json_path
    finally:
        inkmat.set_memory_budget(4 << 30)  # the default
    assert inkmat.default_scene().with_resolution(32, 32).render().width == 32


def test_from_dict_equals_from_json():
    text = _run_cli("default-scene")
    d = json.loads(text)
    a = inkmat.Scene.from_json(text).with_resolution(SMALL, SMALL).render()["tone"]
    b = inkmat.Scene.from_dict(d).with_resolution(SMALL, SMALL).render()["tone"]
    c = inkmat.default_scene().with_resolution(SMALL, SMALL).render()["tone"]
    assert a.tobytes() == b.tobytes() == c.tobytes()
    d["material"] = {"preset": "lambert-white"}
    e = inkmat.Scene.from_dict(d).with_resolution(SMALL, SMALL).render()["tone"]
    assert e.tobytes() != a.tobytes()  # and the comparison can tell


# --- threads ------------------------------------------------------------------------------------


def _main_thread_share(work, seconds=0.5):
    """Runs work() in a thread, call after call for `seconds`, while the main thread notes the
    time every millisecond it gets to run; returns the share of the calls' middles it ran in.

    With the GIL held through the C++ call, the main thread could run only at a call's edges
    (a switch interval, 1 ms here, before it enters C++ or after it returns), never in its
    middle: the share is 0. Released, the main thread runs there too, on a core of its own or
    on a share of one (the call takes every core): 35-50% measured on 2 cores."""
    work()  # warm: the first render builds the sky's and the maps' caches
    calls, state = [], {"done": False, "error": None}

    def worker():
        try:
            start = time.perf_counter()
            while time.perf_counter() - start < seconds:
                t = time.perf_counter()
                work()
                calls.append((t, time.perf_counter()))
        except BaseException as exc:  # noqa: BLE001 (reported below)
            state["error"] = exc
        finally:
            state["done"] = True

    stamps, last = [], 0.0
    interval = sys.getswitchinterval()
    sys.setswitchinterval(0.001)  # narrow edges
    try:
        thread = threading.Thread(target=worker)
        thread.start()
        while not state["done"]:
            now = time.perf_counter()
            if now - last >= 0.001:
                stamps.append(now)
                last = now
        thread.join()
    finally:
        sys.setswitchinterval(interval)
    assert state["error"] is None, state["error"]
    stamps = np.array(stamps)
    edge = 0.008  # the edges of a call, left out: a switch interval and then some
    covered = possible = 0.0
    for t0, t1 in calls:
        if t1 - t0 > 3 * edge:
            covered += np.count_nonzero((stamps > t0 + edge) & (stamps < t1 - edge)) * 0.001
            possible += t1 - t0 - 2 * edge
    assert possible > 0.1, f"the calls were too short to tell: {calls}"
    return covered / possible


def test_gil_is_released_during_long_calls():
    scene = inkmat.default_scene().with_resolution(320, 320)  # render and draw: 0.2 s a call
    abstraction = inkmat.analyze(scene.render())
    gbuffer = inkmat.default_scene().render()  # 512², as the analysis is quicker: 30-80 ms
    for what, work in (("render", scene.render), ("analyze", lambda: inkmat.analyze(gbuffer)),
                       ("draw", lambda: inkmat.draw(abstraction))):
        share = _main_thread_share(work)
        assert share > 0.05, f"the main thread ran in {share:.0%} of the middles of {what} (the GIL held?)"


def test_threads_give_the_same_maps():
    scene = inkmat.default_scene().with_resolution(SMALL, SMALL)
    serial = scene.render()["photoreal"].copy()
    results = [None, None]

    def work(k):
        results[k] = inkmat.draw(inkmat.analyze(scene.render()), seed=5).svg, scene.render()["photoreal"].copy()

    threads = [threading.Thread(target=work, args=(k,)) for k in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert results[0][0] == results[1][0]
    assert np.array_equal(results[0][1], serial) and np.array_equal(results[1][1], serial)


def _main():
    tests = [(name, f) for name, f in list(globals().items()) if name.startswith("test_") and callable(f)]
    failed = 0
    for name, f in tests:
        t = time.perf_counter()
        try:
            f()
            print(f"ok    {name} ({time.perf_counter() - t:.2f} s)")
        except Exception:  # noqa: BLE001 (every failure is reported)
            failed += 1
            print(f"FAIL  {name}")
            traceback.print_exc()
    print(f"{len(tests) - failed} passed, {failed} failed")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(_main())
