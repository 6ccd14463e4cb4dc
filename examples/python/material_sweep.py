#!/usr/bin/env python3
"""A gloss sweep, notebook style: one material, its Lafortune lobe sharpened step by step.

A sphere in the built-in studio (two soft boxes: a large key light upper left, in front, and
a thin rim strip on the right, behind), a dark grey diffuse base (rho_d = 0.15) and one
Ngan-form Phong lobe about the mirror direction (cxy = -1, cz = 1, rho_s = 0.3), its exponent n
from 4 (a broad sheen) to 1024 (a near-mirror, whose highlight is the key soft box's own
outline). The studio rather than the sky: under the sky a glossy sphere mirrors the bright
upper half of the sky too, and the sun's highlight is lost in it at n = 64 to 256.

Each is rendered, analysed and drawn in stipples; the figure shows the drawings (top) and the
specular sharpness the analysis measured against n (bottom, log axes): the glossier the
sphere, the smaller and crisper its highlight, and the higher the measured sharpness.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/material_sweep.py [--resolution 256] [--out DIR]

writes DIR/material_sweep.png (and each drawing as DIR/sphere_nN.png) and prints the table.
"""
import argparse
import os
import time

import matplotlib

matplotlib.use("Agg")  # files only, no display
import matplotlib.image as mpimg  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import matplotlib.ticker as ticker  # noqa: E402

import inkmat  # noqa: E402

EXPONENTS = (4, 16, 64, 256, 1024)


def sphere_scene(n, resolution):
    """The scene as a dict: the JSON of docs/SCENE.md."""
    return {
        "camera": {"projection": "orthographic", "extent": 2.3, "eye": [0, 0, 5], "target": [0, 0, 0],
                   "up": [0, 1, 0], "resolution": [resolution, resolution]},
        "object": {"sphere": {"center": [0, 0, 0], "radius": 1}},
        "material": {"brdf": {"model": "lafortune", "form": "ngan", "rho_d": 0.15,
                              "lobes": [{"cxy": -1, "cz": 1, "n": n, "rho_s": 0.3}]}},
        "lights": [{"type": "environment", "builtin": "studio", "intensity": 1.0}],
        "render": {"exposure": "auto", "supersample": 2},
        "style": {"marks": "stipple"},
        "seed": 1,
    }


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--resolution", type=int, default=256, help="the view's side in pixels (default 256)")
    parser.add_argument("--out", default="material_sweep_out", help="output folder (default ./material_sweep_out)")
    args = parser.parse_args()
    os.makedirs(args.out, exist_ok=True)

    # --- the sweep: scene -> G-buffer -> abstraction -> drawing, for each exponent
    rows = []
    for n in EXPONENTS:
        t = time.perf_counter()
        scene = inkmat.Scene.from_dict(sphere_scene(n, args.resolution))
        abstraction = inkmat.analyze(scene.render())
        drawing = inkmat.draw(abstraction)
        png = os.path.join(args.out, f"sphere_n{n}.png")
        drawing.to_png(png)
        rows.append({"n": n, "sharpness": abstraction.specular_sharpness, "contrast": abstraction.specular_contrast,
                     "dots": len(drawing.dots), "png": png, "seconds": time.perf_counter() - t})

    print(f"{'n':>6}  {'specular_sharpness':>18}  {'specular_contrast':>17}  {'dots':>6}")
    for r in rows:
        print(f"{r['n']:>6}  {r['sharpness']:>18.3f}  {r['contrast']:>17.4f}  {r['dots']:>6}")

    # --- the figure: the drawings, then sharpness against n
    fig = plt.figure(figsize=(3.0 * len(rows), 7.4), constrained_layout=True)
    grid = fig.add_gridspec(2, len(rows), height_ratios=[1.25, 1])
    for k, r in enumerate(rows):
        ax = fig.add_subplot(grid[0, k])
        ax.imshow(mpimg.imread(r["png"]), cmap="gray", vmin=0, vmax=1, interpolation="lanczos")
        ax.set_title(f"n = {r['n']}", fontsize=11)
        ax.set_xticks([])
        ax.set_yticks([])
    ax = fig.add_subplot(grid[1, :])
    ns = [r["n"] for r in rows]
    sharpness = [r["sharpness"] for r in rows]
    ax.loglog(ns, sharpness, "o-", color="black", markersize=6)
    for r in rows:
        ax.annotate(f"{r['sharpness']:.1f}", (r["n"], r["sharpness"]), textcoords="offset points", xytext=(6, -12),
                    fontsize=9)
    ax.xaxis.set_major_locator(ticker.FixedLocator(ns))
    ax.xaxis.set_major_formatter(ticker.FixedFormatter([str(n) for n in ns]))
    ax.xaxis.set_minor_locator(ticker.NullLocator())
    ax.yaxis.set_major_locator(ticker.LogLocator(base=10, subs=(1, 2, 5)))
    ax.yaxis.set_major_formatter(ticker.FuncFormatter(lambda v, _: f"{v:g}"))
    ax.yaxis.set_minor_formatter(ticker.NullFormatter())
    ax.set_xlabel("Lafortune lobe exponent n (Ngan form, cxy = -1, cz = 1, rho_s = 0.3)")
    ax.set_ylabel("measured specular sharpness (SH band)")
    ax.grid(True, which="major", alpha=0.3)
    ax.set_title("the measured sharpness rises with the exponent: smaller, crisper highlights", fontsize=11)
    fig.suptitle(f"Gloss sweep: a dark sphere (rho_d = 0.15) in the studio, stippled at {args.resolution} px — "
                 "inkmat " + inkmat.__version__, fontsize=12)
    figure = os.path.join(args.out, "material_sweep.png")
    fig.savefig(figure, dpi=110)
    plt.close(fig)
    print(f"figure: {figure}")


if __name__ == "__main__":
    main()
