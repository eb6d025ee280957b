"""`rapt view`: from a program's text to a written view, and the exit status to give.

The CLI only prints what `view_source` returns; tests and the benchmark call it directly.

    0  the view is written (the program solved; warnings are shown on the page)
    1  the program is inconsistent: the view of the best attempt is written anyway;
       or it has syntax, name or kind errors: nothing is written
    2  a usage error (a bad --situation, no output name) or the `view` extra is missing
"""
from __future__ import annotations

import time
from dataclasses import field
from pathlib import Path

from rapt.diagnostics import Diagnostic, render_all
from rapt.model import Model
from rapt.diagnostics import codes as msg
from rapt.pipeline import SolveOptions, solve_source
from rapt.records import record
from rapt.solve.result import Solution
from rapt.view.attempt import best_attempt
from rapt.view.arm import arm_extras
from rapt.view.scene import Scene, build_scene, with_extras

FORMATS = ("html", "glb")
_NEEDS = {"html": ("plotly",), "glb": ("trimesh",)}


@record
class ViewResult:
    code: int
    written: Path | None = None
    size: int = 0                        # bytes written
    message: str = ""                    # one line for the user (a usage error when code 2)
    diagnostics: str = ""                # rendered diagnostics, as `rapt solve` prints them
    timing: dict[str, float] = field(default_factory=dict)   # solve_s, scene_s, write_s


def missing_extra(fmt: str) -> str | None:
    """A one-line message if a library the format needs is not installed, else None."""
    import importlib.util

    for module in _NEEDS[fmt]:
        if importlib.util.find_spec(module) is None:
            return _usage(msg.VIEW_NEEDS_EXTRA, fmt=fmt, module=module)
    return None


def _usage(message: msg.Message, **args: object) -> str:
    """A usage error's text, as the command line writes it after "rapt: error: "."""
    return f"{message.format(**args)} [{message.code.value}]"


def _count(n: int, one: str, many: str) -> str:
    return f"{n} {one if n == 1 else many}"


def default_output(filename: str, fmt: str) -> Path | None:
    """FILE's name with the format's suffix; None for standard input."""
    if filename == "-":
        return None
    return Path(filename).with_suffix("." + fmt)


def resolve_situation(model: Model, given: str | None) -> int | str:
    """The index of situation `given` (an index or a name, any case), or a usage message."""
    n = len(model.situations)
    if given is None:
        return 0
    text = given.strip()
    if text.lstrip("-").isdigit():
        k = int(text)
        if 0 <= k < n:
            return k
    else:
        for s in model.situations:
            if s.name.upper() == text.upper():
                return s.index
    names = ", ".join(s.name for s in model.situations)
    return _usage(msg.VIEW_NO_SUCH_SITUATION, given=given, count=n, last=n - 1, names=names)


def view_source(source: str, filename: str, *, fmt: str = "html", output: str | Path | None = None,
                situation: str | None = None, options: SolveOptions | None = None) -> ViewResult:
    """Check, solve and write the view of the program `source` (see the module's text).
    `situation`: the one glTF writes, or the one the page opens at; `options`: SolveOptions."""
    missing = missing_extra(fmt)
    if missing:
        return ViewResult(2, message=missing)
    out = Path(output) if output is not None else default_output(filename, fmt)
    if out is None:
        return ViewResult(2, message=_usage(msg.VIEW_STDIN_NEEDS_OUTPUT))
    opts = options or SolveOptions()
    t0 = time.perf_counter()
    solved = solve_source(source, filename, opts)
    diags = solved.diagnostics
    rendered = render_all(diags) if len(diags) else ""
    model = solved.model
    if model is None:
        return ViewResult(1, diagnostics=rendered)
    k = resolve_situation(model, situation)
    if isinstance(k, str):
        return ViewResult(2, message=k, diagnostics=rendered)
    t1 = time.perf_counter()
    scene = _scene(model, solved.solution, diags.errors, filename, rendered, opts)
    t2 = time.perf_counter()
    if fmt == "html":
        from rapt.view.html import write_html

        size = write_html(scene, out, start=k)
    else:
        from rapt.view.gltf import write_glb

        size = write_glb(scene, k, out)
    t3 = time.perf_counter()
    what = _count(len(scene.bodies), "body", "bodies") + ", " + (
        _count(len(scene.situations), "situation", "situations") if fmt == "html"
        else f"situation {k} {model.situations[k].name}")
    message = f"wrote {out} ({what}" + (f"; {scene.notice})" if scene.notice else ")")
    timing = {"solve_s": t1 - t0, "scene_s": t2 - t1, "write_s": t3 - t2}
    return ViewResult(1 if scene.failed else 0, out, size, message, rendered, timing)


def _scene(model: Model, solution: Solution | None, errors: list[Diagnostic], filename: str, rendered: str,
           opts: SolveOptions) -> Scene:
    title = Path(filename).name if filename != "-" else "standard input"
    if solution is not None and not errors:
        scene = build_scene(model, solution, title=title, diagnostics=rendered)
        extras = arm_extras(model, solution, filename)
        return with_extras(scene, extras) if extras else scene
    attempt = best_attempt(model, errors, opts)
    return build_scene(model, attempt.solution, title=title, marked=attempt.marked, notice=attempt.notice,
                       hover_note=attempt.notice, diagnostics=rendered, failed=True)
