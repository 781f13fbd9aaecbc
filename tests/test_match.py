"""Match rules driven by scripted inputs: timer, KO, ring-out, rounds, spacing, hitstop, falls."""

from __future__ import annotations

import itertools
from collections.abc import Callable, Mapping
from typing import TypeVar

import pytest

from game.sim import events as ev
from game.sim.components import Action, Freeze, Health, Motion, Shock, Transform
from game.sim.constants import ROUND_INTRO_TICKS, ROUND_OVER_TICKS
from game.sim.fighters import FighterDef
from game.sim.geometry import floor_distance
from game.sim.inputs import ALL_BUTTONS, FORWARD, GUARD, KICK, NEUTRAL, PUNCH, UP, TickInput
from game.sim.kinds import RULES, ActionKind
from game.sim.state import GameState, MatchConfig, new_game
from game.sim.step import step
from tests.scenario import cpu_session

Roster = Mapping[str, FighterDef]
# (state, player) -> buttons, like game.runner's controllers.
Policy = Callable[[GameState, int], int]
# A ring too big to fall out of: for fights that must end by KO.
BIG_RING = 50.0
T = TypeVar("T")


# -- helpers ---------------------------------------------------------------------------------


def run(state: GameState, tick_input: TickInput, ticks: int) -> list[ev.Event]:
    out: list[ev.Event] = []
    for _ in range(ticks):
        out.extend(step(state, tick_input))
    return out


def of_type(events: list[ev.Event], kind: type[T]) -> list[T]:
    return [e for e in events if isinstance(e, kind)]


def fight_state(
    roster: Roster,
    fighters: tuple[str, str] = ("kiko", "tetsu"),
    *,
    config: MatchConfig | None = None,
    seed: int = 3,
) -> GameState:
    state = new_game(roster, fighters, seed=seed, config=config)
    events = run(state, NEUTRAL, ROUND_INTRO_TICKS)
    assert state.match.phase == "fight"
    assert of_type(events, ev.Fight) == [ev.Fight(ROUND_INTRO_TICKS - 1, 1)]
    return state


def place(state: GameState, x1: float, x2: float) -> None:
    """Stand p1 at x1 facing +x and p2 at x2 facing -x (x1 < x2), both on the floor."""
    t1 = state.world.component(state.fighters[0], Transform)
    t2 = state.world.component(state.fighters[1], Transform)
    t1.x, t1.y, t1.z, t1.facing_x, t1.facing_z = x1, 0.0, 0.0, 1.0, 0.0
    t2.x, t2.y, t2.z, t2.facing_x, t2.facing_z = x2, 0.0, 0.0, -1.0, 0.0


def transform(state: GameState, player: int) -> Transform:
    return state.world.component(state.fighters[player], Transform)


def action(state: GameState, player: int) -> Action:
    return state.world.component(state.fighters[player], Action)


def health(state: GameState, player: int) -> Health:
    return state.world.component(state.fighters[player], Health)


def distance(state: GameState) -> float:
    a, b = transform(state, 0), transform(state, 1)
    return floor_distance(a.x, a.z, b.x, b.z)


def body(state: GameState, player: int) -> tuple[object, ...]:
    """Everything about a fighter that input could change, except the Controls record."""
    e = state.fighters[player]
    w = state.world
    return tuple(
        w.component(e, kind) for kind in (Transform, Motion, Action, Health, Freeze, Shock)
    )


def jabber(reach: float = 0.66) -> Policy:
    """Walk in; once close, press punch every other tick (the buffer keeps jabs coming)."""

    def policy(state: GameState, player: int) -> int:
        if distance(state) > reach:
            return FORWARD
        return PUNCH if state.tick % 2 == 0 else 0

    return policy


def idle(state: GameState, player: int) -> int:
    return 0


def play(
    state: GameState,
    policies: tuple[Policy, Policy],
    *,
    until: Callable[[GameState, list[ev.Event]], bool],
    max_ticks: int,
    each: Callable[[GameState, list[ev.Event]], None] | None = None,
) -> list[ev.Event]:
    out: list[ev.Event] = []
    for _ in range(max_ticks):
        tick_input = (policies[0](state, 0), policies[1](state, 1))
        events = step(state, tick_input)
        out.extend(events)
        if each is not None:
            each(state, events)
        if until(state, events):
            return out
    raise AssertionError(f"condition not reached in {max_ticks} ticks")


def round_ended(state: GameState, events: list[ev.Event]) -> bool:
    return any(isinstance(e, ev.RoundEnd) for e in events)


# -- (a) the round timer -----------------------------------------------------------------------


def test_time_over_with_equal_health_is_a_draw_and_two_draws_end_the_match(
    roster: Roster,
) -> None:
    config = MatchConfig(round_seconds=2, rounds_to_win=2)
    state = new_game(roster, ("kiko", "kiko"), seed=5, config=config)
    round_ticks = 2 * 60
    all_events: list[ev.Event] = []
    while state.match.phase != "match_over":
        assert state.tick < 2000, "the match never ended"
        all_events.extend(step(state, NEUTRAL))

    fights = of_type(all_events, ev.Fight)
    starts = of_type(all_events, ev.RoundStart)
    ends = of_type(all_events, ev.RoundEnd)
    assert [(s.tick, s.round) for s in starts] == [
        (0, 1),
        (ROUND_INTRO_TICKS - 1 + round_ticks + ROUND_OVER_TICKS + 1, 2),
    ]
    assert [f.round for f in fights] == [1, 2]
    for start, fight in zip(starts, fights, strict=True):
        assert fight.tick == start.tick + ROUND_INTRO_TICKS - 1
    assert [(e.round, e.winner, e.reason) for e in ends] == [
        (1, "draw", "time"),
        (2, "draw", "time"),
    ]
    # Exactly round_seconds * 60 fight ticks: the round ends on the 120th tick after FIGHT!.
    for fight, end in zip(fights, ends, strict=True):
        assert end.tick - fight.tick == round_ticks
    assert [r.ticks for r in state.match.results] == [round_ticks, round_ticks]
    # A drawn round counts for both: 2-2 after two draws, and the match is a draw.
    assert state.match.wins == (2, 2)
    assert state.match.winner == "draw"
    assert of_type(all_events, ev.MatchEnd) == [
        ev.MatchEnd(ends[1].tick + ROUND_OVER_TICKS, "draw")
    ]
    assert state.match.phase == "match_over"
    assert not of_type(all_events, ev.Hit)
    assert not of_type(all_events, ev.KO)


def test_timer_counts_down_one_per_fight_tick_and_round_ends_no_earlier(roster: Roster) -> None:
    config = MatchConfig(round_seconds=2)
    state = fight_state(roster, config=config)
    assert state.match.timer_ticks == 120
    for n in range(1, 120):
        events = step(state, NEUTRAL)
        assert not of_type(events, ev.RoundEnd), f"ended after {n} ticks"
        assert state.match.timer_ticks == 120 - n
        assert state.match.phase == "fight"
    events = step(state, NEUTRAL)
    assert [(e.winner, e.reason) for e in of_type(events, ev.RoundEnd)] == [("draw", "time")]
    assert state.match.phase == "round_over"
    assert state.match.wins == (1, 1)
    assert state.match.winner is None  # one draw is not yet a match with rounds_to_win=2


def test_timer_does_not_run_during_the_intro(roster: Roster) -> None:
    state = new_game(roster, ("kiko", "tetsu"), config=MatchConfig(round_seconds=2))
    run(state, NEUTRAL, ROUND_INTRO_TICKS - 1)
    assert state.match.phase == "intro"
    assert state.match.timer_ticks == 120


# -- (b) time over with unequal health ---------------------------------------------------------


@pytest.mark.parametrize(
    ("hp1", "hp2", "winner"),
    [
        # kiko has 110 hp, tetsu 120: the share of each one's maximum decides, not raw hp.
        (60, 62, "p1"),  # 54.5 % against 51.7 %
        (50, 60, "p2"),  # 45.5 % against 50 %
        (55, 60, "draw"),  # 50 % each
        (110, 119, "p1"),
        (1, 2, "p2"),
    ],
)
def test_time_over_goes_to_the_larger_share_of_health(
    roster: Roster, hp1: int, hp2: int, winner: str
) -> None:
    assert roster["kiko"].health == 110 and roster["tetsu"].health == 120
    state = fight_state(roster, ("kiko", "tetsu"), config=MatchConfig(round_seconds=1))
    health(state, 0).hp = hp1
    health(state, 1).hp = hp2
    events = run(state, NEUTRAL, 60)
    assert [(e.winner, e.reason) for e in of_type(events, ev.RoundEnd)] == [(winner, "time")]
    expected_wins = {"p1": (1, 0), "p2": (0, 1), "draw": (1, 1)}[winner]
    assert state.match.wins == expected_wins


def test_time_over_after_a_real_hit_goes_to_the_hitter(roster: Roster) -> None:
    state = fight_state(roster, ("bonbon", "bonbon"), config=MatchConfig(round_seconds=3))
    place(state, -0.31, 0.31)
    events = run(state, (PUNCH, 0), 1) + run(state, NEUTRAL, 3 * 60 - 1)
    hits = of_type(events, ev.Hit)
    assert len(hits) == 1 and hits[0].attacker == 0
    assert health(state, 1).hp < health(state, 0).hp == roster["bonbon"].health
    assert [(e.winner, e.reason) for e in of_type(events, ev.RoundEnd)] == [("p1", "time")]


# -- (c) KO ------------------------------------------------------------------------------------


def test_ko_by_repeated_jabs(roster: Roster) -> None:
    state = fight_state(roster, ("kiko", "tetsu"), config=MatchConfig(ring_half_size_m=BIG_RING))
    max_hp = health(state, 1).hp
    seen: list[int] = []

    def check(s: GameState, events: list[ev.Event]) -> None:
        for p in (0, 1):
            assert 0 <= health(s, p).hp <= health(s, p).max_hp
        seen.append(health(s, 1).hp)

    events = play(state, (jabber(), idle), until=round_ended, max_ticks=3000, each=check)
    hits = of_type(events, ev.Hit)
    assert hits and all(h.attacker == 0 and h.defender == 1 for h in hits)
    assert sum(h.damage for h in hits) >= max_hp
    assert health(state, 1).hp == 0
    assert health(state, 0).hp == health(state, 0).max_hp
    assert of_type(events, ev.KO) == [ev.KO(hits[-1].tick, 1)]
    assert hits[-1].knockdown  # the final blow knocks down
    (end,) = of_type(events, ev.RoundEnd)
    assert (end.round, end.winner, end.reason) == (1, "p1", "ko")
    assert end.tick == hits[-1].tick
    assert state.match.wins == (1, 0)
    assert state.match.phase == "round_over"
    assert not of_type(events, ev.RingOut)
    # Health only ever goes down (and, checked every tick above, never below zero).
    assert all(a >= b for a, b in itertools.pairwise(seen))
    assert seen[-1] == 0
    # The KO'd fighter is launched, then stays down through the round-over pause.
    assert action(state, 1).kind is ActionKind.LAUNCHED
    later = run(state, NEUTRAL, ROUND_OVER_TICKS - 1)
    assert of_type(later, ev.Knockdown)
    assert action(state, 1).kind is ActionKind.DOWN
    assert health(state, 1).hp == 0


def test_overkill_blow_clamps_health_at_zero(roster: Roster) -> None:
    state = fight_state(roster, ("kiko", "tetsu"))
    place(state, -0.31, 0.31)
    health(state, 1).hp = 1  # a jab does 5: 1 - 5 must not go negative
    events = run(state, (PUNCH, 0), 1) + run(state, NEUTRAL, 20)
    assert len(of_type(events, ev.Hit)) == 1
    assert health(state, 1).hp == 0
    assert [(e.winner, e.reason) for e in of_type(events, ev.RoundEnd)] == [("p1", "ko")]
    assert of_type(events, ev.KO)[0].player == 1


def test_double_ko_is_a_draw(roster: Roster) -> None:
    state = fight_state(roster, ("kiko", "kiko"))
    place(state, -0.31, 0.31)
    health(state, 0).hp = health(state, 1).hp = 1
    # Identical jabs on the same tick trade: both land.
    events = run(state, (PUNCH, PUNCH), 1) + run(state, NEUTRAL, 20)
    assert len(of_type(events, ev.Hit)) == 2
    assert sorted(k.player for k in of_type(events, ev.KO)) == [0, 1]
    assert [(e.winner, e.reason) for e in of_type(events, ev.RoundEnd)] == [("draw", "double_ko")]
    assert state.match.wins == (1, 1)


# -- (d) ring-out ------------------------------------------------------------------------------


def test_ring_out_by_the_knockdown_blow(roster: Roster) -> None:
    state = fight_state(roster, ("kiko", "tetsu"))
    half = state.config.ring_half_size_m
    place(state, half - 0.3 - 0.62, half - 0.3)
    assert roster["kiko"].commands[(False, "", PUNCH | KICK)] == "double_palm_punch"
    events = play(
        state,
        (lambda s, p: PUNCH | KICK if s.tick % 2 == 0 else 0, idle),
        until=round_ended,
        max_ticks=200,
    )
    hits = of_type(events, ev.Hit)
    assert [(h.attacker, h.move, h.knockdown) for h in hits] == [(0, "double_palm_punch", True)]
    (end,) = of_type(events, ev.RoundEnd)
    assert (end.winner, end.reason) == ("p1", "ring_out")
    assert of_type(events, ev.RingOut) == [ev.RingOut(end.tick, 1)]
    assert abs(transform(state, 1).x) > half
    assert abs(transform(state, 0).x) <= half
    # Not a KO: health is left.
    assert health(state, 1).hp > 0
    assert not of_type(events, ev.KO)
    assert state.match.wins == (1, 0)


def test_repeated_blows_drive_a_fighter_to_the_edge_and_a_knockdown_rings_it_out(
    roster: Roster,
) -> None:
    state = fight_state(roster, ("kiko", "tetsu"))
    half = state.config.ring_half_size_m
    place(state, half - 1.5, half - 0.7)
    # Jabs drive p2 back to the edge and keep it there: never over it.
    events = play(
        state,
        (jabber(), idle),
        until=lambda s, _: transform(s, 1).x >= half,
        max_ticks=2000,
    )
    jab = jabber()
    for _ in range(120):
        events += step(state, (jab(state, 0), 0))
    assert not of_type(events, ev.RingOut)
    assert transform(state, 1).x == half
    # The double palm (P+K) knocks it down and over.
    play(state, (idle, idle), until=lambda s, _: action(s, 0).kind is ActionKind.IDLE, max_ticks=60)
    events = play(state, (lambda s, p: PUNCH | KICK, idle), until=round_ended, max_ticks=300)
    (end,) = of_type(events, ev.RoundEnd)
    assert (end.winner, end.reason) == ("p1", "ring_out")
    assert of_type(events, ev.RingOut) == [ev.RingOut(end.tick, 1)]
    assert health(state, 1).hp > 0


def test_walking_into_the_edge_is_no_ring_out(roster: Roster) -> None:
    state = fight_state(roster, ("kiko", "tetsu"), config=MatchConfig(round_seconds=3))
    half = state.config.ring_half_size_m
    events = run(state, (0, FORWARD), 1) + run(state, (FORWARD, 0), 3 * 60 - 1)
    # p1 walked the full length and pushed p2 (idle) back to the rope: neither fell out.
    assert abs(transform(state, 1).x) <= half
    assert abs(transform(state, 0).x) <= half
    assert [(e.winner, e.reason) for e in of_type(events, ev.RoundEnd)] == [("draw", "time")]
    assert not of_type(events, ev.RingOut)


# -- (e) best of three -------------------------------------------------------------------------


def test_best_of_three(roster: Roster) -> None:
    config = MatchConfig(ring_half_size_m=BIG_RING, rounds_to_win=2)
    state = new_game(roster, ("kiko", "kiko"), seed=9, config=config)
    attackers = {1: 0, 2: 1, 3: 0}  # p1 wins rounds 1 and 3, p2 round 2
    jab = jabber()

    def policy(s: GameState, player: int) -> int:
        return jab(s, player) if attackers.get(s.match.round) == player else 0

    events: list[ev.Event] = []
    wins_after: list[tuple[int, int]] = []
    while state.match.phase != "match_over":
        assert state.tick < 10_000, "the match never ended"
        got = step(state, (policy(state, 0), policy(state, 1)))
        if of_type(got, ev.RoundEnd):
            wins_after.append(state.match.wins)
            assert state.match.phase == "round_over"
        events.extend(got)

    ends = of_type(events, ev.RoundEnd)
    assert [(e.round, e.winner, e.reason) for e in ends] == [
        (1, "p1", "ko"),
        (2, "p2", "ko"),
        (3, "p1", "ko"),
    ]
    assert wins_after == [(1, 0), (1, 1), (2, 1)]
    assert [r.winner for r in state.match.results] == ["p1", "p2", "p1"]
    assert [r.round for r in state.match.results] == [1, 2, 3]
    assert [s.round for s in of_type(events, ev.RoundStart)] == [1, 2, 3]
    assert [f.round for f in of_type(events, ev.Fight)] == [1, 2, 3]
    assert state.match.winner == "p1"
    assert state.match.phase == "match_over"
    assert of_type(events, ev.MatchEnd) == [ev.MatchEnd(ends[-1].tick + ROUND_OVER_TICKS, "p1")]
    # Each new round starts at full health.
    assert health(state, 1).hp == 0  # the match ended, no new round was set up
    # Nothing more happens after the match is over.
    tick = state.tick
    after = run(state, (PUNCH, PUNCH), 30)
    assert not of_type(after, ev.RoundStart) and not of_type(after, ev.Hit)
    assert state.match.phase == "match_over" and state.tick == tick + 30


def test_new_round_resets_fighters(roster: Roster) -> None:
    config = MatchConfig(round_seconds=1)
    state = fight_state(roster, ("kiko", "tetsu"), config=config)
    health(state, 0).hp = 10
    transform(state, 1).x = 2.0
    run(state, NEUTRAL, 60 + ROUND_OVER_TICKS)
    assert state.match.round == 2 and state.match.phase == "intro"
    assert state.match.wins == (0, 1)
    assert health(state, 0).hp == roster["kiko"].health
    assert (transform(state, 0).x, transform(state, 1).x) == (-1.0, 1.0)
    assert state.match.timer_ticks == 60


# -- (f) spacing and the ring edge in CPU matches ----------------------------------------------


@pytest.mark.parametrize(
    ("fighters", "levels", "seed"),
    [
        (("kiko", "tetsu"), ("normal", "hard"), 11),
        (("bonbon", "kiko"), ("hard", "hard"), 12),
        (("tetsu", "bonbon"), ("easy", "normal"), 13),
    ],
)
def test_fighters_never_overlap_and_stay_in_the_ring(
    roster: Roster, fighters: tuple[str, str], levels: tuple[str, str], seed: int
) -> None:
    session = cpu_session(roster, fighters, levels, seed=seed)
    state = session.state
    reach = roster[fighters[0]].push_radius_m + roster[fighters[1]].push_radius_m
    half = state.config.ring_half_size_m
    knocked_out = [False, False]
    closest = [float("inf")]

    def check(s: GameState, events: list[ev.Event]) -> None:
        kinds = (action(s, 0).kind, action(s, 1).kind)
        d = distance(s)
        # Lying, flying and carried fighters (kinds.RULES' pass_through) pass over the
        # other: a back throw swings its victim over the thrower's head.
        if not any(RULES[kind].pass_through for kind in kinds):
            assert d >= reach - 1e-9, f"tick {s.tick}: overlap {d:.4f} < {reach} ({kinds})"
        closest[0] = min(closest[0], d)
        for e in events:
            if isinstance(e, ev.RingOut):
                knocked_out[e.player] = True
                # Only a blow sends a fighter out: it is reeling, not walking.
                assert not RULES[kinds[e.player]].kept_in_ring
        if s.match.phase == "intro":
            knocked_out[:] = [False, False]
        for p in (0, 1):
            t = transform(s, p)
            inside = abs(t.x) <= half + 1e-9 and abs(t.z) <= half + 1e-9
            if RULES[kinds[p]].kept_in_ring and not knocked_out[p]:
                assert inside, f"tick {s.tick}: p{p + 1} {kinds[p]} outside at {t.x:.3f}"

    while not session.over and session.tick < 20_000:
        check(state, session.advance())
    assert state.match.phase == "match_over"
    assert closest[0] < reach + 0.15  # the fighters really did close in


def test_fighters_walking_into_each_other_never_overlap(roster: Roster) -> None:
    state = fight_state(roster, ("bonbon", "tetsu"))
    reach = roster["bonbon"].push_radius_m + roster["tetsu"].push_radius_m
    scripts = [(FORWARD, FORWARD), (FORWARD, 0), (FORWARD | UP, FORWARD), (0, FORWARD | UP)]
    touching = 0
    for p1, p2 in scripts:
        place(state, -0.5, 0.5)
        for _ in range(90):
            step(state, (p1, p2))
            d = distance(state)
            assert d >= reach - 1e-9, f"{(p1, p2)}: overlap {d:.4f} < {reach}"
            touching += d < reach + 1e-6
    assert touching > 100  # they really were pressed together


def test_push_apart_against_the_rope(roster: Roster) -> None:
    """Pressed against the edge, the walker cannot push the other out or through."""
    state = fight_state(roster, ("tetsu", "tetsu"))
    half = state.config.ring_half_size_m
    reach = 2 * roster["tetsu"].push_radius_m
    place(state, half - reach - 0.2, half - 0.05)
    for _ in range(120):
        step(state, (FORWARD, 0))
        assert distance(state) >= reach - 1e-9
        assert transform(state, 1).x <= half
    assert transform(state, 1).x == pytest.approx(half)


# -- (g) the intro ignores input ---------------------------------------------------------------


@pytest.mark.parametrize(
    "pattern",
    [
        lambda t: ALL_BUTTONS,
        lambda t: ALL_BUTTONS if t % 2 else 0,
        lambda t: (FORWARD, UP | FORWARD, PUNCH, KICK, PUNCH | KICK, GUARD, 0)[t % 7],
    ],
    ids=["all_held", "mash_all", "mixed"],
)
def test_round_intro_ignores_input(roster: Roster, pattern: Callable[[int], int]) -> None:
    idle_state = new_game(roster, ("kiko", "tetsu"), seed=2)
    busy_state = new_game(roster, ("kiko", "tetsu"), seed=2)
    for t in range(ROUND_INTRO_TICKS):
        assert busy_state.match.phase == "intro"
        a = step(idle_state, NEUTRAL)
        b = step(busy_state, (pattern(t), pattern(t + 3)))
        assert a == b
        for p in (0, 1):
            assert body(idle_state, p) == body(busy_state, p), f"intro tick {t}"
    assert busy_state.match.phase == "fight"
    assert action(busy_state, 0).kind is action(busy_state, 1).kind is ActionKind.IDLE


def test_presses_in_the_intro_do_not_come_out_when_the_fight_starts(roster: Roster) -> None:
    """Presses made during the intro are ignored, not buffered into the first fight tick."""
    idle_state = new_game(roster, ("kiko", "tetsu"), seed=2)
    busy_state = new_game(roster, ("kiko", "tetsu"), seed=2)
    for t in range(ROUND_INTRO_TICKS):
        step(idle_state, NEUTRAL)
        last = t == ROUND_INTRO_TICKS - 1
        step(busy_state, (PUNCH if last else 0, KICK if last else 0))
    assert busy_state.match.phase == "fight"
    for t in range(10):
        step(idle_state, NEUTRAL)
        step(busy_state, NEUTRAL)
        for p in (0, 1):
            assert action(busy_state, p).kind is ActionKind.IDLE, f"fight tick {t}: p{p + 1}"
            assert body(idle_state, p) == body(busy_state, p)


# -- (h) hitstop -------------------------------------------------------------------------------


@pytest.mark.parametrize("move", ["jab_punch", "front_kick", "straight_punch"])
def test_hitstop_freezes_both_fighters_while_the_head_wobbles(roster: Roster, move: str) -> None:
    state = fight_state(roster, ("kiko", "tetsu"))
    place(state, -0.31, 0.31)
    kiko = roster["kiko"]
    command = kiko.moves[move].command
    assert command is not None
    direction = {"": 0, "F": FORWARD}[command.direction]
    frames = kiko.moves[move].attack.hitstop_frames
    assert frames >= 3

    events = step(state, (direction | command.buttons, 0))
    hits: list[ev.Hit] = []
    for _ in range(40):
        hits = of_type(events, ev.Hit)
        if hits:
            break
        events = step(state, (direction, 0))
    assert [(h.attacker, h.move) for h in hits] == [(0, move)]
    assert hits[0].tick == state.tick - 1

    def frozen_view() -> tuple[object, ...]:
        return tuple(
            (
                (transform(state, p).x, transform(state, p).y, transform(state, p).z),
                action(state, p).name,
                action(state, p).frame,
            )
            for p in (0, 1)
        )

    def head() -> tuple[float, float, float]:
        return state.world.component(state.fighters[1], Shock).s

    held = frozen_view()
    assert action(state, 1).kind is ActionKind.HITSTUN
    s_seen = [head()]
    for n in range(frames):
        # Inputs during hitstop change nothing either.
        step(state, (direction | GUARD, FORWARD))
        assert frozen_view() == held, f"moved {n + 1} ticks after the hit"
        s_seen.append(head())
        assert s_seen[-1] != s_seen[-2], f"head still {n + 1} ticks after the hit"
    step(state, (direction, 0))
    after = frozen_view()
    assert after[0][2] == held[0][2] + 1  # the attack's frame moves on
    assert after[1][2] == held[1][2] + 1  # and the defender's hitstun
    assert after[1][0] != held[1][0]  # pushed back
    assert head() != s_seen[-1]


# -- (i) knockdown, get-up and invulnerability -------------------------------------------------


def test_knockdown_fall_and_get_up(roster: Roster) -> None:
    state = fight_state(roster, ("kiko", "tetsu"))
    place(state, -0.31, 0.31)
    tetsu = roster["tetsu"]
    getup = tetsu.moves["getup"].getup
    kinds: list[tuple[int, ActionKind]] = []
    events: list[ev.Event] = []
    for t in range(300):
        buttons = PUNCH | KICK if t == 0 else 0
        got = step(state, (buttons, 0))
        events.extend(got)
        kinds.append((state.tick - 1, action(state, 1).kind))
        if kinds[-1][1] is ActionKind.IDLE and any(k is ActionKind.GETUP for _, k in kinds):
            break

    hits = of_type(events, ev.Hit)
    assert [(h.move, h.knockdown) for h in hits] == [("double_palm_punch", True)]
    assert health(state, 1).hp == tetsu.health - hits[0].damage > 0

    # launched -> down -> getup -> idle, each once, in that order.
    order: list[ActionKind] = []
    for _, k in kinds:
        if not order or order[-1] != k:
            order.append(k)
    idle, launched, down, getting_up = (
        ActionKind.IDLE,
        ActionKind.LAUNCHED,
        ActionKind.DOWN,
        ActionKind.GETUP,
    )
    assert order == [idle, launched, down, getting_up, idle]
    first = {k: next(t for t, kk in kinds if kk is k) for k in (launched, down, getting_up)}
    assert first[launched] == hits[0].tick
    (knockdown,) = of_type(events, ev.Knockdown)
    assert knockdown.player == 1 and knockdown.tick == first[down]
    ground = [e for e in of_type(events, ev.ShockEvent) if e.cause == "ground"]
    assert [(e.player, e.tick) for e in ground] == [(1, first[down])]
    assert first[getting_up] - first[down] == tetsu.down_frames
    stood = kinds[-1][0]
    assert stood - first[getting_up] == getup.frames
    assert not of_type(events, ev.RoundEnd)


def _knock_down_and_wait_for_getup(roster: Roster) -> tuple[GameState, int]:
    """Knock tetsu down; return the state on the tick the get-up starts, and that tick."""
    state = fight_state(roster, ("kiko", "tetsu"))
    place(state, -0.31, 0.31)
    step(state, (PUNCH | KICK, 0))
    for _ in range(300):
        step(state, NEUTRAL)
        if action(state, 1).kind is ActionKind.GETUP:
            return state, state.tick - 1
    raise AssertionError("never got up")


@pytest.mark.parametrize("offset", [-3, -2, -1, 0, 1, 2])
def test_invulnerable_for_exactly_invulnerable_frames_after_standing(
    roster: Roster, offset: int
) -> None:
    """A jab whose live frames start `offset` ticks from the end of the invulnerability."""
    state, getup_tick = _knock_down_and_wait_for_getup(roster)
    getup = roster["tetsu"].moves["getup"].getup
    jab = roster["kiko"].moves["jab_punch"].attack
    stand_tick = getup_tick + getup.frames  # first tick back on its feet (idle)
    vulnerable_from = stand_tick + getup.invulnerable_frames
    assert getup.invulnerable_frames > 0
    first_live = vulnerable_from + offset
    press_tick = first_live - jab.startup_frames  # frame 1 is the press tick
    live = range(first_live, first_live + jab.active_frames)
    expected = next((t for t in live if t >= vulnerable_from), None)

    place(state, transform(state, 1).x - 0.62, transform(state, 1).x)
    assert action(state, 0).kind is ActionKind.IDLE
    hits: list[ev.Hit] = []
    while state.tick < first_live + jab.active_frames + 5:
        hits.extend(of_type(step(state, (PUNCH if state.tick == press_tick else 0, 0)), ev.Hit))
    assert action(state, 1).kind in (ActionKind.IDLE, ActionKind.HITSTUN)
    got = [h.tick for h in hits]
    if expected is None:
        assert got == [], "a blow landed while the fighter was still invulnerable"
    else:
        assert got == [expected], (
            f"live ticks {list(live)}, invulnerable until {vulnerable_from - 1}: "
            f"expected the hit on {expected}"
        )


def test_blows_pass_through_a_fighter_getting_up(roster: Roster) -> None:
    state, getup_tick = _knock_down_and_wait_for_getup(roster)
    getup = roster["tetsu"].moves["getup"].getup
    stand_tick = getup_tick + getup.frames
    # Bring the attacker close, then jab without pause through the get-up and after it.
    place(state, transform(state, 1).x - 0.62, transform(state, 1).x)
    hits: list[ev.Hit] = []
    blows_while_invulnerable = 0
    for _ in range(getup.frames + getup.invulnerable_frames + 60):
        got = step(state, (PUNCH if state.tick % 2 == 0 else 0, 0))
        tick = state.tick - 1
        a = action(state, 0)
        jab = roster["kiko"].moves["jab_punch"].attack
        live = a.name == "jab_punch" and jab.first_active <= a.frame <= jab.last_active
        if live and tick < stand_tick + getup.invulnerable_frames:
            blows_while_invulnerable += 1
        hits.extend(of_type(got, ev.Hit))
        if hits:
            break
    assert blows_while_invulnerable >= 4  # the jabs really were live during the window
    assert hits, "the jabs never landed once the invulnerability was over"
    assert hits[0].tick >= stand_tick + getup.invulnerable_frames
    assert hits[0].tick <= stand_tick + getup.invulnerable_frames + 20
