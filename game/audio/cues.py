"""Which sound each event of the match plays, where, and from when.

`SoundCues.update(tick, view, fired, cancelled)` runs once per tick with what the match
session's event log drained (`MatchSession.drain_effects()`), exactly as the visual
effects do, so the rules of rollback hold for sound too:

- an event's sound starts once, keyed by the event's key: a re-simulated tick that
  produces the same event again plays nothing new;
- a cancelled event (a rollback took it back) fades out within `mixer.FADE_S`;
- an event fired late (its tick is behind the session's: it was confirmed after a
  rollback) starts `(tick - event.tick)` ticks into its clip, where it would be had it
  been known in time.

A sound sits in the stereo field where it happens on screen: the camera always looks at
the fight from the side with player 1 on the left, so the pan is the event's place along
the line from player 1 to player 2 (`PAN_HALF_WIDTH_M` from the middle is hard over,
softened to `PAN_MAX`).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence

from game.audio import synth
from game.audio.mixer import Mixer
from game.audio.synth import TICK_FRAMES, Clip
from game.sim import events as ev
from game.sim.components import Vec3
from game.sim.fighters import FighterDef, Limb, Material
from game.sim.view import MatchView

PAN_HALF_WIDTH_M = 2.0
PAN_MAX = 0.8
HEAVY_DAMAGE = 14  # a blow this strong sounds heavy even if it does not knock down
COUNTER_GAIN = 1.25
# A swing that another of the same fighter's follows this soon was a move turning into
# another (P, then P+K a tick later): its whoosh gives way.
SWING_TURN_TICKS = 3


class SoundBank:
    """Every clip the cues play, made once: per material the hits, fall and KO."""

    def __init__(self, roster: Mapping[str, FighterDef]) -> None:
        self.materials = {fid: f.material for fid, f in roster.items()}
        self._by_material: dict[str, dict[str, Clip]] = {}
        for material in self.materials.values():
            if material.name not in self._by_material:
                self._by_material[material.name] = _material_clips(material)
        self.whooshes = {
            (kick, heavy): synth.whoosh(kick=kick, heavy=heavy)
            for kick in (False, True)
            for heavy in (False, True)
        }
        self.block = synth.block()
        self.grab = synth.grab()
        self.escape = synth.escape()
        self.landing = synth.landing()
        self.ring_out = synth.ring_out()
        self.bells = {n: synth.bell(n) for n in (1, 2, 3)}

    def of(self, fighter_id: str, name: str) -> Clip:
        return self._by_material[self.materials[fighter_id].name][name]


def _material_clips(material: Material) -> dict[str, Clip]:
    return {
        "punch": synth.hit(material, kick=False, heavy=False),
        "kick": synth.hit(material, kick=True, heavy=False),
        "heavy": synth.hit(material, kick=True, heavy=True),
        "fall": synth.fall(material),
        "ko": synth.ko(material),
    }


def pan_of(view: MatchView, point: Vec3) -> float:
    """Where `point` is on screen, left (-1) to right (+1)."""
    (ax, _, az), (bx, _, bz) = (f.position for f in view.fighters)
    dx, dz = bx - ax, bz - az
    length = math.hypot(dx, dz)
    if length < 1e-6:
        dx, dz, length = 1.0, 0.0, 1.0
    along = ((point[0] - (ax + bx) / 2) * dx + (point[2] - (az + bz) / 2) * dz) / length
    return max(-1.0, min(1.0, along / PAN_HALF_WIDTH_M)) * PAN_MAX


class SoundCues:
    def __init__(
        self, roster: Mapping[str, FighterDef], mixer: Mixer, bank: SoundBank | None = None
    ) -> None:
        self.roster = roster
        self.mixer = mixer
        self.bank = bank if bank is not None else SoundBank(roster)
        self.started = 0  # cues started (a test's count)
        self._swings: dict[int, ev.Swing] = {}  # each fighter's last whoosh

    def reset(self) -> None:
        """A new match: its event keys start again from tick 0, so nothing carries over."""
        self.mixer.stop_all()
        self._swings.clear()

    def update(
        self,
        tick: int,
        view: MatchView,
        fired: Sequence[ev.Event],
        cancelled: Sequence[ev.Event],
    ) -> None:
        """`tick` is the session's tick after the step `view` shows (the first tick not
        yet run): an event of tick `tick - 1` is on time."""
        for event in cancelled:
            self.mixer.stop(event.key)
        for event in fired:
            if isinstance(event, ev.Swing):
                last = self._swings.get(event.player)
                if last is not None and 0 < event.tick - last.tick <= SWING_TURN_TICKS:
                    self.mixer.stop(last.key)
                self._swings[event.player] = event
            cue = self._cue(view, event)
            if cue is None:
                continue
            clip, gain, where = cue
            late = max(0, tick - 1 - event.tick)
            pan = 0.0 if where is None else pan_of(view, where)
            if self.mixer.play(event.key, clip, gain=gain, pan=pan, offset=late * TICK_FRAMES):
                self.started += 1

    def _cue(self, view: MatchView, e: ev.Event) -> tuple[Clip, float, Vec3 | None] | None:
        bank = self.bank
        ids = (view.fighters[0].fighter_id, view.fighters[1].fighter_id)
        if isinstance(e, ev.Hit):
            struck = ids[e.defender]
            attack = self.roster[ids[e.attacker]].moves[e.move].attack
            heavy = e.knockdown or e.damage >= HEAVY_DAMAGE
            name = "heavy" if heavy else "kick" if attack.limb is Limb.KICK else "punch"
            gain = 0.7 + min(0.3, e.damage / 40.0)
            return bank.of(struck, name), gain * (COUNTER_GAIN if e.counter else 1.0), e.point
        if isinstance(e, ev.Swing):
            attack = self.roster[ids[e.player]].moves[e.move].attack
            heavy = attack.knockdown or attack.damage >= HEAVY_DAMAGE
            clip = bank.whooshes[attack.limb is Limb.KICK, heavy]
            return clip, 0.6 + min(0.4, attack.damage / 40.0), view.fighters[e.player].position
        if isinstance(e, ev.Block):
            return bank.block, 0.8, e.point
        if isinstance(e, ev.Throw):
            return bank.grab, 0.9, e.point
        if isinstance(e, ev.ThrowEscape):
            return bank.escape, 0.9, view.fighters[e.defender].position
        if isinstance(e, ev.Knockdown):
            return bank.of(ids[e.player], "fall"), 0.9, e.point
        if isinstance(e, ev.ShockEvent) and e.cause == "landing":
            return bank.landing, 0.8, view.fighters[e.player].position
        if isinstance(e, ev.RingOut):
            return bank.ring_out, 1.0, view.fighters[e.player].position
        if isinstance(e, ev.KO):
            return bank.of(ids[e.player], "ko"), 1.0, view.fighters[e.player].position
        if isinstance(e, ev.RoundStart):
            return bank.bells[1], 0.8, None
        if isinstance(e, ev.Fight):
            return bank.bells[2], 0.8, None
        if isinstance(e, ev.RoundEnd):
            return bank.bells[3], 0.8, None
        return None
