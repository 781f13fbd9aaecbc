"""Shared fixtures: the shipped roster, loaded once per test session."""

from __future__ import annotations

import pytest

from game.sim.fighters import FighterDef, load_roster


@pytest.fixture(scope="session")
def roster() -> dict[str, FighterDef]:
    return load_roster()
