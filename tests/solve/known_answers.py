"""Hand-computed answers for the example programs and the hand-made tasks.

Data only: no tests live here. Tests import ``KNOWN_ANSWERS`` and compare the solver's
output with it. Every value was derived by hand from the geometry of the program (and
cross-checked with an independent least-squares / Jacobian-rank computation); where a
value was not certain it was left out rather than guessed.

Keys are paths relative to the repository root. Each entry:

- ``exit``: the expected exit status of ``rapt solve`` (0 solved, 1 errors).
- ``dof``: ``{(situation_index, "BODY"): int}`` -- degrees of freedom relative to the
  world, everything else free to move too (LANGUAGE.md semantics).
- ``poses``: ``{(situation_index, "BODY"): 4x4 nested list}`` body2world, column-vector
  convention, only where the dof is 0 (any representation of the same pose up to 1e-9
  must be accepted; compare numerically).
- ``conflict_lines``: for inconsistent programs, the 1-based source lines of the unique
  minimal set of statements that cannot all hold. A solver may name more (a superset);
  it must name at least these. Empty for consistent programs.
- ``notes``: what the task is and why the answers are what they are.

Optional keys (present only where known for certain):

- ``origins``: ``{(situation_index, "BODY"): [x, y, z]}`` -- where the body's frame
  origin is although the dof is not 0 (its remaining freedom is a rotation about an axis
  through that origin), so every pose the solver may choose has this translation.
- ``codes``: diagnostic codes that must appear (e.g. "redundant" warnings, the
  "inconsistent" error).
- ``branches``: the number of isolated solutions (discrete branches) at dof 0;
  ``branch_poses``: ``{(situation_index, "BODY"): [pose, pose, ...]}`` all of them.
  Where ``branches`` is given, ``poses`` holds the default branch (the one nearest the
  declared frames, i.e. nearest the identity in situation 0).
"""
from __future__ import annotations

import math
from typing import Any

Pose = list[list[float]]

_S2 = 2.0 ** 0.5


def _t(x: float, y: float, z: float) -> Pose:
    """A pure translation."""
    return [[1.0, 0.0, 0.0, x], [0.0, 1.0, 0.0, y], [0.0, 0.0, 1.0, z], [0.0, 0.0, 0.0, 1.0]]


def _rz90(x: float, y: float, z: float) -> Pose:
    """+90 degrees about z (x -> y, y -> -x), then the translation."""
    return [[0.0, -1.0, 0.0, x], [1.0, 0.0, 0.0, y], [0.0, 0.0, 1.0, z], [0.0, 0.0, 0.0, 1.0]]


def _rzm90(x: float, y: float, z: float) -> Pose:
    """-90 degrees about z (x -> -y, y -> x), then the translation."""
    return [[0.0, 1.0, 0.0, x], [-1.0, 0.0, 0.0, y], [0.0, 0.0, 1.0, z], [0.0, 0.0, 0.0, 1.0]]


def _rz180(x: float, y: float, z: float) -> Pose:
    """A half turn about z, then the translation."""
    return [[-1.0, 0.0, 0.0, x], [0.0, -1.0, 0.0, y], [0.0, 0.0, 1.0, z], [0.0, 0.0, 0.0, 1.0]]


I: Pose = _t(0.0, 0.0, 0.0)


def _turn_about(cx: float, cy: float, frm: tuple[float, float], to: tuple[float, float]) -> Pose:
    """The turn about the z axis through (cx, cy) that takes the direction `frm` to `to`."""
    a = math.atan2(to[1], to[0]) - math.atan2(frm[1], frm[0])
    c, s = math.cos(a), math.sin(a)
    return [[c, -s, 0.0, cx - c * cx + s * cy], [s, c, 0.0, cy - s * cx - c * cy], [0.0, 0.0, 1.0, 0.0],
            [0.0, 0.0, 0.0, 1.0]]


# the four-bar's second assembly mode: the coupler's far pin (36, 28) mirrored in the line
# from the crank pin (6, 8) to the rocker's ground pin (40, 0): a + 2 (d.u) u - d with a = (6, 8),
# d = (30, 20) and u = (34, -8) / |(34, -8)| (its square 1220): (23.934, -23.279)
_FB_M = (6.0 + 2 * (30 * 34 - 20 * 8) / 1220 * 34 - 30, 8.0 + 2 * (30 * 34 - 20 * 8) / 1220 * -8 - 20)


def _all(situations: range | list[int], body: str, value: Any) -> dict[tuple[int, str], Any]:
    return {(s, body): value for s in situations}


KNOWN_ANSWERS: dict[str, dict[str, Any]] = {
    # ------------------------------------------------------------------ examples
    "examples/shim_fixture.rapt": {
        "exit": 0,
        "dof": {**_all([0, 1], "FIXTURE", 0), **_all([0, 1], "LOWER", 0), **_all([0, 1], "UPPER", 0)},
        "poses": {**_all([0, 1], "FIXTURE", I), **_all([0, 1], "LOWER", _t(0.0, 0.0, 1.5)),
                  (0, "UPPER"): _t(10.0, 4.0, 12.5), (1, "UPPER"): _t(10.0, 4.0, 27.5)},
        "conflict_lines": [],
        "notes": "LOWER's underside 1.5 (SHIM) above the floor, against fence and stop: z = 1.5. "
                 "UPPER's underside 3 (2*SHIM) above LOWER's top (z = 9.5): z = 12.5; its back "
                 "in LOWER's back plane (y = 0, normal -y) moved -4 along -y: y = 4; its left "
                 "end in LOWER's left plane moved -10 along -x: x = 10. Lifted 10*SHIM = 15 "
                 "along its top's normal (+z).",
    },
    "examples/gripper_jaws.rapt": {
        "exit": 0,
        "dof": {(0, "GRIPPER"): 0, (0, "JAW1"): 0, (0, "JAW2"): 0, (0, "BLOCK"): 1},
        "poses": {(0, "GRIPPER"): I, (0, "JAW1"): _t(15.0, 0.0, 0.0), (0, "JAW2"): _t(-15.0, 0.0, 0.0)},
        "origins": {(0, "BLOCK"): [0.0, 0.0, 0.0]},
        "conflict_lines": [],
        "notes": "The jaws' backs lie W and -W along x from the middle plane; the block, 30 "
                 "wide, touches both inner faces: 2W = 30, W = 15, the block centred at x = 0 "
                 "on the floor (z = 0), free to slide along y (its origin's y is the reference "
                 "0, as it is placed nearest the identity).",
    },
    "examples/jaws_on_cylinder.rapt": {
        "exit": 0,
        "dof": {(0, "GRIPPER"): 0, (0, "JAW1"): 0, (0, "JAW2"): 0, (0, "ROD"): 1},
        "poses": {(0, "GRIPPER"): I, (0, "JAW1"): _t(12.5, 0.0, 0.0), (0, "JAW2"): _t(-12.5, 0.0, 0.0)},
        "origins": {(0, "ROD"): [0.0, -30.0, 12.5]},
        "conflict_lines": [],
        "notes": "The jaws' inner faces lie at x = W and x = -W; the rod, radius 12.5, touches "
                 "both and the floor: its axis is parallel to all three faces (along y), at "
                 "x = W - 12.5 = 12.5 - W, so x = 0 and W = 12.5, and at z = 12.5; its end "
                 "against the stop (y = -30) puts its origin at (0, -30, 12.5); it may still "
                 "spin about its axis (dof 1).",
    },
    "examples/rack_and_pinion.rapt": {
        "exit": 0,
        "dof": {**_all(range(3), "BASE", 0), **_all(range(3), "RACK", 0), **_all(range(3), "PINION", 0)},
        "poses": {**_all(range(3), "BASE", I), (0, "RACK"): I, (1, "RACK"): _t(20.0, 0.0, 0.0),
                  (2, "RACK"): _t(20.0, 0.0, 0.0), (0, "PINION"): _t(50.0, 40.0, 0.0),
                  (1, "PINION"): _t(50.0, 40.0, 0.0),
                  (2, "PINION"): [[0.766044443118978, 0.6427876096865394, 0.0, 50.0],
                                  [-0.6427876096865394, 0.766044443118978, 0.0, 40.0],
                                  [0.0, 0.0, 1.0, 0.0], [0.0, 0.0, 0.0, 1.0]]},
        "conflict_lines": [],
        "notes": "The rack starts against START (x = 0) and moves W along x; the pinion, its "
                 "mark along ZERO, turns 2*W degrees about its bore's axis (0, 0, -1); in "
                 "TURNED the rack's front (x = 100 + W) is against STOP (x = 120): W = 20, the "
                 "pinion turned 40 degrees (clockwise seen from +z).",
    },
    "examples/tube_rack.rapt": {
        "exit": 0,
        "dof": {(0, "RACK"): 0, **{(0, f"TUBE{k}"): 1 for k in range(1, 6)}},
        "poses": {(0, "RACK"): I},
        "origins": {(0, f"TUBE{k}"): [20.0 + 30.0 * (k - 1), 25.0, 40.0] for k in range(1, 6)},
        "conflict_lines": [],
        "notes": "Each copy's shank (axis down) FITS its bore (axis up, mouth at z = 40) and "
                 "its collar (normal down, at the origin) rests on the top (z = 40): origin at "
                 "the bore's mouth, spin about the bore's axis left.",
    },
    "examples/twin_pick.rapt": {
        "exit": 0,
        "dof": {**_all(range(6), "TABLE", 0), **_all(range(6), "BLANK1", 0), **_all(range(6), "BLANK2", 0),
                **_all(range(6), "GRIPPER", 0)},
        "poses": {**_all(range(6), "TABLE", I),
                  **_all([0, 1], "BLANK1", I), (2, "BLANK1"): _t(0.0, 0.0, 30.0),
                  **_all([3, 4, 5], "BLANK1", _t(200.0, 0.0, 0.0)),
                  **_all([0, 1], "BLANK2", _t(0.0, 60.0, 0.0)), (2, "BLANK2"): _t(0.0, 60.0, 30.0),
                  **_all([3, 4, 5], "BLANK2", _t(200.0, 60.0, 0.0)),
                  **_all([0, 1], "GRIPPER", _t(30.0, 10.0, 5.0)), (2, "GRIPPER"): _t(30.0, 10.0, 35.0),
                  **_all([3, 4], "GRIPPER", _t(230.0, 10.0, 5.0)), (5, "GRIPPER"): _t(230.0, 10.0, 55.0)},
        "conflict_lines": [],
        "notes": "The blanks sit on their pick pins (holes at (10,10) and (50,10) of the blank): "
                 "identity and 60 on in y. C1 on BLANK1's grip (30,10,5) places the gripper. "
                 "One GRASP holds both; the 30 mm lift along FLANGE's normal (+z) carries both; "
                 "BLANK1 on the place pins (210,10), (250,10): x + 200, and BLANK2 with it. "
                 "After the RELEASE the gripper alone goes up 50.",
    },
    "examples/peg_in_hole.rapt": {
        "exit": 0,
        "dof": {(0, "TABLE"): 0, (0, "PEG"): 1, (1, "TABLE"): 0, (1, "PEG"): 1},
        "poses": {(0, "TABLE"): I, (1, "TABLE"): I},
        "origins": {(0, "PEG"): [50.0, 50.0, 50.0], (1, "PEG"): [50.0, 50.0, 0.0]},
        "conflict_lines": [],
        "notes": "FITS in S0 then a 50 mm move along the shank axis (down) and the shoulder "
                 "AGAINST the top in S1: the shoulder is at z=0 in S1, so at z=50 in S0. "
                 "Spin about the vertical line through (50,50) is left in both situations.",
    },
    "examples/block_in_corner.rapt": {
        "exit": 0,
        "dof": {(0, "FIXTURE"): 0, (0, "BLOCK"): 0},
        "poses": {(0, "FIXTURE"): I, (0, "BLOCK"): _rz90(160.0, 50.0, 20.0)},
        "conflict_lines": [],
        "notes": "Bottom on the floor z=20; LEFT (-x) against WALLY (+y) gives R(-x)=-y, so "
                 "R=Rz(90); BACK (y=60) against WALLX (x=100): 160-60=100.",
    },
    "examples/plate_on_two_pins.rapt": {
        "exit": 0,
        "dof": {(0, "BASE"): 0, (0, "PLATE"): 0},
        "poses": {(0, "BASE"): I, (0, "PLATE"): _rz90(60.0, 0.0, 0.0)},
        "conflict_lines": [],
        "notes": "Holes (20,30) and (120,30) go to pins (30,20) and (30,120): Rz(90) "
                 "maps (20,30) to (-30,20), so t=(60,0,0). Unique because the FITS pair "
                 "names which hole goes on which pin.",
    },
    "examples/gripper_insert.rapt": {
        "exit": 0,
        "dof": {
            **_all(range(8), "TABLE", 0),
            **_all(range(8), "PIN", 1),
            (0, "GRIPPER"): 0,
            **_all(range(1, 7), "GRIPPER", 1),
            (7, "GRIPPER"): 0,
        },
        "poses": {
            **_all(range(8), "TABLE", I),
            (0, "GRIPPER"): _t(0.0, -150.0, 300.0),
            (7, "GRIPPER"): _t(0.0, -150.0, 300.0),
        },
        "origins": {
            **_all(range(3), "PIN", [50.0, 0.0, 0.0]),
            (3, "PIN"): [50.0, 0.0, 100.0],
            **_all(range(4, 8), "PIN", [200.0, 100.0, 0.0]),
            (1, "GRIPPER"): [50.0, 0.0, 20.0],
            (2, "GRIPPER"): [50.0, 0.0, 20.0],
            (3, "GRIPPER"): [50.0, 0.0, 120.0],
            (4, "GRIPPER"): [200.0, 100.0, 20.0],
            (5, "GRIPPER"): [200.0, 100.0, 20.0],
            (6, "GRIPPER"): [200.0, 100.0, 100.0],
        },
        "conflict_lines": [],
        "notes": "Situations START, AT_PIN, GRASPED, LIFTED, PLACED, RELEASED, RETRACTED, "
                 "PARKED. The pin is round, so its spin is never fixed (dof 1 everywhere); "
                 "the gripper is located on the pin's axis up to that spin in 1..6, and "
                 "FIXed at HOME (a VERTEX: body axes) in 0 and 7.",
    },
    **{path: {
        "exit": 0,
        "dof": {**{(k, b): 0 for k in range(10) for b in ("TABLE", "ARM", "PIN", "GRIPPER")}},
        "poses": {
            **_all(range(10), "TABLE", I), **_all(range(10), "ARM", I),
            (0, "GRIPPER"): [[1.0, 0.0, 0.0, 300.0], [0.0, -1.0, 0.0, 0.0], [0.0, 0.0, -1.0, 400.0], [0, 0, 0, 1]],
            (9, "GRIPPER"): [[1.0, 0.0, 0.0, 300.0], [0.0, -1.0, 0.0, 0.0], [0.0, 0.0, -1.0, 400.0], [0, 0, 0, 1]],
        },
        "origins": {
            **_all(range(4), "PIN", [400.0, -250.0, 0.0]),
            (4, "PIN"): [400.0, -250.0, 80.0], (5, "PIN"): [350.0, 300.0, 80.0],
            **_all(range(6, 10), "PIN", [350.0, 300.0, 0.0]),
            (1, "GRIPPER"): [400.0, -250.0, 80.0], (2, "GRIPPER"): [400.0, -250.0, 20.0],
            (3, "GRIPPER"): [400.0, -250.0, 20.0], (4, "GRIPPER"): [400.0, -250.0, 100.0],
            (5, "GRIPPER"): [350.0, 300.0, 100.0], (6, "GRIPPER"): [350.0, 300.0, 20.0],
            (7, "GRIPPER"): [350.0, 300.0, 20.0], (8, "GRIPPER"): [350.0, 300.0, 100.0],
        },
        "conflict_lines": [],
        "notes": "HOME is an EDGE pointing down (x along +x, y = z x x = -y): the gripper's pose "
                 "there in 0 and 9. The pin (crown 20 above its shoulder) is gripped with the palm "
                 "on its crown, so the tool centre is 20 above the pin's origin; 60 above that in "
                 "ABOVE_PIN, lifted 80 with the pin, lowered 80 into the socket, backed off 80. "
                 "The spin about the pin's axis is the robot's choice: every dof 0.",
    } for path in ("examples/ur5e_pin_insert.rapt", "examples/urdf_pin_insert.rapt")},
    "examples/v_groove.rapt": {
        "exit": 0,
        "dof": {(0, "VBLOCK"): 0, (0, "ROD"): 2},
        "poses": {(0, "VBLOCK"): I},
        "conflict_lines": [],
        "notes": "Two FACE/SHAFT contacts with flank normals (0,1,1)/sqrt2 and (0,-1,1)/sqrt2: "
                 "the axis must be along x, at y=0, z=30+10*sqrt2. Free: slide along x, spin. "
                 "Two components (axis along +x or -x).",
    },
    "examples/cylinder_on_table.rapt": {
        "exit": 0,
        "dof": {(0, "BENCH"): 0, (0, "ROLLER"): 4},
        "poses": {(0, "BENCH"): I},
        "conflict_lines": [],
        "notes": "FACE/SHAFT: axis horizontal at z=25; x, y, turn about z, spin are free.",
    },
    "examples/exact_slot.rapt": {
        "exit": 0,
        "dof": {(0, "FIXTURE"): 0, (0, "KEY"): 1},
        "poses": {(0, "FIXTURE"): I},
        "codes": ["redundant"],
        "conflict_lines": [],
        "notes": "Floor + one wall leave translation along x; the second wall (20 mm apart, "
                 "key 20 wide) is then implied: one of the wall AGAINSTs (lines 29, 30) is "
                 "reported redundant. KEY rotation is the identity, origin (t, 0, -15).",
    },
    "examples/washers_on_bolt.rapt": {
        "exit": 0,
        "dof": {(0, "BASE"): 0, (0, "WASHER1"): 1, (0, "WASHER2"): 1, (0, "NUT"): 1},
        "poses": {(0, "BASE"): I},
        "origins": {(0, "WASHER1"): [40.0, 25.0, 0.0], (0, "WASHER2"): [40.0, 25.0, 2.0],
                    (0, "NUT"): [40.0, 25.0, 4.5]},
        "conflict_lines": [],
        "notes": "COAXIAL (clearance bores) and FITS (the nut) chain onto the stud's axis "
                 "through (40,25); each body keeps its spin. Heights 0, 2, 4.5.",
    },
    "examples/drawer_slide.rapt": {
        "exit": 0,
        "dof": {**_all(range(3), "CABINET", 0), **_all(range(3), "DRAWER", 0)},
        "poses": {
            **_all(range(3), "CABINET", I),
            (0, "DRAWER"): _t(0.0, 20.0, 100.0),
            (1, "DRAWER"): _t(0.0, -280.0, 100.0),
            (2, "DRAWER"): _t(0.0, 20.0, 100.0),
        },
        "conflict_lines": [],
        "notes": "BACK (drawer y=480) against STOP (y=500): t_y=20. Pulled 300 along RAIL "
                 "(-y): t_y=-280. Pushed back by an unknown amount until BACK meets STOP.",
    },
    "examples/knob_twist.rapt": {
        "exit": 0,
        "dof": {**_all(range(3), "PANEL", 0), **_all(range(3), "KNOB", 0)},
        "poses": {
            **_all(range(3), "PANEL", I),
            (0, "KNOB"): _t(100.0, 60.0, 0.0),
            (1, "KNOB"): _rzm90(100.0, 60.0, 0.0),
            (2, "KNOB"): _rz90(100.0, 60.0, 0.0),
        },
        "conflict_lines": [],
        "notes": "BORE's axis points down (-z), so TWIST +90 is Rz(-90) about (100,60): the "
                 "pointer (+y) goes to +x. The unknown second twist ends with the pointer "
                 "along -x (LOWMARK), i.e. Rz(+90). PARLEL needs the same direction, so "
                 "each is unique.",
    },
    "examples/pin_against_wall.rapt": {
        "exit": 0,
        "dof": {(0, "PLATE"): 0, (0, "BLOCK"): 0},
        "poses": {(0, "PLATE"): I, (0, "BLOCK"): _t(0.0, 50.0, 10.0)},
        "branches": 2,
        "branch_poses": {(0, "BLOCK"): [_t(0.0, 50.0, 10.0), _rz180(10.0, 50.0, 10.0)]},
        "conflict_lines": [],
        "notes": "On the plate (z=10) only a turn about z is left; the pin (body +y) must be "
                 "parallel to the fence (x=0): turn 0 or 180 degrees. Pin axis at x=r=5: "
                 "t_x=0 (turn 0) or 10 (turn 180). Corner on the stop: t_y=50.",
    },
    "examples/four_bar.rapt": {
        "exit": 0,
        "dof": {(0, "BASE"): 0, (0, "CRANK"): 1, (0, "COUPLER"): 1, (0, "ROCKER"): 1},
        "poses": {(0, "BASE"): I},
        "branches": 2,
        "codes": ["redundant"],
        "branch_poses": {
            (0, "CRANK"): [I],
            (0, "COUPLER"): [I, _turn_about(6.0, 8.0, (30.0, 20.0), (_FB_M[0] - 6.0, _FB_M[1] - 8.0))],
            (0, "ROCKER"): [I, _turn_about(40.0, 0.0, (-4.0, 28.0), (_FB_M[0] - 40.0, _FB_M[1]))],
        },
        "conflict_lines": [],
        "notes": "Drawn assembled: branch 0 is every link at its declared frame. With the crank "
                 "held, the coupler (about (6, 8)) and rocker (about (40, 0)) meet at (36, 28) "
                 "or at its mirror image in the line from (6, 8) to (40, 0): the second "
                 "assembly mode. The loop keeps 1 dof (shared). A planar loop closes its "
                 "plane twice: one AGAINST is redundant.",
    },
    "examples/coplanar_align.rapt": {
        "exit": 0,
        "dof": {(0, "TABLE"): 0, (0, "A"): 0, (0, "B"): 0},
        "poses": {(0, "TABLE"): I, (0, "A"): _t(0.0, 140.0, 0.0), (0, "B"): _t(100.0, 140.0, 0.0)},
        "conflict_lines": [],
        "notes": "A: back (y=60) on the fence y=200, left on the stop x=0. B: left against "
                 "A's right end (x=100), front COPLANAR with A's front (y=140, normal -y).",
    },
    # ------------------------------------------------------------ hand-made tasks
    "tests/data/tasks/block_on_table.rapt": {
        "exit": 0,
        "dof": {(0, "TABLE"): 0, (0, "BLOCK"): 3},
        "poses": {(0, "TABLE"): I},
        "conflict_lines": [],
        "notes": "One face-face AGAINST leaves planar gliding (3).",
    },
    "tests/data/tasks/block_in_corner.rapt": {
        "exit": 0,
        "dof": {(0, "CORNER"): 0, (0, "BLOCK"): 0},
        "poses": {(0, "CORNER"): I, (0, "BLOCK"): _t(20.0, 15.0, 10.0)},
        "conflict_lines": [],
        "notes": "Three mutually perpendicular AGAINSTs; block frame at its centre "
                 "(half sizes 20, 15, 10).",
    },
    "tests/data/tasks/block_in_slot.rapt": {
        "exit": 0,
        "dof": {(0, "FIXTURE"): 0, (0, "BLOCK"): 1},
        "poses": {(0, "FIXTURE"): I},
        "codes": ["redundant"],
        "conflict_lines": [],
        "notes": "Slot 30 wide (x=10..40), block 30 wide: slides along y; rotation identity, "
                 "origin (10, t, 5). One wall contact is redundant.",
    },
    "tests/data/tasks/peg_in_hole_shoulder.rapt": {
        "exit": 0,
        "dof": {(0, "BLOCK"): 0, (0, "PEG"): 1},
        "poses": {(0, "BLOCK"): I},
        "origins": {(0, "PEG"): [30.0, 20.0, 10.0]},
        "conflict_lines": [],
        "notes": "FITS (2) and the shoulder AGAINST the top leave the spin. Features named "
                 "SHAFT and HOLE, as in the paper.",
    },
    "tests/data/tasks/peg_in_hole_no_shoulder.rapt": {
        "exit": 0,
        "dof": {(0, "BLOCK"): 0, (0, "PEG"): 2},
        "poses": {(0, "BLOCK"): I},
        "conflict_lines": [],
        "notes": "FITS alone: slide along and spin about the hole's axis.",
    },
    "tests/data/tasks/plate_on_two_pins.rapt": {
        "exit": 0,
        "dof": {(0, "BASE"): 0, (0, "PLATE"): 0},
        "poses": {(0, "BASE"): I, (0, "PLATE"): _rz180(110.0, 30.0, 0.0)},
        "conflict_lines": [],
        "notes": "HOLE1 (10,10) on PIN1 (100,20) and HOLE2 (90,10) on PIN2 (20,20): a half "
                 "turn, t = (110, 30, 0).",
    },
    "tests/data/tasks/gripper_pick_place.rapt": {
        "exit": 0,
        "dof": {**_all(range(7), "TABLE", 0), **_all(range(7), "CUBE", 0),
                **_all(range(7), "HAND", 0)},
        "poses": {
            **_all(range(7), "TABLE", I),
            **_all(range(3), "CUBE", _t(50.0, 50.0, 0.0)),
            (3, "CUBE"): _t(50.0, 50.0, 50.0),
            **_all(range(4, 7), "CUBE", _rz90(300.0, 0.0, 0.0)),
            (0, "HAND"): _t(0.0, -200.0, 250.0),
            (1, "HAND"): _t(70.0, 70.0, 40.0),
            (2, "HAND"): _t(70.0, 70.0, 40.0),
            (3, "HAND"): _t(70.0, 70.0, 90.0),
            (4, "HAND"): _rz90(280.0, 20.0, 40.0),
            (5, "HAND"): _rz90(280.0, 20.0, 40.0),
            (6, "HAND"): _t(0.0, -200.0, 250.0),
        },
        "conflict_lines": [],
        "notes": "Situations START, AT_CUBE, GRASPED, LIFTED, PLACED, RELEASED, PARKED. "
                 "FIX of two VERTEXes aligns the body axes too. In PLACED, LEFT (-x) against "
                 "BY (+y) and FRONT (-y) against BX (-x) turn the cube by +90 about z; the "
                 "hand follows: Rz(90) @ (20,20,40) + (300,0,0) = (280,20,40).",
    },
    "tests/data/tasks/cylinder_on_table.rapt": {
        "exit": 0,
        "dof": {(0, "TABLE"): 0, (0, "CYL"): 4},
        "poses": {(0, "TABLE"): I},
        "conflict_lines": [],
        "notes": "FACE/SHAFT leaves 4.",
    },
    "tests/data/tasks/cylinder_in_vgroove.rapt": {
        "exit": 0,
        "dof": {(0, "VEE"): 0, (0, "CYL"): 2},
        "poses": {(0, "VEE"): I},
        "conflict_lines": [],
        "notes": "Axis along y at x=0, z=10*sqrt2; slide and spin. The second AGAINST is "
                 "written FACE first (either order is allowed). Two components (+y / -y).",
    },
    "tests/data/tasks/vgroove_with_stop.rapt": {
        "exit": 0,
        "dof": {(0, "VEE"): 0, (0, "CYL"): 1},
        "poses": {(0, "VEE"): I},
        "origins": {(0, "CYL"): [0.0, 50.0, 10.0 * _S2]},
        "conflict_lines": [],
        "notes": "The end face (cyl z=50, normal along the axis) against the stop y=100 "
                 "(normal -y) fixes the axis direction to +y and the slide: spin only. The "
                 "cylinder's frame origin is on the axis at y=50.",
    },
    "tests/data/tasks/side_pin_wall.rapt": {
        "exit": 0,
        "dof": {(0, "ROOM"): 0, (0, "BLOCK"): 1},
        "poses": {(0, "ROOM"): I},
        "conflict_lines": [],
        "notes": "Pin along body +y must lie parallel to the wall x=0: turn 0 (origin x=0) "
                 "or 180 degrees (origin x=8); free translation along y. Two branches.",
    },
    "tests/data/tasks/fix_body.rapt": {
        "exit": 0,
        "dof": {(0, "BASE"): 0},
        "poses": {(0, "BASE"): I},
        "conflict_lines": [],
        "notes": "FIX / B alone: B's frame is the world frame.",
    },
    "tests/data/tasks/free_body.rapt": {
        "exit": 0,
        "dof": {(0, "TABLE"): 0, (0, "BOX"): 6},
        "poses": {(0, "TABLE"): I},
        "conflict_lines": [],
        "notes": "A body tied to nothing keeps 6.",
    },
    "tests/data/tasks/free_pair.rapt": {
        "exit": 0,
        "dof": {(0, "TABLE"): 0, (0, "BOX"): 6, (0, "LID"): 6, (0, "ARM"): 6, (0, "TOOL"): 6},
        "poses": {(0, "TABLE"): I},
        "conflict_lines": [],
        "notes": "LID against BOX and TOOL FIXed to ARM: relative positions only; neither "
                 "pair is tied to the world, so 6 each.",
    },
    "tests/data/tasks/no_fix.rapt": {
        "exit": 0,
        "dof": {(0, "BLOCK"): 6, (0, "PEG"): 6},
        "poses": {},
        "conflict_lines": [],
        "notes": "No body is FIXed to the world: everything has 6 (the peg keeps 1 relative "
                 "to the block, but dof is relative to the world).",
    },
    "tests/data/tasks/redundant_loop.rapt": {
        "exit": 0,
        "dof": {(0, "CORNER"): 0, (0, "BLOCK"): 0, (0, "LID"): 0},
        "poses": {(0, "CORNER"): I, (0, "BLOCK"): I, (0, "LID"): _t(0.0, 0.0, 20.0)},
        "codes": ["redundant"],
        "conflict_lines": [],
        "notes": "The lid is located on the block (AGAINST + two COPLANAR); its left face "
                 "then lies in the wall x=0 already, so the last AGAINST closes a consistent "
                 "loop CORNER-BLOCK-LID-CORNER and is redundant.",
    },
    "tests/data/tasks/redundant_repeat.rapt": {
        "exit": 0,
        "dof": {(0, "TABLE"): 0, (0, "BLOCK"): 3},
        "poses": {(0, "TABLE"): I},
        "codes": ["redundant"],
        "conflict_lines": [],
        "notes": "The same AGAINST twice (second written in the other order, line 12): one is "
                 "redundant.",
    },
    "tests/data/tasks/redundant_across_situations.rapt": {
        "exit": 0,
        "dof": {**_all(range(2), "CORNER", 0), **_all(range(2), "BLOCK", 0),
                **_all(range(2), "ARM", 6)},
        "poses": {**_all(range(2), "CORNER", I), **_all(range(2), "BLOCK", _t(20.0, 15.0, 10.0))},
        "codes": ["redundant"],
        "conflict_lines": [],
        "notes": "The block stays put while ARM moves (identity link), so the S1 AGAINST "
                 "(line 23) restates an S0 relation: redundant.",
    },
    "tests/data/tasks/later_constrains_earlier.rapt": {
        "exit": 0,
        "dof": {**_all(range(2), "CORNER", 0), **_all(range(2), "BLOCK", 0),
                **_all(range(2), "ARM", 6)},
        "poses": {**_all(range(2), "CORNER", I), **_all(range(2), "BLOCK", _t(20.0, 15.0, 10.0))},
        "conflict_lines": [],
        "notes": "The block is placed only in S1, but stays put across MOVE / ARM, so S0 has "
                 "the same position (dof 0 there too).",
    },
    "tests/data/tasks/fix_features_frames.rapt": {
        "exit": 0,
        "dof": {(0, "BASE"): 0, (0, "B"): 0, (0, "C"): 0, (0, "D"): 0},
        "poses": {
            (0, "BASE"): I,
            (0, "B"): [[0.0, 1.0, 0.0, 10.0], [0.0, 0.0, 1.0, 20.0], [1.0, 0.0, 0.0, 30.0],
                       [0.0, 0.0, 0.0, 1.0]],
            (0, "C"): _rzm90(10.0, 25.0, 30.0),
            (0, "D"): [[0.8, 0.0, -0.6, 10.0], [0.0, 1.0, 0.0, 20.0], [0.6, 0.0, 0.8, 30.0],
                       [0.0, 0.0, 0.0, 1.0]],
        },
        "conflict_lines": [],
        "notes": "body2world = G_frame @ inverse(F_frame). G: identity rotation at (10,20,30). "
                 "F (z=+x): x=(0,1,0), y=(0,0,1). H (REFDIR 0,1,0; origin (5,0,0)): x=(0,1,0), "
                 "y=(-1,0,0). K (z=(0.6,0,0.8)): x=(0.8,0,-0.6), y=(0,1,0).",
    },
    "tests/data/tasks/hinged_lid_twist.rapt": {
        "exit": 0,
        "dof": {**_all(range(2), "BOX", 0), **_all(range(2), "LID", 0)},
        "poses": {
            **_all(range(2), "BOX", I),
            (0, "LID"): _t(0.0, 0.0, 50.0),
            (1, "LID"): [[1.0, 0.0, 0.0, 0.0], [0.0, 0.0, 1.0, 100.0], [0.0, -1.0, 0.0, 150.0],
                         [0.0, 0.0, 0.0, 1.0]],
        },
        "conflict_lines": [],
        "notes": "TWIST +90 about the hinge line (through (0,100,50) along -x) is Rx(-90) "
                 "about that line: the lid's front edge (0,0,0) goes to (0,100,150), its top "
                 "normal to +y.",
    },
    "tests/data/tasks/grasp_chain.rapt": {
        "exit": 0,
        "dof": {**_all(range(7), "TABLE", 0), **_all(range(7), "TRAY", 0),
                **_all(range(7), "PART", 0), **_all(range(7), "HAND", 0)},
        "poses": {
            **_all(range(7), "TABLE", I),
            **_all(range(3), "TRAY", _t(100.0, 0.0, 0.0)),
            **_all(range(3), "PART", _t(110.0, 20.0, 5.0)),
            **_all(range(3), "HAND", _t(100.0, 0.0, 50.0)),
            (3, "TRAY"): _t(100.0, 0.0, 30.0),
            (3, "PART"): _t(110.0, 20.0, 35.0),
            (3, "HAND"): _t(100.0, 0.0, 80.0),
            **_all([4, 5], "TRAY", _rz90(100.0, 0.0, 30.0)),
            **_all([4, 5, 6], "PART", _rz90(80.0, 10.0, 35.0)),
            **_all([4, 5], "HAND", _rz90(100.0, 0.0, 80.0)),
            (6, "TRAY"): _rz90(100.0, 0.0, 50.0),
            (6, "HAND"): _rz90(100.0, 0.0, 100.0),
        },
        "conflict_lines": [],
        "notes": "GRASP / TRAY, PART then GRASP / HAND, TRAY: the lift written on the PART "
                 "(S2->S3, +30 z) moves all three; the TWIST of the HAND about its UP edge "
                 "(the vertical line through (100,0)) by +90 carries the part's (110,20) to "
                 "(80,10). After RELEASE / TRAY, PART the last lift (+20) leaves the part.",
    },
    "tests/data/tasks/inconsistent_fits_wall.rapt": {
        "exit": 1,
        "dof": {},
        "poses": {},
        "codes": ["inconsistent"],
        "conflict_lines": [15, 16],
        "notes": "FITS makes the shoulder normal point down (-z); AGAINST the wall needs it "
                 "along -x. Violation 90 degrees (pi/2 rad). FIX / TABLE (14) not needed.",
    },
    "tests/data/tasks/inconsistent_blind_hole.rapt": {
        "exit": 1,
        "dof": {},
        "poses": {},
        "codes": ["inconsistent"],
        "conflict_lines": [18, 19],
        "notes": "Shank 40 long, hole 30 deep: the shoulder AGAINST (18) and the end AGAINST "
                 "(19) need shoulder-to-end 40 = top-to-bottom 30. Violation 10 mm. The FITS "
                 "(17) agrees with either and is not in the minimal set.",
    },
    "tests/data/tasks/inconsistent_double_fix.rapt": {
        "exit": 1,
        "dof": {},
        "poses": {},
        "codes": ["inconsistent"],
        "conflict_lines": [11, 12, 13],
        "notes": "Both bodies FIXed to the world and to each other with a 10 mm offset; any "
                 "two of the three statements hold together. Violation 10 mm.",
    },
    "tests/data/tasks/amount_conflict.rapt": {
        "exit": 1,
        "dof": {},
        "poses": {},
        "codes": ["amount-conflict"],
        "conflict_lines": [33, 34, 35, 36, 37, 38, 40, 42, 44, 46],
        "notes": "The rack against HALF (x = 115) after moving W wants W = 15 (with its start, "
                 "33-35, and the move, 40); the pinion turned 2*W parallel to FORTY (40 degrees) "
                 "wants W = 20 (with its hinge and zero mark, 36-38, and the twist, 44): no value "
                 "of W satisfies both. Each demand names the statements of its own conflict.",
    },
    "tests/data/tasks/inconsistent_pin_spacing.rapt": {
        "exit": 1,
        "dof": {},
        "poses": {},
        "codes": ["inconsistent"],
        "conflict_lines": [16, 17],
        "notes": "Pins 80 apart, holes 81 apart: the two FITS cannot both hold (violation "
                 "1 mm). The AGAINST (18) and the FIX (15) are not needed for the conflict.",
    },
    "tests/data/tasks/inconsistent_drawer_return.rapt": {
        "exit": 1,
        "dof": {},
        "poses": {},
        "codes": ["inconsistent"],
        "conflict_lines": [19, 20, 21],
        "notes": "BACK against STOP in S0 (19), an exact 300 mm pull (20), BACK against STOP "
                 "again in S1 (21): violation 300 mm. The floor and wall AGAINSTs (17, 18) "
                 "and the FIX (16) are not needed.",
    },
}
