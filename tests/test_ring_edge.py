"""The ring's edge: a fighter is in the ring or out of it, never half-sunk into it.

Rules (README, "How a fight works"): walking, guarding and reeling from a blow that does
not knock down stop at the edge; crossing it by a knockdown blow's flight or a throw is a
ring-out; a fighter lying across the edge is in while its centre is
on the ring (and is slid in until all of it lies on the ring), out once its centre is past
it; a fighter out of the ring falls to the outside floor clear of the ring's wall.
"""

from __future__ import annotations

from game.sim import events as ev
from game.sim.components import Action, Motion, Transform
from game.sim.constants import OUTSIDE_FLOOR_M
from game.sim.fighters import FighterDef
from game.sim.inputs import DOWN, FORWARD, GUARD, KICK, PUNCH
from game.sim.kinds import ActionKind
from game.sim.state import GameState
from game.sim.step import step
from tests.scenario import cpu_session, fight_state, hold, of_type, place


def t_of(state: GameState, player: int) -> Transform:
    return state.world.component(state.fighters[player], Transform)


def in_or_out(state: GameState, player: int) -> str:
    """ "in" (on the ring's surface, centre inside), "out" (centre past the edge), or what
    is wrong."""
    t = t_of(state, player)
    half = state.config.ring_half_size_m
    inside = abs(t.x) <= half and abs(t.z) <= half
    if inside:
        return "in" if t.y >= 0.0 else f"sunk into the ring at y={t.y:.3f}"
    return "out"


def test_blocking_against_the_edge_does_not_sink_into_the_ring(
    roster: dict[str, FighterDef],
) -> None:
    """The bug: blockstun's push-back took the guard over the edge, it began to fall and was
    clamped back onto the edge, sinking until its head was out of reach of punches."""
    state = fight_state(roster)
    half = state.config.ring_half_size_m
    place(state, half - 0.62, half)
    hold(state, 0, GUARD, 3)
    for _ in range(6):
        hold(state, PUNCH, GUARD, 1)
        for _ in range(24):
            hold(state, FORWARD, GUARD, 1)
            assert in_or_out(state, 1) == "in", f"tick {state.tick}"
            assert state.world.component(state.fighters[1], Motion).grounded
    # Still standing on the ring at its edge, and a jab still reaches the head.
    assert t_of(state, 1).y == 0.0
    events = hold(state, PUNCH, 0, 1) + hold(state, 0, 0, 20)
    assert [h.part for h in of_type(events, ev.Hit)] == ["head"]


def test_walking_stops_at_the_edge(roster: dict[str, FighterDef]) -> None:
    state = fight_state(roster, distance=3.0)
    half = state.config.ring_half_size_m
    place(state, half - 0.3, -half + 0.3)
    for _ in range(120):
        step(state, (0, 0))  # p1 faces away from p2 after place(): walk back is "F" here
    t_of(state, 0).facing_x = 1.0
    for _ in range(120):
        step(state, (FORWARD, 0))
        assert in_or_out(state, 0) == "in"
    assert t_of(state, 0).x <= half


def test_a_blow_that_does_not_knock_down_stops_a_reeling_fighter_at_the_edge(
    roster: dict[str, FighterDef],
) -> None:
    state = fight_state(roster)
    half = state.config.ring_half_size_m
    place(state, half - 0.62, half - 0.01)
    events = hold(state, KICK, 0, 1)
    for _ in range(30):
        events += hold(state, 0, 0, 1)
        assert in_or_out(state, 1) == "in", f"tick {state.tick}"
    assert of_type(events, ev.Hit)
    assert not of_type(events, ev.RingOut)
    assert t_of(state, 1).x == half  # pushed back onto the edge, not over it


def test_a_knockdown_blow_carries_a_fighter_over_the_edge(
    roster: dict[str, FighterDef],
) -> None:
    state = fight_state(roster)
    half = state.config.ring_half_size_m
    place(state, half - 0.62, half - 0.01)
    events = hold(state, PUNCH | KICK, 0, 1) + hold(state, 0, 0, 60)
    (hit,) = of_type(events, ev.Hit)
    assert hit.knockdown
    assert [e.player for e in of_type(events, ev.RingOut)] == [1]
    assert in_or_out(state, 1) == "out"


def test_out_of_the_ring_a_fighter_falls_clear_of_the_wall_and_gets_up_there(
    roster: dict[str, FighterDef],
) -> None:
    state = fight_state(roster, ("kiko", "tetsu"))
    half = state.config.ring_half_size_m
    place(state, half - 0.3 - 0.62, half - 0.3)
    events = hold(state, PUNCH | KICK, 0, 1)
    tetsu = roster["tetsu"]
    kinds = set()
    while not (state.match.phase == "round_over" and state.match.phase_ticks >= 145):
        assert state.tick < 1000
        events += hold(state, 0, 0, 1)
        t = t_of(state, 1)
        assert in_or_out(state, 1) in ("in", "out")
        if state.world.component(state.fighters[1], Motion).grounded and t.y < 0.0:
            # On the outside floor: the body is clear of the ring's side wall.
            assert t.x >= half + tetsu.push_radius_m - 1e-9
        kinds.add(state.world.component(state.fighters[1], Action).kind)
    assert [e.player for e in of_type(events, ev.RingOut)] == [1]
    assert {ActionKind.DOWN, ActionKind.GETUP} <= kinds
    t = t_of(state, 1)
    assert t.y == OUTSIDE_FLOOR_M
    # Standing again after the round, outside the ring and clear of its side.
    assert state.world.component(state.fighters[1], Action).kind is ActionKind.IDLE
    assert t.x >= half + tetsu.push_radius_m - 1e-9


def test_a_fighter_knocked_down_across_the_edge_is_slid_in_whole(
    roster: dict[str, FighterDef],
) -> None:
    """Its centre lands on the ring: in, and slid in until its head no longer hangs over."""
    state = fight_state(roster, ("kiko", "tetsu"))
    half = state.config.ring_half_size_m
    tetsu = roster["tetsu"]
    back, _ = tetsu.lying_reach_m
    # Knocked back about 0.5 m by the double palm: the centre lands inside, the head past.
    place(state, half - 1.45, half - 0.83)
    events = hold(state, PUNCH | KICK, 0, 1)
    for _ in range(200):
        events += hold(state, 0, 0, 1)
        if state.world.component(state.fighters[1], Action).kind is ActionKind.DOWN:
            break
    assert of_type(events, ev.Knockdown)
    assert not of_type(events, ev.RingOut)
    landed_x = t_of(state, 1).x
    assert landed_x + back > half, "the test needs a fighter lying across the edge"
    hold(state, 0, 0, 30)
    t = t_of(state, 1)
    assert in_or_out(state, 1) == "in"
    assert t.x + back <= half + 1e-9  # lying wholly on the ring (the head points at the edge)
    assert t.x < landed_x


def test_a_crouching_fighter_at_the_edge_stays_on_the_ring(roster: dict[str, FighterDef]) -> None:
    state = fight_state(roster)
    half = state.config.ring_half_size_m
    place(state, half - 0.62, half)
    for _ in range(5):
        hold(state, DOWN | KICK, DOWN | GUARD, 1)
        for _ in range(30):
            hold(state, 0, DOWN | GUARD, 1)
            assert in_or_out(state, 1) == "in"


def test_in_cpu_matches_nobody_is_ever_sunk_into_the_ring_or_inside_its_wall(
    roster: dict[str, FighterDef],
) -> None:
    for seed, fighters in ((21, ("kiko", "tetsu")), (22, ("bonbon", "kiko"))):
        session = cpu_session(roster, fighters, ("hard", "normal"), seed=seed)
        state = session.state
        half = state.config.ring_half_size_m
        while not session.over and session.tick < 20_000:
            session.advance()
            for p in (0, 1):
                t = t_of(state, p)
                assert in_or_out(state, p) in ("in", "out"), f"tick {state.tick}"
                grounded = state.world.component(state.fighters[p], Motion).grounded
                if grounded and t.y < 0.0:
                    radius = roster[fighters[p]].push_radius_m
                    assert max(abs(t.x), abs(t.z)) >= half + radius - 1e-9, f"tick {state.tick}"
        assert state.match.phase == "match_over"
