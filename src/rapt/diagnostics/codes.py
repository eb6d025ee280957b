"""The one registry of diagnostic codes and message texts.

A `Code` is what a diagnostic is about; each means one thing, and is stable: tests, the
JSON output and users rely on it. A `Message` is a `str.format` template and the code it
is reported under; several messages may share a code (many say `syntax-error`). A `Text`
is message text without a code of its own: a note, a hint appended to a message.

A call site names the message and gives its fields, never writes text itself:

    diags.error(msg.MISSING_COMMA, span, what="the point and the normal")

>>> MISSING_COMMA.format(what="x and y"), MISSING_COMMA.code.value
("expected ',' between x and y", 'missing-comma')
"""
from __future__ import annotations

import functools
import string
from enum import Enum

from rapt.records import record


class Code(Enum):
    # --- the file and the lexer ------------------------------------------------
    NOT_TEXT = "not-text"
    BAD_CHARACTER = "bad-character"
    BAD_NUMBER = "bad-number"
    DANGLING_CONTINUATION = "dangling-continuation"
    UNCLOSED_STRING = "unclosed-string"
    # --- syntax -------------------------------------------------------------------
    SYNTAX = "syntax-error"
    MISSING_COMMA = "missing-comma"
    MISSING_OF = "missing-of"
    UNCLOSED_BODY = "unclosed-body"
    STRAY_TERBOD = "stray-terbod"
    NESTED_BODY = "nested-body"
    FEATURE_OUTSIDE_BODY = "feature-outside-body"
    STATEMENT_IN_BODY = "statement-in-body"
    UNKNOWN_STATEMENT = "unknown-statement"
    RESERVED_WORD = "reserved-word"
    # --- names --------------------------------------------------------------------
    UNKNOWN_BODY = "unknown-body"
    UNKNOWN_FEATURE = "unknown-feature"
    UNKNOWN_NAME = "unknown-name"
    DUPLICATE_NAME = "duplicate-name"
    CIRCULAR_DEFINITION = "circular-definition"
    DUPLICATE_SITU = "duplicate-situ"
    SITU_RENAMED = "situ-renamed"
    # --- values and kinds -----------------------------------------------------------
    ZERO_VECTOR = "zero-vector"
    BAD_RADIUS = "bad-radius"
    REFDIR_PARALLEL = "refdir-parallel"
    REFDIR_ON_VERTEX = "refdir-on-vertex"
    BAD_FEATURE_KINDS = "bad-feature-kinds"
    RADIUS_MISMATCH = "radius-mismatch"
    SAME_BODY = "same-body"
    FOREIGN_FEATURE = "foreign-feature"
    ACTION_ON_WORLD = "action-on-fixed"
    GRASP_SELF = "grasp-self"
    GRASP_TWICE = "grasp-twice"
    GRASP_CYCLE = "grasp-cycle"
    RELEASE_NOT_HELD = "release-not-held"
    # --- robots -----------------------------------------------------------------------
    UNKNOWN_ROBOT = "unknown-robot"
    EMPTY_STRING = "empty-string"
    NOT_A_ROBOT = "not-a-robot"
    DUPLICATE_TOOL = "duplicate-tool"
    ROBOT_MODEL = "robot-model"
    BAD_START = "bad-start"
    UNREACHABLE = "unreachable"
    CONFIGURATION_CHANGE = "configuration-change"
    STRAIGHT_MOVE = "straight-move"
    ROBOT_FREEDOM = "robot-freedom"
    NO_TOOL = "no-tool"
    ROBOT_NOT_PLACED = "robot-not-placed"
    # --- version 2: tolerance, amounts, offsets, parts, copies --------------------------
    DUPLICATE_TOLER = "duplicate-toler"
    TOLER_LATE = "toler-late"
    BAD_TOLERANCE = "bad-tolerance"
    UNKNOWN_AMOUNT = "unknown-amount"
    NOT_AN_AMOUNT = "not-an-amount"
    OFFSET_KINDS = "offset-kinds"
    DUPLICATE_PART = "duplicate-part"
    COPY_ROBOT = "copy-robot"
    # --- solving --------------------------------------------------------------------
    INCONSISTENT = "inconsistent"
    MISFIT = "misfit"
    NO_SOLUTION_FOUND = "no-solution-found"
    SINGULAR = "singular"
    REDUNDANT = "redundant"
    UNRESOLVED = "unresolved"
    NOT_CONVERGED = "not-converged"
    MULTIPLE_SOLUTIONS = "multiple-solutions"
    AMOUNT_CONFLICT = "amount-conflict"
    AMOUNT_UNSUPPORTED = "amount-unsupported"
    # --- the command line -------------------------------------------------------------
    BAD_BRANCH = "bad-branch"
    BAD_OPTION = "bad-option"
    FILE_ERROR = "file-error"
    INTERNAL = "internal-error"


# Registered and documented, not reported by this version: no message yet.
# copy-robot: COPY/ of a robot, reported once ROBOT/ is part of the language.
RESERVED_CODES = frozenset({Code.ACTION_ON_WORLD, Code.NOT_CONVERGED, Code.MULTIPLE_SOLUTIONS})


@functools.lru_cache(maxsize=None)
def _fields(template: str) -> frozenset[str]:
    names = {f.split(".")[0].split("[")[0] for _, f, _, _ in string.Formatter().parse(template) if f is not None}
    if "" in names:
        raise ValueError(f"a positional field in {template!r}: name every field")
    return frozenset(names)


@record(frozen=True, slots=True)
class Text:
    """Message text with no code: a note, or a hint appended to a message."""

    template: str

    def format(self, **args: object) -> str:
        return self.template.format(**args) if args else self.template

    @property
    def fields(self) -> frozenset[str]:
        """The names the template needs."""
        return _fields(self.template)


@record(frozen=True, slots=True)
class Message:
    """A diagnostic's text, a `str.format` template, and the code it is reported under."""

    template: str
    code: Code

    def format(self, **args: object) -> str:
        """The text; an argument the template does not name is a mistake at the call site
        (a keyword meant for the reporter, such as ``notes``, passed to ``error``)."""
        if not args:
            return self.template
        if not args.keys() <= _fields(self.template):
            raise TypeError(f"{sorted(args.keys() - _fields(self.template))} not in {self.template!r}")
        return self.template.format(**args)

    @property
    def fields(self) -> frozenset[str]:
        """The names the template needs."""
        return _fields(self.template)


C = Code

# --- the file and the lexer ------------------------------------------------------------
NOT_TEXT = Message("this is not a RAPT program: {reason}; RAPT reads UTF-8 text", C.NOT_TEXT)
BAD_CHARACTER = Message("unexpected character {char!r}", C.BAD_CHARACTER)
BAD_CHARACTERS = Message("unexpected characters {chars!r}", C.BAD_CHARACTER)
BAD_NUMBER = Message("{value} is not a finite number", C.BAD_NUMBER)
DANGLING_CONTINUATION = Message("the last line ends in '$' but no line follows", C.DANGLING_CONTINUATION)
UNCLOSED_STRING = Message("this string has no closing quote on its line (a string is '...' on one line)",
                          C.UNCLOSED_STRING)
# the reasons of NOT_TEXT
WIDE_ENCODING = Text("it is {encoding} text")
BINARY_NUL = Text("it contains NUL characters, as binary data does")
BINARY_UNDECODABLE = Text("most of its first {size} characters are not UTF-8 text")

# --- syntax: each names what was expected where ------------------------------------------
EXPECTED = Message("expected {what}, found {found}", C.SYNTAX)
EXPECTED_VECTOR = Message("expected {what} (a name or three numbers), found {found}", C.SYNTAX)
EXPECTED_COORDINATE = Message("expected the {axis} coordinate of {what}, found {found}", C.SYNTAX)
EXPECTED_COMMA = Message("expected ',' between {what}, found {found}", C.SYNTAX)
EXPECTED_SLASH = Message("expected '/' after {head}, found {found}", C.SYNTAX)
EXPECTED_FEATURE_REF = Message("expected {what} (FEATURE OF BODY), found {found}", C.SYNTAX)
EXPECTED_BODY_AFTER_OF = Message("expected the body after OF (in {feature} OF BODY), found {found}", C.SYNTAX)
EXPECTED_OF = Message("expected OF after the feature {feature}, found {found}: "
                      "name the body it belongs to, as in {feature} OF BODY", C.SYNTAX)
EXPECTED_DEFINITION_KIND = Message("expected POINT, VECTOR, BODY, AMOUNT, COPY or a feature kind after '=', "
                                   "found {found}",
                                   C.SYNTAX)
EXPECTED_REFDIR = Message("expected REFDIR or the end of the statement ({form}), found {found}", C.SYNTAX)
EXPECTED_PARLEL = Message("expected PARLEL ({form}), found {found}", C.SYNTAX)
EXPECTED_EQUALS = Message("expected '=' between {name} and {kind}", C.SYNTAX)
EXPECTED_COMMA_OR_END = Message("unexpected {found}: expected ',' or the end of the statement", C.SYNTAX)
AFTER_THE_END = Message("unexpected {found} after the end of the statement; the form is {form}", C.SYNTAX)
THREE_COORDINATES = Message("{what} needs three coordinates x, y, z", C.SYNTAX)
VERTEX_TAKES_A_POINT = Message("a VERTEX takes only a point: {form}", C.SYNTAX)
NEEDS_DIRECTION = Message("{kind} needs its {direction} after the point: {form}", C.SYNTAX)
NEEDS_RADIUS = Message("a {kind} needs a radius after its axis: {form}", C.SYNTAX)
NO_RADIUS = Message("unexpected number: a {kind} has no radius; the form is {form}", C.SYNTAX)
FIX_FORMS = Message("FIX takes one body (FIX / B) or two features (FIX / F1 OF B1, F2 OF B2)", C.SYNTAX)
EXPECTED_AMOUNT = Message("expected {what} (a number, or an amount use such as W, -W, 2*W + 3), found {found}",
                          C.SYNTAX)
EXPECTED_AMOUNT_NAME = Message("expected the amount's name after {number} *, as in {number}*W, found {found}",
                               C.SYNTAX)
EXPECTED_AMOUNT_OFFSET = Message("expected a number after {name} {sign}, as in {name} {sign} 3, found {found}",
                                 C.SYNTAX)
EXPECTED_STAR = Message("expected '*' between {number} and {name}: a multiple of an amount is written {number}*{name}",
                        C.SYNTAX)
EXPECTED_OFFSET = Message("expected OFFSET after the two features ({form}), found {found}", C.SYNTAX)
STATEMENT_STARTS_WITH_A_WORD = Message("a statement starts with a word, not {found}", C.SYNTAX)
DEFINITION_NEEDS_A_NAME = Message("a {kind} needs a name: NAME = {kind}/ ...", C.SYNTAX)
MISSING_COMMA = Message("expected ',' between {what}", C.MISSING_COMMA)
MISSING_OF = Message("expected OF between the feature {feature} and its body", C.MISSING_OF)
UNCLOSED_BODY = Message("BODY {body} is not closed by TERBOD", C.UNCLOSED_BODY)
STRAY_TERBOD = Message("TERBOD without an open BODY block", C.STRAY_TERBOD)
NESTED_BODY = Message("BODY {body} starts inside BODY {outer}; close {outer} with TERBOD first", C.NESTED_BODY)
FEATURE_OUTSIDE_BODY = Message("feature {feature} is declared outside a BODY block", C.FEATURE_OUTSIDE_BODY)
STATEMENT_IN_BODY = Message("{statement} is not allowed inside a BODY block (close it with TERBOD)",
                            C.STATEMENT_IN_BODY)
UNKNOWN_STATEMENT = Message("unknown statement {word}{hint}", C.UNKNOWN_STATEMENT)
RESERVED_WORD = Message("{name} is a reserved word and cannot be used as a name", C.RESERVED_WORD)

# --- names ---------------------------------------------------------------------------------
UNKNOWN_BODY = Message("unknown body {name}{hint}", C.UNKNOWN_BODY)
UNKNOWN_FEATURE = Message("body {body} has no feature {name}{hint}", C.UNKNOWN_FEATURE)
UNKNOWN_NAME = Message("unknown {what} {name}{hint}", C.UNKNOWN_NAME)
DUPLICATE_NAME = Message("{what} {name} is already defined (line {line})", C.DUPLICATE_NAME)
CIRCULAR_DEFINITION = Message("{name} is defined in terms of itself", C.CIRCULAR_DEFINITION)
DUPLICATE_SITU = Message("situation {name} is already named (situation {index})", C.DUPLICATE_SITU)
SITU_RENAMED = Message("situation {index} is already named {name}", C.SITU_RENAMED)
# hints: appended to the message they complete
DID_YOU_MEAN = Text("; did you mean {name}?")
NOT_A_VECTOR = Text("; {name} is {what}, not a point or vector")   # what: "a body", "an amount"
NOT_A_BODY = Text("; {name} is {what}, not a body")
ACCEPTED_KINDS = Text(" ({kinds})")
# what a relation takes (filled from rapt.relations' table by model.build)
TAKES_PAIR = Text("{relation} takes a {first} and a {others}")
TAKES_SAME = Text("{relation} takes two {kind}s")
TAKES_TWO = Text("{relation} takes two of {kinds}")
TAKES_ANY = Text("{relation} takes any two features")
# notes
FIRST_DEFINED_AS = Text("{name} is first defined here, as {what}")   # what: "a point", "an amount"
FIRST_DEFINED = Text("{name} is first defined here")
GRASPED_HERE = Text("grasped here")

# --- values and kinds ----------------------------------------------------------------------
ZERO_VECTOR = Message("{what} must not be the zero vector", C.ZERO_VECTOR)
BAD_RADIUS = Message("radius must be > 0, got {value}", C.BAD_RADIUS)
REFDIR_PARALLEL = Message("REFDIR of {feature} is parallel to its {axis}, so it fixes no x axis", C.REFDIR_PARALLEL)
REFDIR_ON_VERTEX = Message("REFDIR has no meaning on VERTEX {feature}: a VERTEX frame has the body's axes",
                           C.REFDIR_ON_VERTEX)
BAD_FEATURE_KINDS = Message("{relation} does not accept {kind1} and {kind2}{hint}", C.BAD_FEATURE_KINDS)
RADIUS_MISMATCH = Message("FITS needs equal radii: {f1} has radius {r1}, {f2} has {r2}", C.RADIUS_MISMATCH)
SAME_BODY = Message("{relation} relates two features of the same body {body}", C.SAME_BODY)
FOREIGN_FEATURE = Message("{action} moves {body} but names feature {feature} of {owner}", C.FOREIGN_FEATURE)
GRASP_SELF = Message("{body} cannot grasp itself", C.GRASP_SELF)
GRASP_TWICE = Message("{holder} already holds {part} (grasped at line {line})", C.GRASP_TWICE)
GRASP_CYCLE = Message("GRASP / {holder}, {part} would make {part} carry its own holder", C.GRASP_CYCLE)
RELEASE_NOT_HELD = Message("RELEASE / {holder}, {part}: {holder} does not hold {part}", C.RELEASE_NOT_HELD)

# --- robots: ROBOT/ and TOOL in the front end --------------------------------------------------
EXPECTED_ROBOT_MODEL = Message("expected a built-in model ({models}) or a URDF file as a string ('arm.urdf'), "
                               "found {found}", C.SYNTAX)
EXPECTED_ROBOT_OPTION = Message("expected TIP or START ({form}), found {found}", C.SYNTAX)
EXPECTED_STRING = Message("expected {what} as a string in quotes ('...'), found {found}", C.SYNTAX)
ROBOT_OPTION_TWICE = Message("{option} is given twice; the form is {form}", C.SYNTAX)
UNKNOWN_ROBOT = Message("unknown robot model {name}{hint} (the built-in models are {models}; a URDF file is "
                        "named as a string, 'arm.urdf')", C.UNKNOWN_ROBOT)
EMPTY_STRING = Message("{what} is an empty string", C.EMPTY_STRING)
TIP_ON_BUILTIN = Message("TIP names the flange link of a URDF file; the built-in {model}'s flange is its DH "
                         "frame 6 (tool0)", C.ROBOT_MODEL)
UNKNOWN_ROBOT_NAME = Message("unknown robot {name}{hint}", C.UNKNOWN_BODY)
NOT_A_ROBOT = Message("{name} is a {what}, not a robot: TOOL / ROBOT, FEATURE OF BODY names a ROBOT/ first",
                      C.NOT_A_ROBOT)
TOOL_ON_ROBOT = Message("TOOL / {robot}, ... names a feature of {robot} itself; the tool is another body, "
                        "mounted on the flange", C.SAME_BODY)
DUPLICATE_TOOL = Message("robot {robot} already has a TOOL (line {line}): one TOOL per robot", C.DUPLICATE_TOOL)
FIRST_TOOL = Text("the TOOL of {robot} is first given here")
# --- robots: the robot stage ------------------------------------------------------------------
ROBOT_MODEL = Message("cannot use this robot model: {reason}", C.ROBOT_MODEL)
START_COUNT = Message("START gives {given} joint values, but {model} has {count} joints ({names})", C.BAD_START)
START_PAST_LIMIT = Message("START puts joint {joint} at {value} {unit}, outside its limits ({lower} to {upper} "
                           "{unit})", C.BAD_START)
UNREACHABLE = Message("{robot} cannot put its flange where situation {index} ({name}) needs it: {how}",
                      C.UNREACHABLE)
UNREACHABLE_IN_FREEDOM = Message("{robot} cannot put its flange where situation {index} ({name}) needs it, "
                                 "anywhere within the freedom {body} keeps ({freedom}): {how}", C.UNREACHABLE)
UNREACHABLE_STRAIGHT = Message("the straight move to situation {index} ({name}) leaves {robot}'s reach "
                               "{percent}% of the way: {how}", C.UNREACHABLE)
# the {how} of UNREACHABLE
OUT_OF_REACH_BY = Text("{distance} mm out of reach")
PAST_LIMIT_BY = Text("joint {joint} would be {amount} {unit} past its limit")
BELOW_FLOOR_BY = Text("every solution puts the arm {distance} mm below its mounting plane (z = 0 of its base)")
CONFIGURATION_CHANGE = Message("{robot} must change configuration between situation {before} ({before_name}) "
                               "and situation {after} ({after_name}): {parts} ({was} to {now})",
                               C.CONFIGURATION_CHANGE)
STRAIGHT_MOVE_CHANGE = Message("the straight move to situation {index} ({name}) cannot keep {robot} in one "
                               "configuration: the {parts} must change {percent}% of the way; a controller "
                               "refuses such a movel", C.STRAIGHT_MOVE)
STRAIGHT_MOVE_SINGULAR = Message("the straight move to situation {index} ({name}) takes {robot} through a "
                                 "singularity {percent}% of the way (its joints jump); a controller refuses "
                                 "such a movel", C.STRAIGHT_MOVE)
FREEDOM_TOO_LARGE = Message("{body}, on {robot}'s flange, keeps {dof} degrees of freedom in situation {index} "
                            "({name}); rapt chooses within at most 2, so the solved pose is used",
                            C.ROBOT_FREEDOM)
FREEDOM_NOT_FOLLOWED = Message("the freedom {body} keeps in situation {index} ({name}) is known only to first "
                               "order, so rapt cannot choose within it exactly: the solved pose is used",
                               C.ROBOT_FREEDOM)
NO_TOOL = Message("robot {robot} has no TOOL: no joints are computed for it", C.NO_TOOL)
ROBOT_NOT_PLACED = Message("robot {robot} keeps {dof} degrees of freedom in situation {index} ({name}): its base "
                           "is taken where the solution puts it; place it with FIX / BASE OF {robot}, ...",
                           C.ROBOT_NOT_PLACED)
TOOL_NOT_SOLVED = Message("the position of {body} in situation {index} ({name}) is not solved, so no joints are "
                          "computed for {robot}", C.ROBOT_NOT_PLACED)
# --- version 2: tolerance, amounts, offsets, parts, copies ----------------------------------
DUPLICATE_TOLER = Message("a program has one TOLER/ statement; the first is at line {line}", C.DUPLICATE_TOLER)
TOLER_LATE = Message("TOLER/ must come before the first relation (line {line})", C.TOLER_LATE)
BAD_TOLERANCE = Message("a tolerance must be > 0, got {value}", C.BAD_TOLERANCE)
UNKNOWN_AMOUNT = Message("unknown amount {name}{hint}", C.UNKNOWN_AMOUNT)
NOT_AN_AMOUNT = Message("{name} is {what}, not an amount (an amount is declared NAME = AMOUNT/ [value])",
                        C.NOT_AN_AMOUNT)
OFFSET_KINDS = Message("OFFSET is taken by AGAINST and COPLANAR of two faces, not by {relation} of {kind1} and {kind2}",
                       C.OFFSET_KINDS)
DUPLICATE_PART = Message("{action} names {part} twice", C.DUPLICATE_PART)
COPY_ROBOT = Message("{name} = COPY/ {robot} copies a robot; a second arm is its own ROBOT/ statement",
                     C.COPY_ROBOT)
# notes
FIRST_TOLER = Text("the first TOLER/ is here")
FIRST_RELATION = Text("the first relation is here")

# --- solving (reduce/, solve/): the texts their call sites write today ------------------------
INCONSISTENT = Message("these relations cannot all hold: {what}; violated by {size} (statements on lines {lines})"
                       "{hint}", C.INCONSISTENT)
# the {hint} of INCONSISTENT: for a violation small enough to be rounding in a drawing
TOLERANCE_WOULD_ACCEPT = Text("; within a tolerance it is solved as a best fit: TOLER/ {length} (or --tolerance "
                              "{length}) would accept it")
TOLERANCE_WOULD_ACCEPT_ANGLE = Text("; within a tolerance it is solved as a best fit: TOLER/ {length}, {angle} "
                                    "would accept it")
MISFIT = Message("{count} relations hold only within the tolerance (solved as a best fit): the largest misfit is "
                 "{size}, at line {line} (statements on lines {lines})", C.MISFIT)
INCONSISTENT_NUMERIC = Message("these relations cannot all hold: no position satisfies them all "
                               "(least violation {size}); statements on lines {lines}", C.INCONSISTENT)
NO_SOLUTION_FOUND = Message("no position found that satisfies them all (least violation {size}); statements on "
                            "lines {lines}; the relations may still be consistent: the numeric search failed, it "
                            "proved nothing", C.NO_SOLUTION_FOUND)
SINGULAR = Message("{bodies} {are} at a singular position (a toggle or dead centre): the relations hold, "
                   "but to first order they allow motions that no finite motion follows", C.SINGULAR)
REDUNDANT_AT_SOLUTION = Message("{statement} is redundant: at the solution its rows add no rank to the others",
                                C.REDUNDANT)
# the {what} of INCONSISTENT
CANNOT_BE_RELATED = Text("{a} and {b} cannot be related as stated")
CANNOT_SATISFY_ITSELF = Text("{node} cannot satisfy its own relation")
CYCLE_CANNOT_CLOSE = Text("the cycle through {a} and {b} cannot close")
# the {size} of INCONSISTENT_NUMERIC
LEAST_VIOLATION_AT = Text("{size} at line {line}")   # size: diagnostics.figures.violation_text
INVOLVED = Text("involved: {statement}")
# figures with their units (rapt.diagnostics.figures)
LENGTH = Text("{value} mm")
ANGLE = Text("{value} deg")
HALF_TURN_HINT = Text(", a half turn: an axis or normal may be written the wrong way round")
REDUNDANT = Message("{statement} is redundant: the other relations already imply it", C.REDUNDANT)
NOT_SOLVED_WITHOUT_NUMERIC = Message("not solved: {count} statement(s) of the residue need the numeric back end, "
                                     "which --no-numeric turned off", C.UNRESOLVED)
# the residue, in words (JSON "residue", text "not solved (residue)")
RESIDUE_AFTER_SYMBOLIC = Text("line {line}: {statement} does not hold after the symbolic stage (off by {size})")
RESIDUE_NOT_A_COSET = Text("line {line}: {statement} is not a coset relation (needs the numeric back end)")
UNRESOLVED_AFTER_SYMBOLIC = Message("{statement} does not hold after the symbolic stage (off by {size}); not solved",
                                    C.UNRESOLVED)
AMOUNT_CONFLICT = Message("no value of {names} satisfies every statement that uses it: {wants} (the best leaves "
                          "a violation of {size})", C.AMOUNT_CONFLICT)
AMOUNT_NUMERIC = Message("{names} cannot be solved for here: the statements that decide it are solved by the "
                         "numeric back end (lines {lines}), which is turned off; give it a value "
                         "(NAME = AMOUNT/ value)", C.AMOUNT_UNSUPPORTED)
AMOUNT_NOT_FOUND = Message("no value of {names} was found at which the numeric back end solves the statements of "
                           "lines {lines} (the best leaves a violation of {size}); its search finding none proves "
                           "no conflict: give it a value (NAME = AMOUNT/ value)", C.AMOUNT_UNSUPPORTED)
AMOUNT_DEMAND = Text("{name} is {value} by lines {lines}")
AMOUNT_DEMAND_MORE = Text("{value} by lines {lines}")
AMOUNT_NO_DEMAND = Text("no value makes the conflict vanish")
AMOUNT_OUT_OF_RANGE = Text("no finite size: the values it would need put an offset, distance or angle beyond 1e12")
UNRESOLVED_NOT_A_COSET = Message("{statement} is not a coset relation; left to the numeric back end, not solved",
                                 C.UNRESOLVED)

# --- the command line --------------------------------------------------------------------------
NO_SUCH_BRANCH = Message("--branch {branch}: there is 1 branch (0..0)", C.BAD_BRANCH)
NO_SUCH_BRANCHES = Message("--branch {branch}: there are {count} branches (0..{last})", C.BAD_BRANCH)
NO_SUCH_NUMBERED_BRANCH = Message("--branch {branch}: there are {count} branches, of which the nearest {numbered} "
                                  "are numbered (0..{last})", C.BAD_BRANCH)
TOLERANCE_OPTION = Message("--tolerance must be a length in mm greater than 0, got {value}", C.BAD_OPTION)
MAX_CYCLE_TOO_SMALL = Message("--max-cycle must be {least} or more ({least}: no cycle is chained), got {value}",
                              C.BAD_OPTION)
EXPLAIN_UNKNOWN = Message("--explain {name}: the program has no body {name}{hint}", C.BAD_OPTION)
VIEW_NEEDS_EXTRA = Message("rapt view --format {fmt} needs {module}, from the 'view' extra: "
                           "pip install 'rapt-assembly[view]'", C.BAD_OPTION)
VIEW_STDIN_NEEDS_OUTPUT = Message("rapt view reads standard input only with -o OUT", C.BAD_OPTION)
VIEW_NO_SUCH_SITUATION = Message("--situation {given}: no such situation (the program has {count}: 0..{last}, "
                                 "or by name {names})", C.BAD_OPTION)
NO_COMMAND = Message("a command is required (check, solve, view or program); see rapt --help", C.BAD_OPTION)
PROGRAM_NO_ROBOT = Message("{path} has no robot (NAME = ROBOT/ ...): there is no robot program to write",
                           C.BAD_OPTION)
PROGRAM_WHICH_ROBOT = Message("{path} has {count} robots ({names}): name one with --robot", C.BAD_OPTION)
PROGRAM_UNKNOWN_ROBOT = Message("--robot {name}: the program has no robot {name}{hint}", C.BAD_OPTION)
PROGRAM_NO_TOOL = Message("robot {robot} has no TOOL, so it has no moves: there is no program to write",
                          C.BAD_OPTION)
FILE_ERROR = Message("cannot read {path}: {reason}", C.FILE_ERROR)
FILE_WRITE_ERROR = Message("cannot write {path}: {reason}", C.FILE_ERROR)
INTERNAL = Message("internal error: {message}", C.INTERNAL)
# the closing line of a text rendering cut short (see rapt.diagnostics.render)
NOT_SHOWN = Text("{count} more not shown (errors: {errors}, warnings: {warnings}); the first {shown} are above")

del C

def message_of(what: "Message | Code") -> Message:
    """The message to report: a registered Message (a bare Code has no text of its own)."""
    if isinstance(what, Message):
        return what
    raise TypeError(f"report a Message, not the code {what!r}: the registry names every message")


def messages() -> dict[str, Message]:
    """Every registered message by its constant's name."""
    return {name: value for name, value in globals().items() if type(value) is Message}


def texts() -> dict[str, Text]:
    """Every registered note and hint text by its constant's name."""
    return {name: value for name, value in globals().items() if type(value) is Text}
