"""The menus' sounds and the music, from what the screens do.

After each tick of the flow the window compares what is on screen with the tick before
(`Glance`: the screen, the cursor, who has picked on the select screen) and plays one
menu sound for the change: the cursor moving, a screen opening (confirm) or closing
(back), a fighter picked, the game paused. The music follows the screen: the title
track in the menus, the match track during a fight (also watched: attract, replays),
cross-faded over half a second; the mixer ducks it under the announcer.
"""

from __future__ import annotations

from dataclasses import dataclass

from game.app.flow import Flow
from game.audio import music, synth
from game.audio.mixer import Mixer
from game.audio.synth import Clip

MATCH_SCREENS = ("match", "pause", "attract", "replay", "online_pause", "watching")
# Screens further in than the title: going to one confirms, coming back from one is back.
DEPTH = {"title": 0, "select": 1, "controls": 2, "sound": 2, "replays": 1, "results": 2}
DEPTH.update(match=2, online=1, address=2, online_select=2, connecting=3, online_pause=3)
DEPTH.update(watching=3)
MUSIC_FADE_S = 0.5
MENU_GAIN = 0.8
MUSIC_GAIN = 0.7


@dataclass(frozen=True)
class Glance:
    screen: str
    cursor: int
    picked: tuple[bool, ...]
    volumes: tuple[tuple[str, int], ...] = ()
    asking: tuple[str, int] = ("", 0)  # an "are you sure" open, and its answer chosen

    @staticmethod
    def of(flow: Flow) -> Glance:
        picked = tuple(side.ready for side in flow.sides)
        asking = (flow.confirming, flow.confirm_answer)
        return Glance(flow.screen, flow.cursor, picked, flow.volumes.percent, asking)


def menu_sound(before: Glance, after: Glance) -> str | None:
    """Which menu sound the change from `before` to `after` makes, if any."""
    if after.screen != before.screen:
        if after.screen in ("pause", "online_pause") and before.screen == "match":
            return "pause"
        if before.screen == "pause":
            return "back" if after.screen == "title" else "confirm"
        if after.screen == "pause":
            return "back"  # from CONTROLS or SOUND opened in the pause menu
        if before.screen == "attract" or after.screen in ("attract", "replay"):
            return None  # the attract mode comes and goes by itself
        deeper = DEPTH.get(after.screen, 1) > DEPTH.get(before.screen, 1)
        return "confirm" if deeper else "back"
    if after.asking[0] != before.asking[0]:  # "are you sure" opened, or answered NO
        return "confirm" if after.asking[0] else "back"
    if after.asking != before.asking:
        return "move"  # YES / NO
    if after.screen == "select" and sum(after.picked) > sum(before.picked):
        return "pick"
    if after.screen == "select" and sum(after.picked) < sum(before.picked):
        return "back"
    if after.cursor != before.cursor and after.screen not in MATCH_SCREENS:
        return "move"
    if after.volumes != before.volumes:
        return "move"  # a volume turned up or down on the SOUND screen
    return None


class UiSound:
    def __init__(self, mixer: Mixer) -> None:
        self.mixer = mixer
        self.clips: dict[str, Clip] = {
            kind: synth.menu(kind) for kind in ("move", "confirm", "back", "pick", "pause")
        }
        self.tracks = music.tracks()
        self.track: str | None = None
        self._count = 0

    def update(self, before: Glance, flow: Flow) -> None:
        after = Glance.of(flow)
        kind = menu_sound(before, after)
        if kind is not None:
            self._count += 1
            self.mixer.play(("menu", self._count), self.clips[kind], gain=MENU_GAIN)
        self.follow_music(after.screen)

    def follow_music(self, screen: str) -> None:
        track = "match" if screen in MATCH_SCREENS else "title"
        if track == self.track:
            return
        if self.track is not None:
            self.mixer.stop(("music", self.track), fade_s=MUSIC_FADE_S)
        self.track = track
        self.mixer.play(
            ("music", track), self.tracks[track], gain=MUSIC_GAIN, bus="music", loop=True
        )
