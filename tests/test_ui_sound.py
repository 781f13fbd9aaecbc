"""The menus' sounds, the music, its loop and its ducking under the announcer."""

from __future__ import annotations

import numpy as np
import pytest

from game.app.ui_sound import Glance, UiSound, menu_sound
from game.audio import music
from game.audio.mixer import DUCK, Mixer
from game.audio.synth import RATE

TITLE = Glance("title", 0, ())


@pytest.mark.parametrize(
    ("before", "after", "sound"),
    [
        (TITLE, Glance("title", 1, ()), "move"),
        (TITLE, Glance("select", 0, (False, False)), "confirm"),
        (Glance("select", 0, (False, False)), Glance("select", 0, (True, False)), "pick"),
        (Glance("select", 0, (True, False)), Glance("select", 0, (False, False)), "back"),
        (Glance("select", 0, (True, True)), Glance("match", 0, (True, True)), "confirm"),
        (Glance("match", 0, ()), Glance("pause", 0, ()), "pause"),
        (Glance("pause", 0, ()), Glance("match", 0, ()), "confirm"),
        (Glance("pause", 1, ()), Glance("title", 0, ()), "back"),
        (Glance("controls", 0, ()), TITLE, "back"),
        (Glance("title", 7, ()), Glance("title", 7, (), (), ("QUIT", 1)), "confirm"),
        (Glance("title", 7, (), (), ("QUIT", 1)), Glance("title", 7, (), (), ("QUIT", 0)), "move"),
        (Glance("title", 7, (), (), ("QUIT", 1)), Glance("title", 7, ()), "back"),
        (TITLE, Glance("sound", 0, ()), "confirm"),
        (Glance("pause", 3, ()), Glance("sound", 0, ()), "confirm"),
        (Glance("sound", 4, ()), Glance("pause", 3, ()), "back"),
        (
            Glance("sound", 0, (), (("master", 80),)),
            Glance("sound", 0, (), (("master", 90),)),
            "move",
        ),
        (Glance("match", 0, ()), Glance("match", 3, ()), None),  # not a menu
        (TITLE, Glance("attract", 0, ()), None),  # by itself, after a while
        (Glance("attract", 0, ()), TITLE, None),
        (TITLE, TITLE, None),
    ],
)
def test_each_menu_change_makes_its_sound(before: Glance, after: Glance, sound: str) -> None:
    assert menu_sound(before, after) == sound


def test_the_music_loops_without_a_seam() -> None:
    for name, clip in music.tracks().items():
        assert 5.0 < len(clip) / RATE < 20.0, name
        steps = np.abs(np.diff(clip))
        seam = abs(float(clip[0]) - float(clip[-1]))
        assert seam <= steps.max(), name  # no jump at the seam bigger than inside it
        assert 0.3 < np.abs(clip).max() <= 0.6, name


def test_a_looping_voice_wraps_and_the_music_ducks_under_the_announcer() -> None:
    mixer = Mixer()
    loop = np.linspace(-0.5, 0.5, 1000, dtype=np.float32)
    mixer.play("music", loop, bus="music", loop=True)
    out = np.concatenate([mixer.render(960) for _ in range(5)])[:, 0]
    expected = np.tile(loop, 5)[: len(out)] * np.float32(2**-0.5)
    assert np.allclose(out, expected, atol=1e-6)  # round and round, sample-exact
    # The announcer speaks: the music goes down to DUCK within DUCK_S, and back after.
    mixer.play("line", np.zeros(RATE // 2, dtype=np.float32), bus="voice")
    ducked = np.concatenate([mixer.render(960) for _ in range(10)])[:, 0]
    undisturbed = np.tile(loop, 20)[len(out) : len(out) + len(ducked)] * np.float32(2**-0.5)
    ratio = np.abs(ducked[-960:]).sum() / np.abs(undisturbed[-960:]).sum()
    assert ratio == pytest.approx(DUCK, abs=0.01)
    for _ in range(40):  # the line ends (0.5 s), the music comes back
        mixer.render(960)
    back = mixer.render(960)[:, 0]
    assert np.abs(back).max() > 0.34


def test_the_music_follows_the_screen_with_a_cross_fade() -> None:
    mixer = Mixer()
    ui = UiSound(mixer)
    ui.follow_music("title")
    assert [v.key for v in mixer.voices] == [("music", "title")]
    ui.follow_music("select")  # still the menus: nothing changes
    assert len(mixer.voices) == 1
    ui.follow_music("match")
    title, match = mixer.voices
    assert title.key == ("music", "title") and title.fade_left > 0.4 * RATE
    assert match.key == ("music", "match") and match.loop
    for _ in range(30):  # after the half-second fade only the match music is left
        mixer.render(960)
    assert [v.key for v in mixer.voices] == [("music", "match")]
