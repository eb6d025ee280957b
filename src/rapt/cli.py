"""The command line: `rapt check FILE`, `rapt solve FILE [--format text|json]`,
`rapt program FILE [--robot R] [--format urscript|json] [-o OUT]`.

Exit status: 0 clean/solved, 1 errors in the input, 2 usage or internal failure.
"""
from __future__ import annotations

import argparse
import gc
import os
import sys
import warnings
from typing import Sequence, TextIO

from rapt.diagnostics import Code, render_all
from rapt.diagnostics import codes as msg
from rapt.diagnostics.source import decode
from rapt.diagnostics.suggest import did_you_mean

# The least --max-cycle: a cycle of two links is one pair, which the solution rule always
# intersects; 2 chains no cycle, every loop then goes to the numeric back end.
MIN_CYCLE = 2


class _Parser(argparse.ArgumentParser):
    """argparse that raises instead of exiting, so main() owns the exit status."""

    def error(self, message: str) -> None:  # type: ignore[override]
        raise _UsageError(message)


class _UsageError(Exception):
    pass


def _arg_parser() -> _Parser:
    p = _Parser(prog="rapt", description="RAPT: object-level assembly programs to body positions")
    sub = p.add_subparsers(dest="command", metavar="COMMAND")
    c = sub.add_parser("check", help="report diagnostics only")
    c.add_argument("file")
    s = sub.add_parser("solve", help="positions of every body in every situation")
    s.add_argument("file")
    s.add_argument("--format", choices=("text", "json"), default="text")
    s.add_argument("--explain", nargs="?", const="*", default=None, metavar="BODY",
                   help="print how each position (or BODY's) was derived")
    s.add_argument("--max-cycle", type=int, default=4, metavar="N",
                   help=f"longest cycle the reducer chains (default 4; at least {MIN_CYCLE}, "
                        f"which chains none)")
    s.add_argument("--branch", type=int, default=None, help="pick another discrete solution branch")
    s.add_argument("--no-numeric", action="store_true", help="symbolic reduction only; report the residue")
    s.add_argument("--tolerance", type=float, default=None, metavar="MM",
                   help="accept relations that hold to within MM, solved as a best fit (overrides TOLER/'s length)")
    v = sub.add_parser("view", help="an offline 3D view: every situation as HTML, or one as glTF")
    v.add_argument("file")
    v.add_argument("-o", "--output", default=None, metavar="OUT",
                   help="the file to write (default: FILE's name with .html or .glb)")
    v.add_argument("--format", choices=("html", "glb"), default="html")
    v.add_argument("--situation", default=None, metavar="K",
                   help="by index or name: the situation glTF writes (default 0), or the page opens at")
    r = sub.add_parser("program", help="a robot's program (URScript or a ROS 2 JointTrajectory)")
    r.add_argument("file")
    r.add_argument("--robot", default=None, metavar="R", help="the robot (needed when there are several)")
    r.add_argument("--format", choices=("urscript", "json"), default="urscript")
    r.add_argument("-o", "--output", default=None, metavar="OUT", help="write to OUT (default: standard output)")
    return p


def _read(path: str) -> str:
    """The file (or standard input) as source text: its bytes decoded by the library, so
    that what is not UTF-8 text is reported as the library reports it (`not-text`)."""
    if path == "-":
        stdin = getattr(sys.stdin, "buffer", None)
        return decode(stdin.read()) if stdin is not None else sys.stdin.read()
    with open(path, "rb") as fh:
        return decode(fh.read())


def _usage_error(err: TextIO, message: msg.Message, **args: object) -> int:
    err.write(f"rapt: error: {message.format(**args)} [{message.code.value}]\n")
    return 2


def main(argv: Sequence[str] | None = None, *, stdout: TextIO | None = None, stderr: TextIO | None = None) -> int:
    out = stdout if stdout is not None else sys.stdout
    err = stderr if stderr is not None else sys.stderr
    try:
        args = _arg_parser().parse_args(list(argv) if argv is not None else None)
    except _UsageError as exc:
        err.write(f"rapt: error: {exc}\n")
        return 2
    if args.command is None:
        return _usage_error(err, msg.NO_COMMAND)
    if args.command == "solve" and args.max_cycle < MIN_CYCLE:
        return _usage_error(err, msg.MAX_CYCLE_TOO_SMALL, value=args.max_cycle, least=MIN_CYCLE)
    if args.command == "solve" and args.tolerance is not None and not 0.0 < args.tolerance < float("inf"):
        return _usage_error(err, msg.TOLERANCE_OPTION, value=args.tolerance)
    try:
        source = _read(args.file)
    except OSError as exc:
        return _usage_error(err, msg.FILE_ERROR, path=args.file, reason=exc.strerror or exc)
    from rapt.pipeline import no_cyclic_gc

    try:
        with no_cyclic_gc():  # writing 100000 bodies out is slow with full passes over the heap
            if args.command == "check":
                return _check(args, source, out, err)
            if args.command == "view":
                return _view(args, source, out, err)
            if args.command == "program":
                return _program(args, source, out, err)
            return _solve(args, source, out, err)
    except Exception as exc:  # noqa: BLE001 - the one place that turns bugs into exit 2
        err.write(f"rapt: {msg.INTERNAL.format(message=f'{type(exc).__name__}: {exc}')}\n")
        return 2


def _check(args: argparse.Namespace, source: str, out: TextIO, err: TextIO) -> int:
    from rapt.pipeline import check_source

    checked = check_source(source, args.file, keep_tree=False)
    if len(checked.diagnostics):
        err.write(render_all(checked.diagnostics) + "\n")
    if checked.diagnostics.has_errors:
        n = len(checked.diagnostics.errors)
        err.write(f"{args.file}: {n} error{'s' if n != 1 else ''}\n")
        return 1
    m = checked.model
    assert m is not None
    nfeat = sum(len(b.features) for b in m.bodies.values())
    counts = [(len(m.bodies), "body", "bodies"), (nfeat, "feature", "features"),
              (len(m.relations), "relation", "relations"), (len(m.actions), "action", "actions"),
              (len(m.situations), "situation", "situations")]
    out.write(f"{args.file}: ok: " + ", ".join(f"{n} {one if n == 1 else many}" for n, one, many in counts) + "\n")
    return 0


def _solve(args: argparse.Namespace, source: str, out: TextIO, err: TextIO) -> int:
    from rapt.export import render_solution
    from rapt.pipeline import SolveOptions, solve_source

    options = SolveOptions(max_cycle=args.max_cycle, numeric=not args.no_numeric, branch=args.branch,
                           explain=args.explain, tolerance=args.tolerance)
    solved = solve_source(source, args.file, options)
    diags = solved.diagnostics
    # --explain BODY names a body of the program: known only once it is checked (the
    # pipeline could refuse it before solving; here it is refused after, before output)
    if args.explain not in (None, "*", "") and solved.model is not None \
            and args.explain.upper() not in solved.model.bodies and args.explain.upper() not in solved.model.amounts:
        diags.error(msg.EXPLAIN_UNKNOWN, None, name=args.explain.upper(),
                    hint=did_you_mean(args.explain, solved.model.bodies))
    text = render_solution(solved, args.format, explain=args.explain)
    if args.format == "json":
        out.write(text + "\n")
    else:
        if len(diags):
            err.write(render_all(diags) + "\n")
        out.write(text)
    if any(d.code in (Code.BAD_BRANCH, Code.BAD_OPTION) for d in diags.errors):
        return 2  # a usage error: the program is fine, the option is not
    return 1 if diags.has_errors else 0


def _view(args: argparse.Namespace, source: str, out: TextIO, err: TextIO) -> int:
    from rapt.view.command import view_source

    result = view_source(source, args.file, fmt=args.format, output=args.output, situation=args.situation)
    if result.diagnostics:
        err.write(result.diagnostics + "\n")
    if result.code == 2:
        err.write(f"rapt: error: {result.message}\n")
    elif result.written is not None:
        out.write(result.message + "\n")
    return result.code


def _program(args: argparse.Namespace, source: str, out: TextIO, err: TextIO) -> int:
    """`rapt program`: the robot's program to OUT or standard output; the diagnostics (and
    exit 1) when the task has errors; a usage error when the robot cannot be told."""
    from rapt.pipeline import solve_source

    solved = solve_source(source, args.file)
    diags = solved.diagnostics
    if len(diags):
        err.write(render_all(diags) + "\n")
    if diags.has_errors or solved.model is None or solved.solution is None:
        n = len(diags.errors)
        err.write(f"{args.file}: {n} error{'s' if n != 1 else ''}\n")
        return 1
    robots = list(solved.model.robots)
    if not robots:
        return _usage_error(err, msg.PROGRAM_NO_ROBOT, path=args.file)
    if args.robot is None and len(robots) > 1:
        return _usage_error(err, msg.PROGRAM_WHICH_ROBOT, path=args.file, count=len(robots), names=", ".join(robots))
    robot = robots[0] if args.robot is None else args.robot.upper()
    if robot not in solved.model.robots:
        return _usage_error(err, msg.PROGRAM_UNKNOWN_ROBOT, name=robot, hint=did_you_mean(robot, robots))
    if not any(t.robot == robot for t in solved.model.tools):
        return _usage_error(err, msg.PROGRAM_NO_TOOL, robot=robot)
    from rapt.robot.program import robot_plan
    from rapt.robot.trajectory import write_joint_trajectory
    from rapt.robot.urscript import write_urscript

    plan = robot_plan(solved.model, solved.solution, robot)
    text = write_urscript(plan) if args.format == "urscript" else write_joint_trajectory(plan)
    if args.output is None:
        out.write(text)
        return 0
    try:
        with open(args.output, "w") as fh:
            fh.write(text)
    except OSError as exc:
        return _usage_error(err, msg.FILE_WRITE_ERROR, path=args.output, reason=exc.strerror or exc)
    return 0


def entry() -> None:
    """The console script: main(), then out without tearing the heap down object by object
    (after a large solve that took a second or more; the process ends anyway). numpy's
    RuntimeWarnings (an overflow while a hostile number is checked) are not the user's
    to read: every problem the user must hear of is a diagnostic."""
    warnings.filterwarnings("ignore", category=RuntimeWarning)
    # no cyclic collection at all: the stages turn it off while they run, but turned on
    # again at the end, its first pass walks the whole result (1.2 s at 100000 bodies),
    # which os._exit below then drops unread
    gc.disable()
    code = main()
    try:
        sys.stdout.flush()
        sys.stderr.flush()
    except OSError:  # a closed pipe: nothing more can be said
        code = code or 2
    os._exit(code)
