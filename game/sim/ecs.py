"""A small entity-component store: entities are integers, components plain dataclasses.

Modelled on esper's API (`create_entity`, `component`, `query`), but the world is an
instance, never module state, so tests and rollback can hold as many as they like. As in
esper, a query's rows are kept until the world's entities or components change (adding,
removing, restoring), so the systems' queries in the 60 Hz loop cost a dict lookup.

Components must be `@dataclass(slots=True)` classes whose fields hold only immutable
values (numbers, strings, bools, tuples, None). That rule is what makes `snapshot` a
cheap shallow read and `restore` exact: nothing inside a component is shared with a
snapshot, so later writes cannot reach back into it.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator
from dataclasses import fields
from operator import attrgetter
from typing import Any, TypeVar, overload

C = TypeVar("C")
C2 = TypeVar("C2")
C3 = TypeVar("C3")
C4 = TypeVar("C4")
C5 = TypeVar("C5")

Entity = int
# One component's field values, in declaration order.
ComponentValues = tuple[Any, ...]
# (next entity id, ((component type, ((entity, values), ...)), ...))
WorldSnapshot = tuple[int, tuple[tuple[type[Any], tuple[tuple[Entity, ComponentValues], ...]], ...]]


class World:
    """Entities and their components, with queries in entity-creation order."""

    __slots__ = ("_getters", "_next_entity", "_queries", "_stores")

    def __init__(self) -> None:
        self._next_entity: Entity = 0
        # Component type -> {entity -> component}. Dicts keep insertion order, so
        # snapshots are deterministic whatever the hash seed; queries sort by entity id.
        self._stores: dict[type[Any], dict[Entity, Any]] = {}
        self._getters: dict[type[Any], Callable[[Any], ComponentValues]] = {}
        # Component types -> the rows `query` returns for them; emptied on any change.
        self._queries: dict[tuple[type[Any], ...], tuple[tuple[Any, ...], ...]] = {}

    def create_entity(self, *components: object) -> Entity:
        entity = self._next_entity
        self._next_entity += 1
        for component in components:
            self.add_component(entity, component)
        return entity

    def add_component(self, entity: Entity, component: object) -> None:
        kind = type(component)
        store = self._stores.get(kind)
        if store is None:
            self._register(kind)
            store = self._stores[kind]
        store[entity] = component
        self._queries.clear()

    def remove_component(self, entity: Entity, kind: type[Any]) -> None:
        del self._stores[kind][entity]
        self._queries.clear()

    def delete_entity(self, entity: Entity) -> None:
        for store in self._stores.values():
            store.pop(entity, None)
        self._queries.clear()

    def component(self, entity: Entity, kind: type[C]) -> C:
        component: C = self._stores[kind][entity]
        return component

    def try_component(self, entity: Entity, kind: type[C]) -> C | None:
        store = self._stores.get(kind)
        return None if store is None else store.get(entity)

    def has_component(self, entity: Entity, kind: type[Any]) -> bool:
        store = self._stores.get(kind)
        return store is not None and entity in store

    def entities(self, kind: type[Any]) -> list[Entity]:
        return sorted(self._stores.get(kind, ()))

    @overload
    def query(self, first: type[C], /) -> Iterator[tuple[Entity, C]]: ...
    @overload
    def query(self, first: type[C], second: type[C2], /) -> Iterator[tuple[Entity, C, C2]]: ...
    @overload
    def query(
        self, first: type[C], second: type[C2], third: type[C3], /
    ) -> Iterator[tuple[Entity, C, C2, C3]]: ...
    @overload
    def query(
        self, first: type[C], second: type[C2], third: type[C3], fourth: type[C4], /
    ) -> Iterator[tuple[Entity, C, C2, C3, C4]]: ...
    @overload
    def query(
        self,
        first: type[C],
        second: type[C2],
        third: type[C3],
        fourth: type[C4],
        fifth: type[C5],
        /,
    ) -> Iterator[tuple[Entity, C, C2, C3, C4, C5]]: ...
    def query(self, *kinds: type[Any]) -> Iterator[tuple[Any, ...]]:
        """(entity, component, ...) for every entity that has all of `kinds`, in entity
        order. The components are the stored objects: systems write to them in place."""
        rows = self._queries.get(kinds)
        if rows is None:
            rows = self._queries[kinds] = self._rows(kinds)
        return iter(rows)

    def _rows(self, kinds: tuple[type[Any], ...]) -> tuple[tuple[Any, ...], ...]:
        columns = []
        for kind in kinds:
            store = self._stores.get(kind)
            if store is None:
                return ()
            columns.append(store)
        first, *rest = columns
        rows = []
        for entity in sorted(first):
            row = [entity, first[entity]]
            for column in rest:
                component = column.get(entity)
                if component is None:
                    break
                row.append(component)
            else:
                rows.append(tuple(row))
        # Rebuilt after every restore, so in a rollback's budget: plain loops, no generators.
        return tuple(rows)

    # -- rollback -------------------------------------------------------------------

    def snapshot(self) -> WorldSnapshot:
        """Every component's values as nested tuples: immutable, hashable, comparable."""
        getters = self._getters
        stores = tuple(
            (kind, tuple([(e, getters[kind](c)) for e, c in store.items()]))
            for kind, store in self._stores.items()
        )
        return self._next_entity, stores

    def restore(self, snap: WorldSnapshot) -> None:
        """Make this world exactly the one `snapshot` read (fresh component objects)."""
        next_entity, stores = snap
        self._next_entity = next_entity
        rebuilt: dict[type[Any], dict[Entity, Any]] = {}
        for kind, rows in stores:
            if kind not in self._getters:
                self._register(kind)
            rebuilt[kind] = {e: kind(*values) for e, values in rows}
        self._stores = rebuilt
        self._queries.clear()

    def _register(self, kind: type[Any]) -> None:
        names = [f.name for f in fields(kind)]
        self._stores[kind] = {}
        if len(names) > 1:
            self._getters[kind] = attrgetter(*names)
        elif not names:
            self._getters[kind] = lambda c: ()  # a tag component
        else:
            # attrgetter of one name returns the bare value; snapshots want a tuple.
            name = names[0]
            self._getters[kind] = lambda c: (getattr(c, name),)
