"""The state's canonical encoding: every field saved (or declared static), stable names
instead of class names, values told apart by type and bits; the derived-data digest."""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import pytest

from game.replay import ReplayError, check_fighters, derived_digest, load_replay, save_replay
from game.sim import components
from game.sim.encoding import EncodingError, encode
from game.sim.fighters import FighterDef
from game.sim.state import (
    SAVED_FIELDS,
    STATIC_FIELDS,
    GameState,
    MatchState,
    RoundResult,
    checksum,
    load,
    save,
)
from tests.scenario import cpu_session, fight_state

Roster = Mapping[str, FighterDef]


def _other(value: Any) -> Any:
    """A different value of the same shape."""
    if isinstance(value, bool):
        return not value
    if isinstance(value, int):
        return value + 1
    if isinstance(value, float):
        return value + 0.25
    if isinstance(value, str):
        return value + "x"
    if isinstance(value, tuple):
        if not value:
            return (RoundResult(1, "p1", "ko", 100),)
        return (_other(value[0]), *value[1:])
    if value is None:
        return (0.5, 0.5, 0.5)
    raise AssertionError(f"no other value for {value!r}")


def test_every_game_state_field_is_saved_or_declared_static() -> None:
    names = {f.name for f in dataclasses.fields(GameState)}
    assert names == set(SAVED_FIELDS) | set(STATIC_FIELDS)
    assert not set(SAVED_FIELDS) & set(STATIC_FIELDS)


def test_every_saved_field_is_in_the_snapshot_checksum_and_restore(roster: Roster) -> None:
    """Each name in SAVED_FIELDS: changing it changes the checksum, and load puts back
    exactly what save read (so a field added there but not to save/load fails here)."""
    state = fight_state(roster)
    mutations = {
        "tick": lambda: setattr(state, "tick", state.tick + 1),
        "rng": lambda: setattr(state, "rng", state.rng + 1),
        "match": lambda: setattr(state.match, "round", state.match.round + 1),
        "world": lambda: setattr(
            state.world.component(state.fighters[0], components.Transform), "x", 0.125
        ),
    }
    assert set(mutations) == set(SAVED_FIELDS)
    for name in SAVED_FIELDS:
        before = save(state)
        digest = checksum(state)
        mutations[name]()
        assert checksum(state) != digest, f"{name} escapes the checksum"
        moved = save(state)
        assert moved != before
        load(state, before)
        assert checksum(state) == digest and save(state) == before
        load(state, moved)
        assert save(state) == moved, f"{name} is not restored"
        load(state, before)


def test_every_match_field_is_saved_and_restored(roster: Roster) -> None:
    state = fight_state(roster)
    for f in dataclasses.fields(MatchState):
        before = save(state)
        digest = checksum(state)
        changed = _other(getattr(state.match, f.name))
        setattr(state.match, f.name, changed)
        assert checksum(state) != digest, f"match.{f.name} escapes the checksum"
        moved = save(state)
        load(state, before)
        assert checksum(state) == digest
        load(state, moved)
        assert getattr(state.match, f.name) == changed, f"match.{f.name} is not restored"
        load(state, before)


def test_every_component_field_is_saved_and_restored(roster: Roster) -> None:
    state = fight_state(roster)
    entity = state.fighters[1]
    kinds = [type(c) for c in _components(state, entity)]
    assert set(kinds) == set(components.STATE_NAMES)  # every component has a stable name
    for kind in kinds:
        for f in dataclasses.fields(kind):
            before = save(state)
            digest = checksum(state)
            component = state.world.component(entity, kind)
            changed = _other(getattr(component, f.name))
            setattr(component, f.name, changed)
            assert checksum(state) != digest, f"{kind.__name__}.{f.name} escapes the checksum"
            moved = save(state)
            load(state, before)
            assert checksum(state) == digest
            load(state, moved)
            value = getattr(state.world.component(entity, kind), f.name)
            assert value == changed, f"{kind.__name__}.{f.name} is not restored"
            load(state, before)


def _components(state: GameState, entity: int) -> list[object]:
    return [
        c
        for kind in components.STATE_NAMES
        if (c := state.world.try_component(entity, kind)) is not None
    ]


def test_renaming_or_moving_a_class_changes_no_checksum(roster: Roster) -> None:
    state = fight_state(roster)
    digest = checksum(state)
    kinds = (components.Transform, components.Shock, RoundResult, MatchState)
    names = [(k.__name__, k.__qualname__, k.__module__) for k in kinds]
    try:
        for kind in kinds:
            kind.__name__ = kind.__qualname__ = "Renamed" + kind.__name__
            kind.__module__ = "game.elsewhere"
        assert checksum(state) == digest
    finally:
        for kind, (name, qualname, module) in zip(kinds, names, strict=True):
            kind.__name__, kind.__qualname__, kind.__module__ = name, qualname, module
    # While a changed value does change it.
    state.rng += 1
    assert checksum(state) != digest


def test_a_component_without_a_stable_name_is_refused(roster: Roster) -> None:
    @dataclasses.dataclass(slots=True)
    class Stray:
        value: int = 0

    state = fight_state(roster)
    state.world.add_component(state.fighters[0], Stray())
    with pytest.raises(EncodingError, match="Stray has no stable name"):
        checksum(state)


def test_values_are_told_apart_by_type_and_bits() -> None:
    encodings = [encode(v) for v in (1, 1.0, True, "1", (1,), None, -0.0, 0.0, 2**70, -(2**70))]
    assert len(set(encodings)) == len(encodings)
    assert encode(math.nan) == encode(math.nan)
    with pytest.raises(EncodingError, match="set"):
        encode({1, 2})


def test_derived_digest_follows_the_numbers_loading_computed(roster: Roster) -> None:
    kiko = roster["kiko"]
    assert derived_digest(kiko) == derived_digest(kiko)
    assert derived_digest(kiko) != derived_digest(roster["tetsu"])
    law = dataclasses.replace(kiko.law, e=math.nextafter(kiko.law.e, 0.0))  # one ulp
    assert derived_digest(dataclasses.replace(kiko, law=law)) != derived_digest(kiko)


def test_a_replay_from_other_maths_is_refused_with_the_reason(
    roster: Roster, tmp_path: Path
) -> None:
    session = cpu_session(roster, ("kiko", "tetsu"), seed=2)
    for _ in range(30):
        session.advance()
    path = tmp_path / "r.json"
    replay = session.to_replay()
    save_replay(path, dataclasses.replace(replay, derived_digests=("0" * 16, "0" * 16)))
    with pytest.raises(ReplayError, match="derived_digests: 'kiko' loads to different numbers"):
        check_fighters(path, load_replay(path), dict(roster))
    save_replay(path, replay)
    check_fighters(path, load_replay(path), dict(roster))  # the true one is accepted
