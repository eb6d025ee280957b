"""The words the parser knows: statement heads, definition kinds and the forms it quotes."""
from __future__ import annotations

from rapt.relations import ACTION_KEYWORDS, RELATION_KEYWORDS
from rapt.vocabulary import ActionKind, FeatureKind, RelationKind

# the statement words of the relation and action kinds, from their definitions (FIX / B and
# MOVE ..., PARLEL are told apart from FIX and MOVE by their arguments)
RELATION_HEADS: dict[str, RelationKind] = dict(RELATION_KEYWORDS)
ACTION_HEADS: dict[str, ActionKind] = dict(ACTION_KEYWORDS)
OTHER_HEADS = ("SITU", "TOOL", "TOLER", "TERBOD", "FINI")
ALL_HEADS = tuple(RELATION_HEADS) + tuple(ACTION_HEADS) + OTHER_HEADS
FEATURE_WORDS = {k.value: k for k in FeatureKind}
DEFINITION_WORDS = ("POINT", "VECTOR", "BODY", "ROBOT", "AMOUNT", "COPY") + tuple(FEATURE_WORDS)
# The built-in robot models (the robot library's tables: rapt.robot.builtin, tested equal).
ROBOT_MODELS = ("UR3E", "UR5E", "UR10E", "UR16E")
ROBOT_FORM = "NAME = ROBOT/ MODEL or 'file.urdf' [, TIP, 'link'] [, START, j1, ..., jn]"
TOOL_FORM = "TOOL / ROBOT, FEATURE OF BODY"
# the word that may follow a relation's two features (AGAINST and COPLANAR of two faces)
OFFSET_WORD = "OFFSET"

# The direction argument's name per feature kind, for messages.
DIRECTION_NAME = {
    FeatureKind.FACE: "normal",
    FeatureKind.SHAFT: "axis",
    FeatureKind.HOLE: "axis",
    FeatureKind.EDGE: "direction",
}
# The form of each feature declaration, quoted by messages.
FEATURE_FORMS = {
    FeatureKind.FACE: "FACE/ point, normal [, REFDIR, vector]",
    FeatureKind.SHAFT: "SHAFT/ point, axis, radius [, REFDIR, vector]",
    FeatureKind.HOLE: "HOLE/ point, axis, radius [, REFDIR, vector]",
    FeatureKind.EDGE: "EDGE/ point, direction [, REFDIR, vector]",
    FeatureKind.VERTEX: "VERTEX/ point",
}
