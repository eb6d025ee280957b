"""Trusted constructors for frozen dataclasses (and records), generated from their fields.

The algebra makes a coset, a subgroup or an intersection per step of the reducer's inner
loop, and the solver a Placement per body instance, where a frozen dataclass's own
``__init__`` (one ``object.__setattr__`` per field) costs more than the step's arithmetic.
The constructors here store the fields directly (through the slots' descriptors, or in
one update of the instance's ``__dict__``), and are generated from
``dataclasses.fields(cls)`` when the module defining the class is imported: a field added
to the class is a parameter of its fast constructor at once, so no caller can leave it
unset without a TypeError.

They skip ``__init__`` and ``__post_init__``: the caller vouches for the values (a
representative known to be 4x4, a direction already unit).

>>> from dataclasses import dataclass
>>> @dataclass(frozen=True)
... class Pair:
...     a: int
...     b: int
>>> make = fast_constructor(Pair)
>>> make(1, 2) == Pair(1, 2), make(a=1, b=2).b
(True, 2)
"""
from __future__ import annotations

import dataclasses
import inspect
from typing import Any, Callable, ParamSpec, TypeVar

T = TypeVar("T")
P = ParamSpec("P")


def _fields(cls: type) -> list[dataclasses.Field[Any]]:
    if not dataclasses.is_dataclass(cls):
        raise TypeError(f"{cls.__name__} is not a dataclass")
    fields = list(dataclasses.fields(cls))
    slots = cls.__dict__.get("__slots__")
    if slots is not None and not {f.name for f in fields} <= set(slots):
        raise TypeError(f"{cls.__name__}: fields that are not slots of the class itself")
    # the generated code's own names start with __c_ (and obj leads field_writer's)
    clash = [f.name for f in fields if f.name.startswith("__c_") or f.name == "obj"]
    if clash:
        raise TypeError(f"{cls.__name__}: field names {clash} clash with the generated constructor's own")
    return fields


def _store(cls: type, obj: str, names: list[str], scope: dict[str, Any]) -> list[str]:
    """Lines storing each field of `names` in the instance `obj`."""
    if "__slots__" in cls.__dict__:
        # the slot's own descriptor: what a frozen class's __setattr__ stands in front of
        for n in names:
            scope[f"__c_set_{n}"] = cls.__dict__[n].__set__
        return [f"__c_set_{n}({obj}, {n})" for n in names]
    # One dict.update, not a store per key: stores into the fresh instance dict keep it a
    # split (key-sharing) dict, on which CPython 3.11 does not specialise attribute reads
    # (each read then costs about 2.5 times as much); update makes it a combined one.
    return [f"{obj}.__dict__.update({', '.join(f'{n}={n}' for n in names)})"]


def _compile(name: str, lead: list[str], fields: list[dataclasses.Field[Any]], body: list[str],
             cls: type, scope: dict[str, Any]) -> Callable[..., Any]:
    """def name(*lead, *fields): body, each field's default (or factory) as __init__ has it."""
    scope.update({"__c_new": object.__new__, "__c_cls": cls, "__c_missing": dataclasses.MISSING})
    params = list(lead)
    head: list[str] = []
    for f in fields:
        if f.default is not dataclasses.MISSING:
            scope[f"__c_default_{f.name}"] = f.default
            params.append(f"{f.name}=__c_default_{f.name}")
        elif f.default_factory is not dataclasses.MISSING:
            scope[f"__c_factory_{f.name}"] = f.default_factory
            params.append(f"{f.name}=__c_missing")
            head.append(f"if {f.name} is __c_missing: {f.name} = __c_factory_{f.name}()")
        else:
            params.append(f.name)
    src = f"def {name}({', '.join(params)}):\n" + "".join(f"    {line}\n" for line in head + body)
    exec(src, scope)  # the way dataclasses makes __init__: one function, no loop per call
    fn: Callable[..., Any] = scope[name]
    fn.__qualname__ = f"{cls.__qualname__}.{name}"
    fn.__module__ = cls.__module__
    return fn


def fast_constructor(cls: Callable[P, T]) -> Callable[P, T]:
    """A function of every field of the dataclass `cls` (in declaration order, positional
    or by name, with their defaults) that returns an instance holding exactly those
    values, without __init__.

    For a class whose __init__ is the generated one, so its parameters are the fields and
    the result is typed as its __init__ is; a class with its own __init__ takes
    `fields_constructor`."""
    if not isinstance(cls, type):
        raise TypeError(f"{cls!r} is not a class")
    names = [f.name for f in _fields(cls)]
    params = list(inspect.signature(cls).parameters)
    if params != names:
        raise TypeError(f"{cls.__name__}'s __init__ takes {params}, not its fields {names}: use fields_constructor")
    return fields_constructor(cls)


def fields_constructor(cls: type[T]) -> Callable[..., T]:
    """fast_constructor for a dataclass with an __init__ of its own (the result takes
    every field, whatever __init__ takes)."""
    fields = _fields(cls)
    names = [f.name for f in fields]
    scope: dict[str, Any] = {}
    body = ["__c_obj = __c_new(__c_cls)", *_store(cls, "__c_obj", names, scope), "return __c_obj"]
    fn = _compile("_make", [], fields, body, cls, scope)
    fn.__doc__ = f"{cls.__name__}({', '.join(names)}) without __init__'s checks (generated from its fields)."
    return fn


def field_writer(cls: type[T]) -> Callable[..., None]:
    """A function (obj, every field of `cls`) that fills an instance made but not yet
    filled: for a class whose own checked __init__ ends by storing its fields."""
    fields = _fields(cls)
    names = [f.name for f in fields]
    scope: dict[str, Any] = {}
    fn = _compile("_fill", ["obj"], fields, _store(cls, "obj", names, scope), cls, scope)
    fn.__doc__ = f"Store {cls.__name__}'s fields ({', '.join(names)}) in obj (generated from its fields)."
    return fn
