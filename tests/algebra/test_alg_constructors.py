"""The frozen dataclasses' trusted constructors give what their checked constructors give.

Each of Coset, Intersection, Composition and Subgroup has one constructor that skips its
__init__, generated from its fields. Built both ways from the same data, every field
(as `dataclasses.fields` lists them, so a field added later is compared too) must be equal.
"""
from __future__ import annotations

import copy
import dataclasses
import pickle
import inspect
from dataclasses import dataclass
from typing import Any

import numpy as np
import pytest

from rapt.algebra import subgroups as sg
from rapt.algebra import transforms as tf
from rapt.constructors import fast_constructor, field_writer, fields_constructor
from rapt.algebra.compose import Composition, _composition, compose_cosets
from rapt.algebra.cosets import Coset, _coset
from rapt.algebra.intersect import Intersection, _intersection, intersect
from rapt.algebra.subgroups import Subgroup, SubgroupKind

from tests.algebra.algebra_helpers import KINDS, pose, random_group


def assert_same_fields(a: object, b: object) -> None:
    assert type(a) is type(b)
    names = [f.name for f in dataclasses.fields(a)]  # type: ignore[arg-type]  # a is a dataclass instance
    for name in names:
        x, y = getattr(a, name), getattr(b, name)
        if isinstance(x, np.ndarray):
            assert isinstance(y, np.ndarray) and x.dtype == y.dtype and np.array_equal(x, y), name
        elif isinstance(x, float):
            assert type(y) is float and x == y and np.signbit(x) == np.signbit(y), name
        else:
            assert type(x) is type(y) and x == y, name
    # the classes keep their fields in slots and nowhere else (a slot left unset would
    # have failed getattr above)
    assert not hasattr(a, "__dict__") and set(getattr(type(a), "__slots__")) == set(names)


def _signature(fn: Any) -> list[str]:
    return list(inspect.signature(fn).parameters)


@pytest.mark.parametrize("cls, make", [(Coset, _coset), (Intersection, _intersection), (Composition, _composition)],
                         ids=lambda x: getattr(x, "__name__", ""))
def test_fast_constructor_takes_exactly_the_fields(cls: type, make: Any) -> None:
    assert _signature(make) == [f.name for f in dataclasses.fields(cls)] == _signature(cls)


def test_subgroup_constructor_takes_exactly_the_fields() -> None:
    names = [f.name for f in dataclasses.fields(Subgroup)]
    assert _signature(sg._make) == names and _signature(sg._fill) == ["obj", *names]


# directions of length 1 to the bit, which __init__'s normalisation leaves as they are
_UNIT = [(1.0, 0.0, 0.0), (0.0, -1.0, 0.0), (0.0, 0.0, 1.0), (0.6, 0.8, 0.0), (0.0, 0.6, -0.8), (-0.8, 0.0, 0.6)]


@pytest.mark.parametrize("kind", list(SubgroupKind), ids=lambda k: k.name)
def test_subgroup_fast_is_the_checked_constructor(kind: SubgroupKind) -> None:
    rng = np.random.default_rng(list(SubgroupKind).index(kind))
    for u in _UNIT:
        x, y, z = (float(v) for v in rng.normal(size=3) * 10.0)
        c = (x, y, z)
        pitch = float(rng.normal())
        H = Subgroup(kind, u, c, pitch)
        fast = Subgroup._fast(kind, u if kind in sg.HAS_DIRECTION else (0.0, 0.0, 0.0),
                              c if kind in sg.HAS_POINT else (0.0, 0.0, 0.0),
                              pitch if kind in sg.HAS_PITCH else 0.0)
        assert_same_fields(fast, H)
        g = pose(rng)
        # conjugate is the inlined form of _conjugate, which builds through _fast
        assert_same_fields(H.conjugate(g), H._conjugate(*sg.split(g)))


def test_subgroup_derived_structure_is_the_kinds() -> None:
    for kind in SubgroupKind:
        H = Subgroup(kind, (0.0, 0.6, 0.8), (1.0, 2.0, 3.0), 0.5)
        assert H.dim == sg.DIM[kind] == H.rot_dim + H.translations[0]
        assert H.direction_tuple == tuple(H.direction) and H.point_tuple == tuple(H.point)


def test_coset_fast_is_the_checked_constructor() -> None:
    rng = np.random.default_rng(1)
    for kind in KINDS:
        H, T = random_group(kind, rng), pose(rng)
        assert_same_fields(_coset(H, T), Coset(H, T))
        assert_same_fields(_coset(group=H, rep=T), Coset(group=H, rep=T))


def test_intersection_and_composition_fast_are_the_checked_constructors() -> None:
    rng = np.random.default_rng(2)
    for k1 in KINDS:
        for k2 in KINDS:
            c1 = Coset(random_group(k1, rng), pose(rng))
            c2 = Coset(random_group(k2, rng), pose(rng))
            r = intersect(c1, c2)
            values = {f.name: getattr(r, f.name) for f in dataclasses.fields(Intersection)}
            assert_same_fields(r, Intersection(**values))
            assert_same_fields(_intersection(**values), Intersection(**values))
            m = compose_cosets(c1, c2)
            assert_same_fields(m, Composition(m.coset, m.dim))
            assert_same_fields(_composition(m.coset, m.dim), Composition(coset=m.coset, dim=m.dim))


def test_a_field_added_is_a_parameter_of_the_generated_constructor() -> None:
    @dataclass(frozen=True)
    class Two:
        a: int
        b: float = 0.0

    @dataclass(frozen=True)
    class Three(Two):
        c: str = ""
        d: list[int] = dataclasses.field(default_factory=list)

    assert _signature(fast_constructor(Two)) == ["a", "b"]
    make = fast_constructor(Three)
    assert _signature(make) == ["a", "b", "c", "d"]
    assert make(1, 2.0, "x", [4]) == Three(1, 2.0, "x", [4])
    assert make(1) == Three(1) and make(1).d is not make(1).d  # defaults as __init__ has them
    with pytest.raises(TypeError):
        make()  # type: ignore[call-arg]  # a field without a default must be given


def test_generated_constructors_refuse_what_they_cannot_build() -> None:
    @dataclass(frozen=True, slots=True)
    class Base:
        a: int

    @dataclass(frozen=True, slots=True)
    class Slotted(Base):  # a's slot is Base's, not Slotted's own
        b: int

    class Plain:
        pass

    @dataclass(frozen=True, init=False)
    class OwnInit:
        a: int

        def __init__(self, x: int) -> None:
            field_writer(OwnInit)(self, x)

    with pytest.raises(TypeError):
        fast_constructor(Slotted)
    with pytest.raises(TypeError):
        fields_constructor(Plain)
    with pytest.raises(TypeError):
        fast_constructor(OwnInit)  # its __init__ is not its fields: fields_constructor is for it
    assert fields_constructor(OwnInit)(a=3) == OwnInit(3)


def test_coset_identity_rep_stays_the_given_array() -> None:
    """The fast constructor stores the very array (no copy), as __init__ does."""
    T = tf.translation((1.0, 2.0, 3.0))
    assert _coset(sg.identity(), T).rep is T and Coset(sg.identity(), T).rep is T


def test_values_survive_copy_and_pickle() -> None:
    """Slotted frozen values: copies and pickles hold every field."""
    rng = np.random.default_rng(4)
    c1 = Coset(random_group(SubgroupKind.C, rng), pose(rng))
    c2 = Coset(random_group(SubgroupKind.G, rng), pose(rng))
    for value in (c1, c1.group, intersect(c1, c2), compose_cosets(c1, c2)):
        for other in (copy.copy(value), copy.deepcopy(value), pickle.loads(pickle.dumps(value))):
            assert type(other) is type(value)
            for f in dataclasses.fields(value):
                x, y = getattr(value, f.name), getattr(other, f.name)
                if isinstance(x, (Coset, Subgroup)):
                    assert type(x) is type(y)
                elif isinstance(x, np.ndarray):
                    assert np.array_equal(x, y)
                else:
                    assert x == y, f.name


def test_slotted_and_dict_classes_both_build() -> None:
    @dataclass(frozen=True, slots=True)
    class Slotted:
        a: int
        b: list[int] = dataclasses.field(default_factory=list)

    @dataclass(frozen=True)
    class Plain:
        a: int
        b: list[int] = dataclasses.field(default_factory=list)

    for cls in (Slotted, Plain):
        make = fast_constructor(cls)
        assert make(1, [2]) == cls(1, [2]) and make(3) == cls(3)
