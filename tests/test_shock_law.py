"""The shock scale against the patent: formula (1), formula (2), Fig. 6, [0042], [0044]."""

from __future__ import annotations

import itertools
import math

import pytest

from game.sim.constants import SCALE_MAX, SCALE_MIN, TICK_SECONDS
from game.sim.fighters import FighterDef, Limb
from game.sim.shock import FIG6_SIGNS, ShockLaw, initial_velocity, scale, strength_from_peak
from game.sim.trace import shock_trace

TOLERANCE = 1e-9


def formula_1(s0: float, v0: float, k: float, omega: float, t: float) -> float:
    """The patent's law, written out independently of the game's code."""
    return math.exp(-k * t) * (s0 * math.cos(omega * t) + v0 / omega * math.sin(omega * t))


def trace(
    roster: dict[str, FighterDef],
    fighter: str,
    move: str,
    axis: str,
    ticks: int,
    rehit: int | None = None,
) -> tuple[dict[str, object], list[list[float]]]:
    result = shock_trace(roster, fighter, move, axis, ticks, rehit)
    params = result["params"]
    rows = result["scale"]
    assert isinstance(params, dict) and isinstance(rows, list)
    return params, rows


@pytest.mark.parametrize("axis", ["x", "y", "z"])
def test_trace_matches_formulas_1_and_2_for_every_fighter_and_move(
    roster: dict[str, FighterDef], axis: str
) -> None:
    for fid, fighter in roster.items():
        for move in fighter.attacks:
            params, rows = trace(roster, fid, move.name, axis, 150)
            k, omega, dt = params["k"], params["omega"], params["dt"]
            assert dt == TICK_SECONDS
            for i, row in enumerate(rows):
                for a in range(3):
                    expected = 1.0 + formula_1(params["s0"][a], params["v0"][a], k, omega, i * dt)
                    assert abs(row[a] - expected) <= TOLERANCE, (fid, move.name, axis, i, a)


def test_material_parameters_come_from_hardness_and_half_life(
    roster: dict[str, FighterDef],
) -> None:
    for fighter in roster.values():
        assert fighter.law.omega == pytest.approx(2 * math.pi * fighter.material.hardness_hz)
        assert fighter.law.k == pytest.approx(math.log(2) / (fighter.material.half_life_ms / 1e3))


@pytest.mark.parametrize("axis, index", [("x", 0), ("y", 1), ("z", 2)])
def test_fig6_signs_for_each_direction(
    roster: dict[str, FighterDef], axis: str, index: int
) -> None:
    expected = {0: (-1, +1, +1), 1: (+1, -1, +1), 2: (-1, +1, -1)}[index]
    assert FIG6_SIGNS[index] == expected
    params, rows = trace(roster, "kiko", "front_kick", axis, 10)
    v0 = params["v0"]
    assert [math.copysign(1, v) for v in v0] == list(expected)
    assert len({abs(v) for v in v0}) == 1  # the patent's equal magnitudes by default
    # +V swells first, -V squashes first.
    for a in range(3):
        assert (rows[1][a] - 1.0) * expected[a] > 0.0


def test_blow_from_the_top_squashes_y_then_over_swells(roster: dict[str, FighterDef]) -> None:
    """Figs. 7-9: Y squashes, recovers at half a period, over-swells; X, Z do the opposite."""
    params, rows = trace(roster, "bonbon", "axe_kick", "y", 40)
    half_period_ticks = math.pi / params["omega"] / params["dt"]  # 10 ticks at 3 Hz
    y = [r[1] - 1.0 for r in rows]
    assert min(y[1:5]) < 0.0 and y[int(half_period_ticks) + 3] > 0.0
    assert all(r[0] == pytest.approx(r[2]) for r in rows)
    assert (rows[3][0] - 1.0) > 0.0


def test_rehit_continues_without_a_jump(roster: dict[str, FighterDef]) -> None:
    """[0042]: S0 := current S, V0 := new value; the curve is continuous at the re-hit."""
    rehit = 7
    _, single = trace(roster, "kiko", "roundhouse_kick", "x", 60)
    params, double = trace(roster, "kiko", "roundhouse_kick", "x", 60, rehit)
    assert double[: rehit + 1] == single[: rehit + 1]
    k, omega, dt = params["k"], params["omega"], params["dt"]
    for a in range(3):
        s0 = double[rehit][a] - 1.0
        for i in range(rehit, 60):
            expected = 1.0 + formula_1(s0, params["v0"][a], k, omega, (i - rehit) * dt)
            assert abs(double[i][a] - expected) <= TOLERANCE
    # It really is a new shock, not the old curve.
    assert abs(double[rehit + 3][0] - single[rehit + 3][0]) > 0.01


def test_kicks_shock_harder_than_punches(roster: dict[str, FighterDef]) -> None:
    for fid, fighter in roster.items():
        punches = [m.attack for m in fighter.attacks if m.attack.limb is Limb.PUNCH]
        kicks = [m.attack for m in fighter.attacks if m.attack.limb is Limb.KICK]
        assert punches and kicks
        assert min(m.shock_strength for m in kicks) > max(m.shock_strength for m in punches)
        _, punch = trace(roster, fid, "jab_punch", "z", 40)
        _, kick = trace(roster, fid, "front_kick", "z", 40)
        amplitude = lambda rows: max(abs(v - 1.0) for r in rows for v in r)  # noqa: E731
        assert amplitude(kick) > amplitude(punch)


def test_each_material_has_its_period_and_decay(roster: dict[str, FighterDef]) -> None:
    settle: dict[str, float] = {}
    for fid, fighter in roster.items():
        params, rows = trace(roster, fid, "front_kick", "z", 240)
        dt, k, omega = params["dt"], params["k"], params["omega"]
        x = [r[0] - 1.0 for r in rows]
        # Zero crossings, interpolated between ticks, are half a period apart.
        crossings = []
        for i in range(1, len(x) - 1):
            if abs(x[i]) < 1e-12:  # a zero that falls on a tick (5 Hz: every 6 ticks)
                crossings.append(i * dt)
            elif x[i] * x[i + 1] < 0.0 and abs(x[i + 1]) >= 1e-12:
                crossings.append((i + x[i] / (x[i] - x[i + 1])) * dt)
        crossings = [c for c in crossings if c < 1.5]  # before it is lost in rounding
        assert len(crossings) >= 3, fid
        gaps = [b - a for a, b in itertools.pairwise(crossings)]
        period = 2.0 * sum(gaps) / len(gaps)
        assert 1.0 / period == pytest.approx(fighter.material.hardness_hz, rel=0.02), fid
        # S(t) e^{kt} / sin(wt) is constant: the envelope decays at exactly the rate k.
        ratios = [
            x[i] * math.exp(k * i * dt) / math.sin(omega * i * dt)
            for i in range(1, 60)
            if abs(math.sin(omega * i * dt)) > 0.3
        ]
        assert max(ratios) - min(ratios) < 1e-7 * abs(ratios[0]), fid
        # Half-life of the envelope is the designer's number.
        assert math.log(2) / k * 1e3 == pytest.approx(fighter.material.half_life_ms)
        last_big = max(i for i, v in enumerate(x) if abs(v) > 0.01)
        settle[fighter.material.name] = last_big * dt
    # Harder, more viscous materials settle sooner.
    assert settle["rubber"] > settle["wood"] > settle["metal"]


def test_pancake_state(roster: dict[str, FighterDef]) -> None:
    """[0044]: S0x = S0y = c > 0, S0z = 0, recovering by the material's own law."""
    move = roster["kiko"].moves["double_palm_punch"].attack
    assert move.pancake is not None
    params, rows = trace(roster, "kiko", "double_palm_punch", "z", 90)
    c = move.pancake[1]
    assert params["s0"] == [c, c, 0.0]
    assert params["v0"] == [0.0, 0.0, 0.0]
    assert rows[0] == [1.0 + c, 1.0 + c, 1.0]
    assert all(r[2] == 1.0 for r in rows)
    assert abs(rows[-1][0] - 1.0) < 0.01  # recovered


def test_exact_step_matches_closed_form_for_ten_seconds() -> None:
    law = ShockLaw.from_material(5.0, 87.0)
    s, u = (0.0, 0.1, -0.05), (3.0, -2.0, 1.5)
    s0, v0 = s, u
    worst = 0.0
    for i in range(1, 601):
        s, u = law.advance(s, u)
        for a in range(3):
            worst = max(worst, abs(s[a] - law.closed_form(s0[a], v0[a], i * TICK_SECONDS)))
    assert worst < 1e-15


def test_scale_never_flips_or_vanishes_under_a_storm_of_rehits(
    roster: dict[str, FighterDef],
) -> None:
    for fighter in roster.values():
        law = fighter.law
        v0 = initial_velocity((0.0, 1.0, 0.0), strength_from_peak(0.5), False)
        s, u = (0.0, 0.0, 0.0), (0.0, 0.0, 0.0)
        lowest, highest = 1.0, 1.0
        for i in range(600):
            s, u = law.advance(s, u)
            if i % 3 == 0:
                u = v0
            out = scale(s)
            lowest, highest = min(lowest, *out), max(highest, *out)
        assert lowest >= SCALE_MIN and highest <= SCALE_MAX
        assert lowest < 0.85  # a real storm
    # Whatever the state, the drawn scale stays in range and positive.
    assert scale((-3.0, 0.2, 9.0)) == (SCALE_MIN, 1.2, SCALE_MAX)


def test_volume_keeping_variant_is_an_option_with_2_1_1_magnitudes() -> None:
    default = initial_velocity((0.0, -1.0, 0.0), 4.0, False)
    keeping = initial_velocity((0.0, -1.0, 0.0), 4.0, True)
    assert default == (4.0, -4.0, 4.0)
    assert keeping == (2.0, -4.0, 2.0)
