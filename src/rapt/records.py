"""`record`: `dataclasses.dataclass` without compiling what need not be compiled.

Python 3.11's `dataclass` writes every method (`__init__`, `__repr__`, `__eq__`,
`__hash__`, and a frozen class's `__setattr__` and `__delattr__`) as source text and
compiles each with its own `exec`: about 1 ms a frozen class. rapt defines some eighty
dataclasses on the way to `rapt solve`, and compiling them was the largest part of the
command's start-up. `record` takes the same arguments and lets `dataclass` itself collect
the fields, make the slots and set `__match_args__` (called with `init=False, repr=False,
eq=False, frozen=False`). Then it compiles `__init__` from the text dataclass writes (its
arguments are the fields' names, and it runs for every instance); `__eq__` and `__hash__`
are dataclass's text too, compiled when first called (most classes never compare or
hash); `__repr__` and the frozen `__setattr__`/`__delattr__` are closures over the field
names, made without compiling, with dataclass's behaviour.

The reference is `dataclasses.dataclass`: with `RAPT_PLAIN_RECORDS=1` in the environment
every `record` is one, and tests/test_records.py builds classes of every shape both ways
and compares their behaviour (signature, repr, equality, hash, frozenness, copies,
pickling, `replace`, inheritance). Only the arguments rapt uses are taken (no `order`,
`kw_only`, `InitVar`, `match_args`); `dataclasses.fields`, `replace`, `asdict` and
`is_dataclass` work as on any dataclass.
"""
from __future__ import annotations

import dataclasses
import inspect
import os
import reprlib
from collections.abc import Callable
from typing import Any, TypeVar, dataclass_transform, overload

__all__ = ["record", "PLAIN"]

T = TypeVar("T", bound=type)

PLAIN = os.environ.get("RAPT_PLAIN_RECORDS", "") not in ("", "0")
_MISSING = dataclasses.MISSING


class _Factory:
    """The default of an argument whose field has a default_factory (shown as dataclass's)."""

    def __repr__(self) -> str:
        return "<factory>"


_FACTORY = _Factory()


@overload
def record(cls: T, /) -> T: ...
@overload
def record(*, repr: bool = True, eq: bool = True, frozen: bool = False, unsafe_hash: bool = False,
           slots: bool = False, init: bool = True) -> Callable[[T], T]: ...


@dataclass_transform(field_specifiers=(dataclasses.field, dataclasses.Field))
def record(cls: T | None = None, /, *, repr: bool = True, eq: bool = True, frozen: bool = False,
           unsafe_hash: bool = False, slots: bool = False, init: bool = True) -> T | Callable[[T], T]:
    """A dataclass (see the module); `record(cls)` or `record(frozen=True, ...)(cls)`."""
    def wrap(c: T) -> T:
        if PLAIN:
            plain: T = dataclasses.dataclass(c, init=init, repr=repr, eq=eq, frozen=frozen,  # type: ignore[assignment]
                                             unsafe_hash=unsafe_hash, slots=slots)
            return plain
        return _build(c, init, repr, eq, frozen, unsafe_hash, slots)
    return wrap if cls is None else wrap(cls)


def _build(cls: T, init: bool, repr_: bool, eq: bool, frozen: bool, unsafe_hash: bool, slots: bool) -> T:
    own = cls.__dict__
    # as dataclass reads it: a __hash__ written in the class (None only if no __eq__ is,
    # which makes Python's own None)
    explicit_hash = "__hash__" in own and not (own["__hash__"] is None and "__eq__" in own)
    for base in cls.__mro__[1:]:
        params = base.__dict__.get("__dataclass_params__")
        if params is not None and params.frozen != frozen:
            raise TypeError("cannot inherit frozen dataclass from a non-frozen one" if not frozen else
                            "cannot inherit non-frozen dataclass from a frozen one")
    if frozen and ("__setattr__" in own or "__delattr__" in own):
        raise TypeError(f"Cannot overwrite attribute __setattr__ in class {cls.__name__}")
    if unsafe_hash and explicit_hash:
        raise TypeError(f"Cannot overwrite attribute __hash__ in class {cls.__name__}")
    # dataclass collects the fields; frozen bases are thawed for the call, which would
    # otherwise refuse to make this (as it is told, non-frozen) class from them
    thawed = [p for p in (b.__dict__.get("__dataclass_params__") for b in cls.__mro__[1:])
              if p is not None and p.frozen]
    # A class without a docstring gets dataclass's (its name and __init__'s signature),
    # written once __init__ is there: asked before, inspect would parse object's text
    # signature and compile the tokenizer's expressions (tens of ms at the first class).
    undocumented = not cls.__doc__
    if undocumented:
        cls.__doc__ = "-"
    for p in thawed:
        p.frozen = False
    try:
        c: Any = dataclasses.dataclass(cls, init=False, repr=False, eq=False, frozen=False, slots=slots)
    finally:
        for p in thawed:
            p.frozen = True
    fields = dataclasses.fields(c)
    if init and "__init__" not in own:
        c.__init__ = _compiled_init(c, fields, frozen)
    if repr_ and "__repr__" not in own:
        c.__repr__ = _named(c, "__repr__", _repr_of(tuple(f.name for f in fields if f.repr)))
    if eq and "__eq__" not in own:
        c.__eq__ = _on_first_call(c, "__eq__", _eq_source(tuple(f.name for f in fields if f.compare)))
    if unsafe_hash or (eq and frozen and not explicit_hash):
        key = tuple(f.name for f in fields if (f.compare if f.hash is None else f.hash))
        c.__hash__ = _on_first_call(c, "__hash__", _hash_source(key))
    elif eq and not explicit_hash:
        c.__hash__ = None            # mutable and compared by value: unhashable, as dataclass makes it
    if frozen:
        setter, deleter = _frozen_of(c, frozenset(f.name for f in fields))
        c.__setattr__, c.__delattr__ = _named(c, "__setattr__", setter), _named(c, "__delattr__", deleter)
        if slots:
            c.__getstate__, c.__setstate__ = _frozen_getstate, _frozen_setstate
    if undocumented:
        try:
            c.__doc__ = c.__name__ + str(inspect.signature(c)).replace(" -> None", "")
        except (TypeError, ValueError):
            c.__doc__ = ""
    params = c.__dataclass_params__          # made for this class: say what it has
    params.init, params.repr, params.eq, params.unsafe_hash, params.frozen = init, repr_, eq, unsafe_hash, frozen
    c.__record__ = True
    return c  # type: ignore[no-any-return]


def _named(cls: type, name: str, fn: Callable[..., Any]) -> Callable[..., Any]:
    fn.__name__, fn.__qualname__ = name, f"{cls.__qualname__}.{name}"
    return fn


def _repr_of(names: tuple[str, ...]) -> Callable[[Any], str]:
    def __repr__(self: Any) -> str:
        inner = ", ".join(f"{n}={getattr(self, n)!r}" for n in names)
        return f"{self.__class__.__qualname__}({inner})"
    return reprlib.recursive_repr()(__repr__)


def _tuple(owner: str, names: tuple[str, ...]) -> str:
    return "(" + "".join(f"{owner}.{n}, " for n in names) + ")"


def _eq_source(names: tuple[str, ...]) -> str:
    """dataclass's __eq__ (Python 3.11): the compared fields as tuples, same class only."""
    return (" def __eq__(self, other):\n  if other.__class__ is self.__class__:\n"
            f"   return {_tuple('self', names)} == {_tuple('other', names)}\n  return NotImplemented\n")


def _hash_source(names: tuple[str, ...]) -> str:
    return f" def __hash__(self):\n  return hash({_tuple('self', names)})\n"


def _compiled(cls: type, name: str, text: str, env: dict[str, Any]) -> Callable[..., Any]:
    """The method `name` of `cls` from its text (one `def` at one space's indent)."""
    scope: dict[str, Any] = {}
    exec("def __make(" + ", ".join(env) + "):\n" + text + f" return {name}\n", {}, scope)  # noqa: S102
    return _named(cls, name, scope["__make"](**env))


def _on_first_call(cls: type, name: str, text: str) -> Callable[..., Any]:
    """A stand-in for the method `name` that, when first called, compiles it from `text`,
    puts it on `cls` in its own place and runs it: most classes never compare or hash,
    and those that do then run dataclass's own code."""
    def first(self: Any, *args: Any) -> Any:
        method = _compiled(cls, name, text, {})
        setattr(cls, name, method)
        return method(self, *args)
    return _named(cls, name, first)


def _frozen_of(cls: Any, names: frozenset[str]) -> tuple[Callable[..., None], Callable[..., None]]:
    def __setattr__(self: Any, name: str, value: Any) -> None:
        if type(self) is cls or name in names:
            raise dataclasses.FrozenInstanceError(f"cannot assign to field {name!r}")
        super(cls, self).__setattr__(name, value)

    def __delattr__(self: Any, name: str) -> None:
        if type(self) is cls or name in names:
            raise dataclasses.FrozenInstanceError(f"cannot delete field {name!r}")
        super(cls, self).__delattr__(name)
    return __setattr__, __delattr__


def _compiled_init(cls: type, fields: tuple[dataclasses.Field[Any], ...], frozen: bool) -> Callable[..., None]:
    """`__init__`, compiled from its text as dataclass writes it (the one method whose
    arguments are the fields' own names, and that runs for every instance)."""
    env: dict[str, Any] = {"__object": object, "__factory": _FACTORY}
    fn = _compiled(cls, "__init__", _init_source(fields, frozen, hasattr(cls, "__post_init__"), env), env)
    fn.__annotations__ = {f.name: f.type for f in fields if f.init} | {"return": None}
    return fn


def _init_source(fields: tuple[dataclasses.Field[Any], ...], frozen: bool, post_init: bool,
                 env: dict[str, Any]) -> str:
    """`__init__`'s text: the arguments with their defaults (named in `env`), every field set
    (through object.__setattr__ when frozen), then __post_init__."""
    args = ["self"]
    body: list[str] = []
    for f in fields:
        if f.default is not _MISSING:
            env[f"__dflt_{f.name}"] = f.default
        elif f.default_factory is not _MISSING:
            env[f"__dflt_{f.name}"] = f.default_factory
        if f.init:
            if f.default is not _MISSING:
                args.append(f"{f.name}=__dflt_{f.name}")
            elif f.default_factory is not _MISSING:
                args.append(f"{f.name}=__factory")
            else:
                args.append(f.name)
            value = f"__dflt_{f.name}() if {f.name} is __factory else {f.name}" \
                if f.default_factory is not _MISSING else f.name
        elif f.default is not _MISSING:
            value = f"__dflt_{f.name}"
        elif f.default_factory is not _MISSING:
            value = f"__dflt_{f.name}()"
        else:
            continue
        body.append(f"  __object.__setattr__(self, {f.name!r}, {value})\n" if frozen else
                    f"  self.{f.name} = {value}\n")
    if post_init:
        body.append("  self.__post_init__()\n")
    return f" def __init__({', '.join(args)}):\n" + ("".join(body) or "  pass\n")


def _frozen_getstate(self: Any) -> list[Any]:
    return [getattr(self, f.name) for f in dataclasses.fields(self)]


def _frozen_setstate(self: Any, state: list[Any]) -> None:
    for f, value in zip(dataclasses.fields(self), state):
        object.__setattr__(self, f.name, value)
