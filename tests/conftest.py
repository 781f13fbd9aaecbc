"""Shared fixtures: the fixture roster for rules tests, the shipped roster for tests of the
shipped game, a machine without a display, and one offscreen GL context for the GL tests."""

from __future__ import annotations

import os
from typing import Any

import pytest
from hypothesis import HealthCheck, settings

from game.sim.fighters import FighterDef, load_roster
from tests.fixtures import load_fixture_roster

# The fuzz suite's profiles (tests/test_fuzz.py): "ci", short and the same every run (a
# fixed seed, no example database), the default; "long", for a developer hunting
# (CHIBI_FUZZ=long .venv/bin/python -m pytest tests/test_fuzz.py).
_FUZZ = {"deadline": None, "suppress_health_check": [HealthCheck.function_scoped_fixture]}
settings.register_profile("ci", max_examples=25, derandomize=True, database=None, **_FUZZ)
settings.register_profile("long", max_examples=1500, **_FUZZ)
settings.load_profile(os.environ.get("CHIBI_FUZZ", "ci"))


@pytest.fixture(scope="session")
def roster() -> dict[str, FighterDef]:
    """The fixture roster (tests/fixtures/): the rules tests' fighters, which tuning the
    shipped ones does not change."""
    return load_fixture_roster()


@pytest.fixture(scope="session")
def shipped_roster() -> dict[str, FighterDef]:
    """The fighters in assets/, models included: for tests about the shipped game."""
    return load_roster()


DISPLAY_VARIABLES = ("DISPLAY", "WAYLAND_DISPLAY")


@pytest.fixture
def no_display(monkeypatch: pytest.MonkeyPatch) -> None:
    """The test runs as on a machine without a display, whatever this one has: glfw finds
    neither an X server nor a Wayland compositor to open a window on."""
    for name in DISPLAY_VARIABLES:
        monkeypatch.delenv(name, raising=False)


@pytest.fixture(scope="session")
def gl_context() -> Any:
    """One offscreen EGL context for every GL test; skip them all where there is none."""
    from game.render.gl import RenderError, create_offscreen_context

    try:
        ctx = create_offscreen_context()
    except RenderError as exc:
        pytest.skip(f"no EGL/OpenGL here: {exc}")
    yield ctx
    ctx.release()


@pytest.fixture(scope="session")
def target(gl_context: Any, shipped_roster: dict[str, FighterDef]) -> Any:
    """A 640x360 offscreen renderer (the goldens' size) of the shipped fighters (their
    models) on the shared context."""
    from game.render.offscreen import OffscreenTarget
    from tests.images import GOLDEN_SIZE

    target = OffscreenTarget(shipped_roster, GOLDEN_SIZE, ctx=gl_context)
    yield target
    target.release()


@pytest.fixture(autouse=True)
def _gl_test(request: pytest.FixtureRequest) -> Any:
    """A GL test runs with the shared context current (commands under test may make and
    release contexts of their own) and must leave no GL error behind, as moderngl's own
    conftest checks."""
    if "gl_context" not in request.fixturenames:
        yield
        return
    ctx = request.getfixturevalue("gl_context")
    with ctx:
        yield
        assert ctx.error == "GL_NO_ERROR"
