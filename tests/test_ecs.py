"""The entity-component store: creation, lookup, queries, removal, snapshot and restore."""

from __future__ import annotations

from dataclasses import dataclass

import pytest

from game.sim.ecs import World


@dataclass(slots=True)
class Position:
    x: float
    y: float


@dataclass(slots=True)
class Velocity:
    dx: float = 0.0
    dy: float = 0.0


@dataclass(slots=True)
class Name:
    """A one-field component: its snapshot must still be a tuple."""

    text: str


@dataclass(slots=True)
class Tags:
    items: tuple[str, ...] = ()
    maybe: int | None = None


def make_world() -> tuple[World, list[int]]:
    world = World()
    entities = [
        world.create_entity(Position(0.0, 1.0), Velocity(1.0, 0.0), Name("a")),
        world.create_entity(Position(2.0, 3.0), Name("b")),
        world.create_entity(Velocity(0.5, -0.5), Tags(("x", "y"), 7)),
        world.create_entity(Position(4.0, 5.0), Velocity(-1.0, 2.0)),
    ]
    return world, entities


def test_create_entity_gives_consecutive_ids_and_stores_components() -> None:
    world, (a, b, c, d) = make_world()
    assert [a, b, c, d] == [0, 1, 2, 3]
    assert world.component(a, Position) == Position(0.0, 1.0)
    assert world.component(b, Name).text == "b"
    assert world.component(c, Tags) == Tags(("x", "y"), 7)
    # The stored object is the one passed in, not a copy.
    p = Position(9.0, 9.0)
    e = world.create_entity(p)
    assert e == 4
    assert world.component(e, Position) is p
    # An entity with no components still takes an id.
    assert world.create_entity() == 5


def test_component_lookups() -> None:
    world, (a, b, c, _) = make_world()
    assert world.has_component(a, Velocity)
    assert not world.has_component(b, Velocity)
    assert not world.has_component(a, Tags)
    assert world.try_component(b, Velocity) is None
    assert world.try_component(c, Velocity) == Velocity(0.5, -0.5)
    # A type never registered at all.
    assert world.try_component(a, int) is None
    assert not world.has_component(a, int)
    with pytest.raises(KeyError):
        world.component(b, Velocity)
    with pytest.raises(KeyError):
        world.component(a, int)
    # Mutation through component() is seen by later lookups.
    world.component(a, Position).x = 42.0
    assert world.try_component(a, Position) == Position(42.0, 1.0)


def test_add_component_replaces_existing() -> None:
    world, (a, b, _, _) = make_world()
    world.add_component(b, Velocity(3.0, 4.0))
    assert world.component(b, Velocity) == Velocity(3.0, 4.0)
    world.add_component(a, Position(-1.0, -1.0))
    assert world.component(a, Position) == Position(-1.0, -1.0)
    assert [e for e, _ in world.query(Position)] == [0, 1, 3]


def test_query_walks_entities_in_creation_order() -> None:
    world, (a, b, c, d) = make_world()
    assert [(e, p) for e, p in world.query(Position)] == [
        (a, Position(0.0, 1.0)),
        (b, Position(2.0, 3.0)),
        (d, Position(4.0, 5.0)),
    ]
    assert [e for e, _ in world.query(Velocity)] == [a, c, d]
    assert list(world.query(Tags)) == [(c, Tags(("x", "y"), 7))]
    assert list(world.query(int)) == []
    assert world.entities(Velocity) == [a, c, d]
    assert world.entities(int) == []
    # The yielded components are the stored objects.
    for e, p in world.query(Position):
        assert p is world.component(e, Position)


def test_query_of_two_kinds_yields_entities_with_both_in_creation_order() -> None:
    world, (a, _, c, d) = make_world()
    rows = list(world.query(Position, Velocity))
    assert [e for e, _, _ in rows] == [a, d]
    assert rows[0][1] is world.component(a, Position)
    assert rows[0][2] is world.component(a, Velocity)
    assert [e for e, _, _ in world.query(Velocity, Position)] == [a, d]
    assert [e for e, _, _ in world.query(Velocity, Tags)] == [c]
    assert list(world.query(Position, Tags)) == []
    assert list(world.query(Position, int)) == []
    assert list(world.query(int, Position)) == []


def test_query_of_more_kinds_yields_entities_with_all_of_them() -> None:
    world, (a, b, _, d) = make_world()
    assert [e for e, _, _, _ in world.query(Position, Velocity, Name)] == [a]
    assert [e for e, _, _ in world.query(Name, Position)] == [a, b]
    world.add_component(d, Name("d"))
    world.add_component(d, Tags())
    rows = list(world.query(Position, Velocity, Name, Tags))
    assert [e for e, *_ in rows] == [d]
    assert rows[0][3] is world.component(d, Name)
    assert [e for e, *_ in world.query(Tags, Name, Velocity, Position, Tags)] == [d]


def test_query_sees_every_change_to_the_world() -> None:
    """Rows are kept between queries: any add, replace, remove or restore must show."""
    world, (a, b, _, d) = make_world()
    snap = world.snapshot()
    assert [e for e, _, _ in world.query(Position, Velocity)] == [a, d]
    world.add_component(b, Velocity())
    assert [e for e, _, _ in world.query(Position, Velocity)] == [a, b, d]
    replaced = Position(7.0, 7.0)
    world.add_component(a, replaced)
    assert next(world.query(Position, Velocity))[1] is replaced
    world.remove_component(d, Velocity)
    assert [e for e, _, _ in world.query(Position, Velocity)] == [a, b]
    world.delete_entity(a)
    assert [e for e, _, _ in world.query(Position, Velocity)] == [b]
    e = world.create_entity(Position(0.0, 0.0), Velocity())
    assert [x for x, _, _ in world.query(Position, Velocity)] == [b, e]
    world.restore(snap)
    rows = list(world.query(Position, Velocity))
    assert [x for x, _, _ in rows] == [a, d]
    assert rows[0][1] is world.component(a, Position)
    # Changing a component in place needs no new rows: they hold the stored objects.
    world.component(a, Position).x = 3.0
    assert next(world.query(Position))[1].x == 3.0


def test_query_order_is_creation_order_for_components_added_later() -> None:
    """The class promises queries in entity-creation order, not component-insertion order."""
    world = World()
    first = world.create_entity(Name("first"))
    second = world.create_entity(Name("second"), Position(1.0, 1.0))
    world.add_component(first, Position(0.0, 0.0))  # added after `second` got one
    assert [e for e, _ in world.query(Position)] == [first, second]
    assert [e for e, _, _ in world.query(Position, Name)] == [first, second]


def test_remove_component_and_delete_entity() -> None:
    world, (a, b, c, d) = make_world()
    world.remove_component(a, Velocity)
    assert not world.has_component(a, Velocity)
    assert world.has_component(a, Position)
    assert [e for e, _ in world.query(Velocity)] == [c, d]
    assert [e for e, _, _ in world.query(Position, Velocity)] == [d]
    with pytest.raises(KeyError):
        world.remove_component(a, Velocity)

    world.delete_entity(d)
    for kind in (Position, Velocity, Name, Tags):
        assert not world.has_component(d, kind)
    assert [e for e, _ in world.query(Position)] == [a, b]
    assert list(world.query(Position, Velocity)) == []
    # Deleting twice, or an entity that never had components, is harmless.
    world.delete_entity(d)
    world.delete_entity(999)
    # Ids are never reused.
    assert world.create_entity(Position(0.0, 0.0)) == 4


def test_snapshot_is_immutable_nested_tuples() -> None:
    world, _ = make_world()
    snap = world.snapshot()
    hash(snap)  # hashable: only tuples and immutable values inside

    def only_tuples(value: object) -> None:
        assert not isinstance(value, list | dict | set)
        if isinstance(value, tuple):
            for item in value:
                only_tuples(item)

    only_tuples(snap)
    next_entity, stores = snap
    assert next_entity == 4
    by_kind = dict(stores)
    assert by_kind[Name] == ((0, ("a",)), (1, ("b",)))
    assert by_kind[Position] == ((0, (0.0, 1.0)), (1, (2.0, 3.0)), (3, (4.0, 5.0)))
    assert by_kind[Tags] == ((2, (("x", "y"), 7)),)


def test_snapshot_does_not_change_when_world_is_mutated() -> None:
    world, (a, b, c, _) = make_world()
    snap = world.snapshot()
    again = world.snapshot()
    assert snap == again
    world.component(a, Position).x = 100.0
    world.component(b, Name).text = "changed"
    world.add_component(c, Position(7.0, 7.0))
    world.remove_component(a, Velocity)
    world.create_entity(Name("new"))
    assert snap == again
    assert world.snapshot() != snap


def test_restore_round_trip_gives_equal_snapshot_and_fresh_objects() -> None:
    world, (a, b, c, d) = make_world()
    snap = world.snapshot()
    before = {(e, k): world.component(e, k) for e in (a, b, d) for k in (Position,)}

    # Change everything, then go back.
    world.component(a, Position).x = 50.0
    world.delete_entity(b)
    world.add_component(c, Name("c"))
    world.create_entity(Position(8.0, 8.0))
    world.restore(snap)

    assert world.snapshot() == snap
    assert world.component(a, Position) == Position(0.0, 1.0)
    assert world.component(b, Name) == Name("b")
    assert not world.has_component(c, Name)
    assert [e for e, _ in world.query(Position)] == [a, b, d]
    assert [e for e, _, _ in world.query(Position, Velocity)] == [a, d]
    # Fresh objects: not the ones that were in the world before.
    for (e, kind), old in before.items():
        assert world.component(e, kind) is not old
    # Mutating the restored world does not reach back into the snapshot.
    world.component(a, Position).x = -5.0
    world.component(c, Tags).maybe = None
    assert world.snapshot() != snap
    assert dict(snap[1])[Position][0] == (0, (0.0, 1.0))
    assert dict(snap[1])[Tags] == ((2, (("x", "y"), 7)),)
    # Restoring the same snapshot twice gives two independent sets of objects.
    world.restore(snap)
    first = world.component(a, Position)
    world.restore(snap)
    assert world.component(a, Position) is not first
    assert world.snapshot() == snap
    # The next id is restored too.
    assert world.create_entity() == 4


def test_restore_into_a_brand_new_world() -> None:
    world, (a, b, c, d) = make_world()
    world.delete_entity(b)
    snap = world.snapshot()

    other = World()
    other.restore(snap)
    assert other.snapshot() == snap
    assert other.component(a, Position) == world.component(a, Position)
    assert other.component(a, Position) is not world.component(a, Position)
    assert other.component(c, Tags) == Tags(("x", "y"), 7)
    assert not other.has_component(b, Name)
    assert [e for e, _ in other.query(Velocity)] == [a, c, d]
    assert [e for e, _, _ in other.query(Position, Velocity)] == [a, d]
    # The new world works normally: new ids continue, new kinds register, snapshots work.
    e = other.create_entity(Name("e"), Position(1.0, 2.0))
    assert e == 4
    assert [x for x, _ in other.query(Name)] == [a, e]
    other.component(a, Position).y = 11.0
    assert world.component(a, Position).y == 1.0
    assert other.snapshot() != snap
    # And a snapshot taken from the new world restores into the original.
    world.restore(other.snapshot())
    assert world.snapshot() == other.snapshot()


def test_restore_empty_snapshot_clears_world() -> None:
    empty = World().snapshot()
    world, (a, _, _, _) = make_world()
    world.restore(empty)
    assert world.snapshot() == empty
    assert list(world.query(Position)) == []
    assert not world.has_component(a, Position)
    assert world.create_entity() == 0
