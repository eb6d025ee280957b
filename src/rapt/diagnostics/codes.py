"""The one registry of diagnostic codes and their message texts.

Each code is stable: tests, the JSON output and users rely on it. A message is a
`str.format` template filled with the keyword arguments given at the report.
"""
from __future__ import annotations

from enum import Enum


class Code(Enum):
    def __new__(cls, value: str, template: str) -> "Code":
        obj = object.__new__(cls)
        obj._value_ = value
        obj.template = template  # type: ignore[attr-defined]
        return obj

    def format(self, **args: object) -> str:
        template: str = self.template  # type: ignore[attr-defined]
        return template.format(**args) if args else template

    # --- lexical and syntax -------------------------------------------------
    SYNTAX = ("syntax-error", "{message}")
    MISSING_COMMA = ("missing-comma", "expected ',' between {what}")
    MISSING_OF = ("missing-of", "expected OF between the feature {feature} and its body")
    UNCLOSED_BODY = ("unclosed-body", "BODY {body} is not closed by TERBOD")
    STRAY_TERBOD = ("stray-terbod", "TERBOD without an open BODY block")
    NESTED_BODY = ("nested-body", "BODY {body} starts inside BODY {outer}; close {outer} with TERBOD first")
    FEATURE_OUTSIDE_BODY = ("feature-outside-body", "feature {feature} is declared outside a BODY block")
    STATEMENT_IN_BODY = ("statement-in-body", "{statement} is not allowed inside a BODY block (close it with TERBOD)")
    UNKNOWN_STATEMENT = ("unknown-statement", "unknown statement {word}{hint}")
    BAD_CHARACTER = ("bad-character", "unexpected character {char!r}")
    DANGLING_CONTINUATION = ("dangling-continuation", "the last line ends in '$' but no line follows")

    # --- names ---------------------------------------------------------------
    UNKNOWN_BODY = ("unknown-body", "unknown body {name}{hint}")
    UNKNOWN_FEATURE = ("unknown-feature", "body {body} has no feature {name}{hint}")
    UNKNOWN_NAME = ("unknown-name", "unknown {what} {name}{hint}")
    DUPLICATE_NAME = ("duplicate-name", "{what} {name} is already defined (line {line})")
    RESERVED_WORD = ("reserved-word", "{name} is a reserved word and cannot be used as a name")
    DUPLICATE_SITU = ("duplicate-situ", "situation {name} is already named (situation {index})")
    SITU_RENAMED = ("situ-renamed", "situation {index} is already named {name}")

    # --- values and kinds ----------------------------------------------------
    ZERO_VECTOR = ("zero-vector", "{what} must not be the zero vector")
    BAD_RADIUS = ("bad-radius", "radius must be > 0, got {value}")
    BAD_NUMBER = ("bad-number", "{value} is not a finite number")
    REFDIR_PARALLEL = ("refdir-parallel", "REFDIR of {feature} is parallel to its {axis}, so it fixes no x axis")
    REFDIR_ON_VERTEX = ("refdir-on-vertex", "REFDIR has no meaning on VERTEX {feature}: a VERTEX frame has the body's axes")
    BAD_FEATURE_KINDS = ("bad-feature-kinds", "{relation} does not accept {kind1} and {kind2}{hint}")
    RADIUS_MISMATCH = ("radius-mismatch", "FITS needs equal radii: {f1} has radius {r1}, {f2} has {r2}")
    SAME_BODY = ("same-body", "{relation} relates two features of the same body {body}")
    FOREIGN_FEATURE = ("foreign-feature", "{action} moves {body} but names feature {feature} of {owner}")
    ACTION_ON_WORLD = ("action-on-fixed", "{action} moves {body}, which is fixed to the world in this situation")
    GRASP_SELF = ("grasp-self", "{body} cannot grasp itself")
    GRASP_TWICE = ("grasp-twice", "{holder} already holds {part} (grasped at line {line})")
    GRASP_CYCLE = ("grasp-cycle", "GRASP / {holder}, {part} would make {part} carry its own holder")
    RELEASE_NOT_HELD = ("release-not-held", "RELEASE / {holder}, {part}: {holder} does not hold {part}")
    BAD_BRANCH = ("bad-branch", "{message}")

    # --- solving -------------------------------------------------------------
    INCONSISTENT = ("inconsistent", "these relations cannot all hold: {message}")
    REDUNDANT = ("redundant", "{statement} is redundant: the other relations already imply it")
    UNRESOLVED = ("unresolved", "{message}")
    NOT_CONVERGED = ("not-converged", "{message}")
    MULTIPLE_SOLUTIONS = ("multiple-solutions", "{message}")

    # --- the command line ----------------------------------------------------
    FILE_ERROR = ("file-error", "cannot read {path}: {reason}")
    INTERNAL = ("internal-error", "internal error: {message}")
