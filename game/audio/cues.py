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
from dataclasses import dataclass

from game.audio import clips, synth
from game.audio.mixer import Mixer
from game.audio.synth import TICK_FRAMES, Clip
from game.sim import events as ev
from game.sim.components import Vec3
from game.sim.fighters import FighterDef, Limb, Material
from game.sim.state import DRAW, PLAYER_NAMES
from game.sim.view import WINNER_AFTER_TICKS, MatchView

PAN_HALF_WIDTH_M = 2.0
PAN_MAX = 0.8
HEAVY_DAMAGE = 14  # a blow this strong sounds heavy even if it does not knock down
COUNTER_GAIN = 1.25
# A swing that another of the same fighter's follows this soon was a move turning into
# another (P, then P+K a tick later): its whoosh gives way.
SWING_TURN_TICKS = 3
CUES = "cues"  # the mixer group of every voice the cues start (a new match stops them)


@dataclass(frozen=True)
class Sound:
    """One clip an event plays: `part` 0 is keyed by the event's key, further parts by
    (key..., part); `delay_ticks` after the event (the winner's name after the K.O.)."""

    clip: Clip
    gain: float
    where: Vec3 | None  # None: the middle (the announcer, the bell)
    bus: str = "effects"
    part: int = 0
    delay_ticks: int = 0


class SoundBank:
    """Every clip the cues play, made once: per material the hits, fall and KO."""

    def __init__(
        self, roster: Mapping[str, FighterDef], voice: Mapping[str, Clip] | None = None
    ) -> None:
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
        self.jump = synth.jump()
        self.landing = synth.landing()
        self.ring_out = synth.ring_out()
        self.bells = {n: synth.bell(n) for n in (1, 2, 3)}
        self.voice = clips.announcer() if voice is None else voice

    def say(self, line: str, *, part: int, delay_ticks: int = 0) -> list[Sound]:
        """The announcer's `line`, if there is one (a missing file is silent)."""
        clip = self.voice.get(line)
        if clip is None:
            return []
        return [Sound(clip, 1.0, None, "voice", part, delay_ticks)]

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
        """A new match: its event keys start again from tick 0, so no cue carries over.
        Only the cues: the music the menus started for the new match plays on."""
        self.mixer.stop_group(CUES)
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
            self.stop_cue(event)
        for event in fired:
            if isinstance(event, ev.Swing):
                last = self._swings.get(event.player)
                if last is not None and 0 < event.tick - last.tick <= SWING_TURN_TICKS:
                    self.mixer.stop(last.key)
                self._swings[event.player] = event
            late = max(0, tick - 1 - event.tick) * TICK_FRAMES
            for sound in self._sounds(view, event):
                pan = 0.0 if sound.where is None else pan_of(view, sound.where)
                key = event.key if sound.part == 0 else (*event.key, sound.part)
                offset = late - sound.delay_ticks * TICK_FRAMES
                if self.mixer.play(
                    key,
                    sound.clip,
                    gain=sound.gain,
                    pan=pan,
                    offset=offset,
                    bus=sound.bus,
                    group=CUES,
                ):
                    self.started += 1

    def stop_cue(self, event: ev.Event) -> None:
        """Fade out everything `event` started (its key, and its further parts)."""
        self.mixer.stop_prefix(event.key)

    def _sounds(self, view: MatchView, e: ev.Event) -> list[Sound]:
        bank = self.bank
        ids = (view.fighters[0].fighter_id, view.fighters[1].fighter_id)
        if isinstance(e, ev.Hit):
            struck = ids[e.defender]
            attack = self.roster[ids[e.attacker]].moves[e.move].attack
            heavy = e.knockdown or e.damage >= HEAVY_DAMAGE
            name = "heavy" if heavy else "kick" if attack.limb is Limb.KICK else "punch"
            gain = (0.7 + min(0.3, e.damage / 40.0)) * (COUNTER_GAIN if e.counter else 1.0)
            return [Sound(bank.of(struck, name), gain, e.point)]
        if isinstance(e, ev.Swing):
            attack = self.roster[ids[e.player]].moves[e.move].attack
            heavy = attack.knockdown or attack.damage >= HEAVY_DAMAGE
            clip = bank.whooshes[attack.limb is Limb.KICK, heavy]
            gain = 0.6 + min(0.4, attack.damage / 40.0)
            return [Sound(clip, gain, view.fighters[e.player].position)]
        if isinstance(e, ev.Block):
            return [Sound(bank.block, 0.8, e.point)]
        if isinstance(e, ev.Throw):
            return [Sound(bank.grab, 0.9, e.point)]
        if isinstance(e, ev.ThrowEscape):
            return [Sound(bank.escape, 0.9, view.fighters[e.defender].position)]
        if isinstance(e, ev.Knockdown):
            return [Sound(bank.of(ids[e.player], "fall"), 0.9, e.point)]
        if isinstance(e, ev.TakeOff):
            return [Sound(bank.jump, 0.8, view.fighters[e.player].position)]
        if isinstance(e, ev.ShockEvent) and e.cause == "landing":
            return [Sound(bank.landing, 0.8, view.fighters[e.player].position)]
        if isinstance(e, ev.RingOut):
            return [Sound(bank.ring_out, 1.0, view.fighters[e.player].position)]
        if isinstance(e, ev.KO):
            return [Sound(bank.of(ids[e.player], "ko"), 1.0, view.fighters[e.player].position)]
        if isinstance(e, ev.RoundStart):
            final = e.round == 2 * view.rounds_to_win - 1
            line = "final_round" if final else f"round_{e.round}"
            return [Sound(bank.bells[1], 0.6, None), *bank.say(line, part=1)]
        if isinstance(e, ev.Fight):
            return [Sound(bank.bells[2], 0.6, None), *bank.say("fight", part=1)]
        if isinstance(e, ev.RoundEnd):
            winner = "draw" if e.winner == DRAW else f"wins_{ids[PLAYER_NAMES.index(e.winner)]}"
            return [
                Sound(bank.bells[3], 0.6, None),
                *bank.say(e.reason, part=1),
                *bank.say(winner, part=2, delay_ticks=WINNER_AFTER_TICKS),
            ]
        return []
