"""Rule-language nodes keep their structural hash once computed, and never carry it across a pickle."""

from __future__ import annotations

import pickle

from spec.rules import Add, Const, Param, Reading


def test_a_node_hashes_as_an_equal_node_built_apart() -> None:
    """Two equal nodes built separately hash alike, before and after either was hashed."""
    a = Add(Reading(0), Const(1.5))
    hash(a)
    assert hash(a) == hash(Add(Reading(0), Const(1.5))) and a == Add(Reading(0), Const(1.5))


def test_a_pickled_node_does_not_carry_its_cached_hash() -> None:
    """A node unpickled has no cached hash from the process that pickled it."""
    a = Add(Param("v_max_mps"), Const(-0.0))
    hash(a)
    b = pickle.loads(pickle.dumps(a))
    assert "_hash" not in b.__dict__ and b == a and hash(b) == hash(a)
