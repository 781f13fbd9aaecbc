"""Named scenes for `render --scene NAME`: real fights driven by scripted inputs.

Each scene runs the simulation from a new match through its intro with fixed inputs and
stops on the frame worth showing (for the shock scenes, the struck head's peak squash).
Scenes are deterministic, which is what lets their pictures be golden test images. The
scripts decide from the views they are shown, as a player would; only the director
touches the state (stepping it).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass, field

from game.controllers import HeldController
from game.render.presentation import Presentation
from game.session import MatchSession
from game.sim import inputs
from game.sim.constants import ROUND_INTRO_TICKS
from game.sim.events import Block, Event, Hit
from game.sim.fighters import FighterDef
from game.sim.geometry import floor_distance
from game.sim.inputs import TickInput
from game.sim.shock import dominant_axis
from game.sim.view import MatchView

ATTACKER, DEFENDER = "kiko", "bonbon"
CLOSE_M = 0.64


@dataclass
class Director:
    """Plays a scene's script through a match session, with its presentation; `view`
    is the match after the last tick (what a scene's picture draws)."""

    session: MatchSession
    hands: tuple[HeldController, HeldController]
    presentation: Presentation = field(default_factory=Presentation)

    @property
    def view(self) -> MatchView:
        return self.session.view

    def tick(self, tick_input: TickInput) -> list[Event]:
        self.hands[0].held, self.hands[1].held = tick_input
        events = self.session.advance()
        self.presentation.update(self.session.view, *self.session.drain_effects())
        return events

    def ahead(self, tick_input: TickInput) -> MatchView:
        """The view one tick on, without taking that tick."""
        return self.session.peek(tick_input)

    def hold(self, tick_input: TickInput, ticks: int) -> list[Event]:
        events: list[Event] = []
        for _ in range(ticks):
            events.extend(self.tick(tick_input))
        return events

    def distance(self) -> float:
        (ax, _, az), (bx, _, bz) = (f.position for f in self.view.fighters)
        return floor_distance(ax, az, bx, bz)

    def close_in(self, p2: int = 0) -> None:
        """Player 1 walks in until in reach; player 2 holds `p2`."""
        for _ in range(240):
            if self.distance() <= CLOSE_M:
                break
            self.tick((inputs.FORWARD, p2))
        self.hold((0, p2), 12)


def _start(roster: Mapping[str, FighterDef]) -> Director:
    hands = (HeldController(), HeldController())
    director = Director(MatchSession(roster, (ATTACKER, DEFENDER), hands, seed=7), hands)
    director.hold((0, 0), ROUND_INTRO_TICKS)
    return director


def idle(roster: Mapping[str, FighterDef]) -> Director:
    director = _start(roster)
    director.hold((0, 0), 70)
    return director


def _peak_shock(command: int) -> Callable[[Mapping[str, FighterDef]], Director]:
    """The blow lands; stop on the first peak of the struck head's squash or swell."""

    def build(roster: Mapping[str, FighterDef]) -> Director:
        director = _start(roster)
        director.close_in()
        events = director.tick((command, 0))
        for _ in range(40):
            if any(isinstance(e, Hit) for e in events):
                break
            events = director.tick((0, 0))
        hits = [e for e in events if isinstance(e, Hit)]
        if not hits:
            raise RuntimeError(f"scene blow {command} did not land")
        axis = dominant_axis(hits[0].head_direction)
        last = _squash(director.view, axis)
        for _ in range(30):
            # Look one tick ahead: stop before the squash (or swell) turns back.
            if _squash(director.ahead((0, 0)), axis) < last:
                break
            director.tick((0, 0))
            last = _squash(director.view, axis)
        return director

    return build


def _squash(view: MatchView, axis: int) -> float:
    """How far the defender's head is from round along `axis`: |S' - 1|."""
    return abs(view.fighters[1].head_scale[axis] - 1.0)


def shield(roster: Mapping[str, FighterDef]) -> Director:
    director = _start(roster)
    director.close_in(p2=inputs.GUARD)
    director.tick((inputs.KICK, inputs.GUARD))
    for _ in range(30):
        events = director.tick((0, inputs.GUARD))
        if any(isinstance(e, Block) for e in events):
            break
    director.hold((0, inputs.GUARD), 3)
    return director


def ko(roster: Mapping[str, FighterDef]) -> Director:
    director = _start(roster)
    # Both step in between blows, so the fight stays mid-ring and ends by K.O.
    for _ in range(3000):
        if director.view.phase != "fight":
            break
        if director.distance() > CLOSE_M:
            director.tick((inputs.FORWARD, inputs.FORWARD))
            continue
        hp = director.view.fighters[1].health
        blow = inputs.PUNCH | inputs.KICK if hp <= 18 else inputs.FORWARD | inputs.PUNCH
        director.tick((blow, 0))
        director.hold((0, inputs.FORWARD), 24)
    director.hold((0, 0), 40)
    return director


SCENES: dict[str, Callable[[Mapping[str, FighterDef]], Director]] = {
    "idle": idle,
    "shock-top": _peak_shock(inputs.BACK | inputs.KICK),  # the axe kick, from the top
    "shock-side": _peak_shock(inputs.BACK | inputs.PUNCH),  # the hook, from the side
    "shock-front": _peak_shock(inputs.FORWARD | inputs.PUNCH),  # the straight, from the front
    "shield": shield,
    "ko": ko,
}
