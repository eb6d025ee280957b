"""`rapt.records.record` against its reference, `dataclasses.dataclass`: classes of every
shape rapt uses, built both ways, behave alike (signature, repr, equality, hash,
frozenness, copies, pickling, `replace`, `fields`, inheritance, __post_init__); and every
record class of rapt itself is a dataclass with the methods dataclass would give it."""
from __future__ import annotations

import copy
import dataclasses
import importlib
import inspect
import pickle
import pkgutil
from typing import Any

import numpy as np
import pytest

import rapt
from rapt.records import PLAIN, record

SHAPES: list[dict[str, bool]] = [
    {}, {"frozen": True}, {"frozen": True, "slots": True}, {"slots": True}, {"eq": False},
    {"frozen": True, "eq": False}, {"frozen": True, "eq": False, "slots": True}, {"eq": False, "slots": True},
    {"slots": True, "unsafe_hash": True}, {"unsafe_hash": True}, {"repr": False}, {"frozen": True, "init": False},
]


def _pair(make: Any, **params: bool) -> tuple[type, type]:
    """The same class body decorated by `dataclass` and by `record`, each made a global of
    this module under a name of its own (so that pickle finds it)."""
    out = []
    for side, deco in (("plain", dataclasses.dataclass(**params)), ("fast", record(**params))):
        cls = make(deco)
        name = f"{cls.__name__}_{side}_{len(_MADE)}"
        cls.__name__ = cls.__qualname__ = name
        globals()[name] = cls
        _MADE.append(name)
        out.append(cls)
    return out[0], out[1]


_MADE: list[str] = []


def _part(deco: Any, doc: str | None) -> type:
    """The test class, with the docstring `doc` or none, decorated by `deco`."""
    ns: dict[str, Any] = {
        "__annotations__": {"name": "str", "size": "float", "tags": "list[str]", "note": "str", "cached": "int"},
        "size": 1.5,
        "tags": dataclasses.field(default_factory=list, hash=False),
        "note": dataclasses.field(default="", repr=False, compare=False),
        "cached": dataclasses.field(default=0, init=False, repr=False, compare=False),
        "__module__": __name__,
    }
    if doc is not None:
        ns["__doc__"] = doc
    return deco(type("Part", (), ns))  # type: ignore[no-any-return]


def _body(deco: Any) -> type:
    return _part(deco, "A part.")


def _bare(deco: Any) -> type:
    return _part(deco, None)


def _instances(cls: type, init: bool) -> tuple[Any, Any, Any]:
    if not init:
        objs = [object.__new__(cls) for _ in range(3)]
        for o, (n, t) in zip(objs, (("a", ["x"]), ("a", ["x"]), ("b", []))):
            for f, v in (("name", n), ("size", 1.5), ("tags", t), ("note", ""), ("cached", 0)):
                object.__setattr__(o, f, v)
        return objs[0], objs[1], objs[2]
    return cls("a", tags=["x"]), cls("a", tags=["x"], note="other"), cls("b", 2.0)


def _named(text: str, cls: type) -> str:
    return text.replace(cls.__qualname__, "Part")


def _behaviour(cls: type, params: dict[str, bool]) -> dict[str, Any]:
    init = params.get("init", True)
    a, a2, b = _instances(cls, init)
    out: dict[str, Any] = {
        "fields": [(f.name, f.init, f.repr, f.compare) for f in dataclasses.fields(cls)],
        "match_args": getattr(cls, "__match_args__", None),
        "repr": _named(repr(a), cls) if params.get("repr", True) else None,
        "eq": (a == a2, a == b, a != a2, a == "a"),
        "hashable": cls.__hash__ is not None,
        "slots": hasattr(cls, "__slots__"),
        "is_dataclass": dataclasses.is_dataclass(cls),
        "doc": _named(cls.__doc__ or "", cls),
        "params": {k: getattr(cls.__dataclass_params__, k)  # type: ignore[attr-defined]
                   for k in ("init", "repr", "eq", "unsafe_hash", "frozen")},
    }
    if init:
        out["signature"] = [(p.name, p.kind, repr(p.default), p.annotation)
                            for p in inspect.signature(cls).parameters.values()]
        fresh = cls("c")
        out["factory_fresh"] = fresh.tags == [] and fresh.tags is not cls("c").tags
        out["cached"] = fresh.cached
        out["replace"] = _named(repr(dataclasses.replace(a, size=3.0)), cls) if params.get("repr", True) else None
        out["asdict"] = dataclasses.asdict(a)
    if out["hashable"]:
        out["hash"] = (hash(a) == hash(a2), hash(a) == hash(copy.copy(a)))
    for op in ("set", "del", "new"):
        try:
            if op == "set":
                a.size = 9.0
            elif op == "del":
                del a.name
            else:
                a.extra = 1
            out[op] = "ok"
        except Exception as e:  # noqa: BLE001  (which exception is what is compared)
            out[op] = (type(e).__name__, _named(str(e), cls))
            if op == "new" and params.get("frozen") and params.get("slots"):
                # Python 3.11's frozen slotted dataclass refers, in __setattr__, to the class
                # as it was before its slots were made, and so fails with a TypeError from
                # super(); a record refers to the class it is: FrozenInstanceError. Either way
                # no attribute is added.
                out[op] = "refused"
    c = copy.deepcopy(b)
    out["deepcopy"] = (c is not b, [getattr(c, f.name) for f in dataclasses.fields(cls)])
    out["pickle"] = [getattr(pickle.loads(pickle.dumps(b)), f.name) for f in dataclasses.fields(cls)]
    return out


@pytest.mark.parametrize("body", [_body, _bare], ids=["documented", "bare"])
@pytest.mark.parametrize("params", SHAPES, ids=lambda p: ",".join(p) or "default")
def test_a_record_behaves_as_the_dataclass(params: dict[str, bool], body: Any) -> None:
    plain, fast = _pair(body, **params)
    assert _behaviour(fast, params) == _behaviour(plain, params)


def test_post_init_runs_after_the_fields_are_set_and_frozen_classes_set_through_object() -> None:
    seen: list[tuple[str, int]] = []

    def make(deco: Any) -> type:
        @deco
        class P:
            n: int
            twice: int = dataclasses.field(init=False)

            def __post_init__(self) -> None:
                seen.append((type(self).__name__, self.n))
                object.__setattr__(self, "twice", 2 * self.n)
        return P

    plain, fast = _pair(make, frozen=True)
    assert (plain(3).twice, fast(3).twice) == (6, 6)
    assert [(n.split("_")[0], k) for n, k in seen] == [("P", 3), ("P", 3)]
    assert _named(repr(plain(4)), plain) == _named(repr(fast(4)), fast) == "Part(n=4, twice=8)"


def test_inheritance_and_explicit_methods_are_as_dataclass_has_them() -> None:
    def make(deco: Any) -> tuple[type, type, type]:
        @deco
        class Base:
            a: int

            def __repr__(self) -> str:      # a class's own method is kept
                return "base"

        @deco
        class Child(Base):
            b: int = 2

        class Plain(Child):                 # not a dataclass: inherits the generated methods
            pass
        return Base, Child, Plain

    (b1, c1, p1), (b2, c2, p2) = make(dataclasses.dataclass(frozen=True)), make(record(frozen=True))
    assert [f.name for f in dataclasses.fields(c2)] == ["a", "b"]
    assert repr(b1(1)) == repr(b2(1)) == "base"          # kept where written
    assert _named(repr(c1(1)), c1) == _named(repr(c2(1)), c2) == "Part(a=1, b=2)"   # a dataclass child writes its own
    assert (c1(1) == c1(1), c1(1) == p1(1)) == (c2(1) == c2(1), c2(1) == p2(1)) == (True, False)
    assert hash(p2(1, 3)) == hash(c2(1, 3)) and hash(p1(1, 3)) == hash(c1(1, 3))
    # a subclass instance that is no dataclass may set attributes of its own, not fields
    for p in (p1, p2):
        x = p(1)
        with pytest.raises(dataclasses.FrozenInstanceError):
            x.a = 5
    with pytest.raises(TypeError):
        record(frozen=False)(type("Thaw", (c2,), {"__annotations__": {"c": "int"}}))
    with pytest.raises(TypeError):
        dataclasses.dataclass(frozen=False)(type("Thaw", (c1,), {"__annotations__": {"c": "int"}}))


def test_equality_and_hash_compare_field_tuples_identity_first() -> None:
    """A NaN field equals itself in the same object (tuples compare by identity first), as
    dataclass's generated __eq__ does; arrays compare as dataclass's do (ambiguous)."""
    def make(deco: Any) -> type:
        @deco
        class V:
            x: float
        return V

    plain, fast = _pair(make, frozen=True)
    nan = float("nan")

    def seen(cls: Any) -> tuple[bool, ...]:
        v = cls(nan)
        return v == v, v == cls(nan), v == cls(float("nan")), hash(v) == hash((nan,))
    assert seen(fast) == seen(plain) == (True, True, False, True)
    arr = np.arange(3.0)
    for cls in (plain, fast):
        with pytest.raises(ValueError):
            bool(cls(arr) == cls(arr.copy()))


def _rapt_records() -> list[type]:
    found: dict[str, type] = {}
    for mod in pkgutil.walk_packages(rapt.__path__, "rapt."):
        if mod.name.endswith("__main__"):
            continue
        try:
            m = importlib.import_module(mod.name)
        except ImportError:
            continue
        for obj in vars(m).values():
            if isinstance(obj, type) and "__record__" in obj.__dict__:
                found[f"{obj.__module__}.{obj.__qualname__}"] = obj
    return list(found.values())


@pytest.mark.skipif(PLAIN, reason="RAPT_PLAIN_RECORDS: every record is a plain dataclass")
def test_every_record_of_rapt_has_what_dataclass_would_give_it() -> None:
    classes = _rapt_records()
    assert len(classes) > 100
    for cls in classes:
        params = cls.__dataclass_params__  # type: ignore[attr-defined]
        assert dataclasses.is_dataclass(cls), cls
        assert ("__setattr__" in cls.__dict__) == params.frozen, cls
        assert "__init__" in cls.__dict__ or not params.init, cls
        init = cls.__dict__.get("__init__")
        if init is not None and getattr(getattr(init, "__code__", None), "co_filename", "") == "<string>":
            names = [p.name for p in inspect.signature(init).parameters.values()][1:]
            assert names == [f.name for f in dataclasses.fields(cls) if f.init], cls


def test_a_hash_written_in_the_class_is_kept_as_dataclass_keeps_it() -> None:
    def make(deco: Any, hash_none: bool) -> type:
        ns: dict[str, Any] = {"__annotations__": {"a": "int"}}
        if hash_none:
            ns["__hash__"] = None          # written, without __eq__: explicit
        else:
            ns["__hash__"] = lambda self: 7
        return deco(type("H", (), ns))

    for hash_none in (True, False):
        plain = make(dataclasses.dataclass(frozen=True), hash_none)
        fast = make(record(frozen=True), hash_none)
        assert (plain.__hash__ is None) == (fast.__hash__ is None) == hash_none
        if not hash_none:
            assert hash(plain(1)) == hash(fast(1)) == 7
