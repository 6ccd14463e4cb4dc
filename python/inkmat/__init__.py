"""inkmat: pen-and-ink drawings of physically described materials.

The pipeline of the paper, one call a stage (python/README.md)::

    import inkmat
    scene = inkmat.Scene.from_file("scene.json")    # or from_json, from_dict, default_scene()
    gbuffer = scene.render()                         # G-buffer: float32 maps (paper §4.1)
    abstraction = inkmat.analyze(gbuffer)            # tone, gloss, texture (§4)
    drawing = inkmat.draw(abstraction, {"marks": "hatch"}, seed=7)   # strokes, dots (§5)
    drawing.to_svg("out.svg"); drawing.to_png("out.png")

Maps are read-only NumPy float32 views of the C++ images, not copies: (height, width) for one
channel, (height, width, channels) for several. Drawing coordinates are pixels of the view,
(0, 0) the top-left corner, x right, y down.

Errors the input causes raise inkmat.InputError (a malformed scene, a missing file) or
inkmat.BudgetError (a job over set_memory_budget), both inkmat.Error, a ValueError, with .file,
.json_path (e.g. "camera.resolution[0]") and .message. The long calls (loading, render,
analyze, draw, the writers) release the GIL, so threads run them in parallel.
"""


class Error(ValueError):
    """A failure caused by the input (the C++ inkmat::api::Error).

    str(e) is the CLI's message, "FILE: PATH: MESSAGE". Attributes: file (str, the file at
    fault, "" where there is none), json_path (str, the place inside it: a JSON path such as
    "camera.resolution[0]", "line N" of an OBJ, or ""), message (str, what was expected).
    """

    def __init__(self, what, file="", json_path="", message=None):
        super().__init__(what)
        self.file = file
        self.json_path = json_path
        self.message = what if message is None else message


class InputError(Error):
    """The input is wrong: malformed, out of range, missing, unreadable (inkmat::api::InputError)."""


class BudgetError(Error):
    """The job would need more memory than its budget (set_memory_budget); nothing was started
    (inkmat::api::BudgetError)."""


for _cls in (Error, InputError, BudgetError):
    _cls.__module__ = "inkmat"

from . import _inkmat  # noqa: E402  (the classes above come first: the extension raises them)
from ._inkmat import (  # noqa: E402
    Abstraction,
    Drawing,
    GBuffer,
    Layer,
    Scene,
    analyze,
    default_scene,
    draw,
    material_names,
    render,
    set_helper_folder,
    set_memory_budget,
    version,
)

_inkmat._register_errors(Error, InputError, BudgetError)

__version__ = version()

__all__ = [
    "Abstraction",
    "BudgetError",
    "Drawing",
    "Error",
    "GBuffer",
    "InputError",
    "Layer",
    "Scene",
    "analyze",
    "default_scene",
    "draw",
    "material_names",
    "render",
    "set_helper_folder",
    "set_memory_budget",
    "version",
    "__version__",
]

del _cls
