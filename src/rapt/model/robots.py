"""Robots in the model: `NAME = ROBOT/ ...` and `TOOL / R, F OF B`.

A robot is a body: `Model.bodies[NAME]` has one feature, BASE, a VERTEX at its origin
(its frame is the robot's base frame), and `Model.robots[NAME]` says which arm it is. The
front end checks what it can without reading a file: a built-in model's name, strings
that are not empty, TIP only with a URDF; the robot stage reads the URDF, relative to the
program's folder, and checks START against the joint count. A TOOL is checked once every
statement is in (it may stand anywhere after the declarations and name later bodies).

>>> from rapt.diagnostics import Diagnostics
>>> from rapt.model.build import build_model
>>> from rapt.syntax import parse
>>> src = "ARM = ROBOT/ UR5E\\nG = BODY/\\n W = VERTEX/ 0,0,100\\nTERBOD\\nTOOL / ARM, W OF G\\n"
>>> d = Diagnostics(); m = build_model(parse(src, d), d)
>>> list(m.bodies["ARM"].features), m.robots["ARM"].model, m.tools[0].feature.body
(['BASE'], 'UR5E', 'G')
"""
from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from rapt.diagnostics import Severity
from rapt.diagnostics import codes as msg
from rapt.diagnostics.suggest import did_you_mean
from rapt.model.model import Body, Feature, FeatureRef, RobotDecl, ToolDecl
from rapt.syntax import ast as A
from rapt.syntax.words import ROBOT_MODELS
from rapt.vocabulary import FeatureKind

if TYPE_CHECKING:
    from rapt.model.build import ModelBuilder

BASE = "BASE"
_BASE2ROBOT = np.eye(4)
_BASE2ROBOT.flags.writeable = False


def robot_body(name: str, decl: A.RobotDecl) -> Body:
    """The body of a robot: one feature BASE, a VERTEX at its origin (the identity frame)."""
    base = Feature(BASE, FeatureKind.VERTEX, name, _BASE2ROBOT, None, decl.span)
    return Body(name, {BASE: base}, decl.span)


def take_robot(b: "ModelBuilder", s: A.RobotDecl) -> None:
    """Declare the robot's body and check what the statement says by itself."""
    name = s.name.text
    unique = b.declare(s.name, "robot")
    ok = True
    if s.model is not None and s.model.text not in ROBOT_MODELS:
        b.diags.error(msg.UNKNOWN_ROBOT, s.model.span, name=s.model.text, models=", ".join(ROBOT_MODELS),
                      hint=did_you_mean(s.model.text, ROBOT_MODELS))
        ok = False
    if s.urdf is not None and not s.urdf.value:
        b.diags.error(msg.EMPTY_STRING, s.urdf.span, what="the URDF file's name")
        ok = False
    if s.tip is not None:
        if s.model is not None:
            b.diags.error(msg.TIP_ON_BUILTIN, s.tip.span, model=s.model.text)
            ok = False
        elif not s.tip.value:
            b.diags.error(msg.EMPTY_STRING, s.tip.span, what="the TIP link's name")
            ok = False
    if not unique:
        return
    b.body_order.append(name)
    b.bodies[name] = robot_body(name, s)
    if ok:
        b.model.robots[name] = RobotDecl(
            name, None if s.model is None else s.model.text, None if s.urdf is None else s.urdf.value,
            None if s.tip is None else s.tip.value,
            None if s.start is None else tuple(float(n.value) for n in s.start), s.span,
            urdf_span=None if s.urdf is None else s.urdf.span, tip_span=None if s.tip is None else s.tip.span,
            start_span=s.start_span, model_span=None if s.model is None else s.model.span)


def finish_tools(b: "ModelBuilder", statements: list[A.ToolStmt]) -> None:
    """Check every TOOL statement (all bodies are known now) into `Model.tools`."""
    first: dict[str, A.ToolStmt] = {}
    for s in statements:
        robot = s.robot.text
        is_robot = b.top_names.get(robot, ("",))[0] == "robot"
        if not is_robot:
            _not_a_robot(b, s.robot)
        f = b.feature_ref(s.feature)
        if not is_robot or f is None:
            continue
        if f.body == robot:
            b.diags.error(msg.TOOL_ON_ROBOT, s.feature.span, robot=robot)
            continue
        earlier = first.get(robot)
        if earlier is not None:
            b.diags.report(Severity.ERROR, msg.DUPLICATE_TOOL, s.span,
                           notes=((msg.FIRST_TOOL.format(robot=robot), earlier.span),),
                           robot=robot, line=earlier.span.line)
            continue
        first[robot] = s
        if robot in b.model.robots:
            b.model.tools.append(ToolDecl(robot, FeatureRef(f.body, f.name, f), s.span, s.text))


def _not_a_robot(b: "ModelBuilder", name: A.Name) -> None:
    if name.text in b.unknown.names:
        return  # its statement did not parse; it was reported there
    known = b.top_names.get(name.text)
    if known is not None:
        b.diags.error(msg.NOT_A_ROBOT, name.span, name=name.text, what=known[0])
        return
    robots = [n for n, (what, _) in b.top_names.items() if what == "robot"]
    b.diags.error(msg.UNKNOWN_ROBOT_NAME, name.span, name=name.text, hint=b.suggest(name.text, robots))


def no_copies_of_robots(b: "ModelBuilder") -> None:
    """`copy-robot` for each COPY/ of a robot (a second arm is its own ROBOT/ statement)."""
    for body in b.bodies.values():
        if body.copy_of is not None and b.top_names.get(body.copy_of, ("",))[0] == "robot":
            b.diags.error(msg.COPY_ROBOT, body.span, name=body.name, robot=body.copy_of)
