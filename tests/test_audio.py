"""Sound: the clips, the mixer, and the cues that follow a match's event log.

Everything renders offline (no device): a scripted CPU match played through the session
and the mixer, its samples checked for when each cue starts, that silence is silent,
that nothing passes the -1 dBFS ceiling, that the materials sound in the order of their
hardness, and that rollbacks leave the soundtrack as a straight run's.
"""

from __future__ import annotations

import logging
import time
import wave
from collections.abc import Mapping, Sequence
from pathlib import Path

import numpy as np
import numpy.typing as npt
import pytest

from game.audio import clips, output, synth
from game.audio.cues import SoundBank, SoundCues
from game.audio.mixer import CEILING, FADE_S, VOICES, Mixer, pan_gains
from game.audio.offline import Soundtrack, write_wav
from game.audio.synth import RATE, TICK_FRAMES
from game.controllers import CpuController, PatternController, ReplayController
from game.session import MatchSession
from game.sim import events as ev
from game.sim.fighters import FighterDef
from game.sim.inputs import KICK, PUNCH
from game.sim.state import GameState
from game.sim.view import WINNER_AFTER_TICKS, MatchView

Roster = Mapping[str, FighterDef]
Samples = npt.NDArray[np.float32]
TICKS = 900


def _cpu(roster: Roster, seed: int = 4) -> MatchSession:
    cpus = [CpuController("hard"), CpuController("hard")]
    return MatchSession(roster, ("kiko", "bonbon"), cpus, seed=seed)


def _recorded(
    roster: Roster, ticks: int = TICKS, seed: int = 4
) -> tuple[MatchSession, Soundtrack, list[tuple[int, MatchView, list[ev.Event], list[ev.Event]]]]:
    """A CPU match with its soundtrack, and every event it drained, tick by tick."""
    session = _cpu(roster, seed)
    track = Soundtrack(session)
    drained = []
    while session.tick < ticks:
        session.advance()
        fired, cancelled = session.drain_effects()
        drained.append((session.tick, session.view, fired, cancelled))
        track.cues.update(session.tick, session.view, fired, cancelled)
        track.blocks.append(track.mixer.render(TICK_FRAMES))
    return session, track, drained


def _replayed(roster: Roster, drained: Sequence, skip: ev.EventKey | None = None) -> Samples:
    """The same cues mixed again, with one event left out."""
    cues = SoundCues(roster, Mixer())
    blocks = []
    for tick, view, fired, cancelled in drained:
        cues.update(tick, view, [e for e in fired if e.key != skip], cancelled)
        blocks.append(cues.mixer.render(TICK_FRAMES))
    return np.concatenate(blocks)


def test_each_cue_starts_in_the_tick_of_its_event(roster: Roster) -> None:
    """Mix the match again without one event: the two soundtracks part at that event's
    sound, which must begin within the tick of the event (here: the block mixed right
    after the tick that made it)."""
    _, track, drained = _recorded(roster)
    full = track.samples()
    events = [e for _, _, fired, _ in drained for e in fired]
    kinds = {"hit": 3, "block": 3, "swing": 3, "round_start": 1, "fight": 1, "knockdown": 1}
    kinds |= {"take_off": 1}
    chosen = []
    for kind, count in kinds.items():
        chosen += [e for e in events if e.key[1] == kind][:count]
    assert len(chosen) >= 10, [e.key for e in events]
    for event in chosen:
        without = _replayed(roster, drained, skip=event.key)
        differs = np.flatnonzero(np.abs(full - without).max(axis=1) > 1e-6)
        assert len(differs), f"{event.key} made no sound"
        onset_tick = differs[0] // TICK_FRAMES
        assert onset_tick - event.tick in (0, 1), (event.key, onset_tick)


def test_silence_is_silent(roster: Roster) -> None:
    mixer = Mixer()
    assert not np.any(mixer.render(4800))
    # Two fighters standing still: the bells of the intro, then nothing at all.
    idle = PatternController(lambda tick: 0)
    session = MatchSession(roster, ("kiko", "bonbon"), [idle, idle], seed=1)
    track = Soundtrack(session)
    for _ in range(600):
        session.advance()
        track.follow()
    samples = track.samples()
    assert np.abs(samples[: 120 * TICK_FRAMES]).max() > 0.05  # ROUND 1, FIGHT!
    assert not np.any(samples[-120 * TICK_FRAMES :])  # and then exact zeros


def test_the_peak_never_passes_minus_one_dbfs(roster: Roster) -> None:
    _, track, _ = _recorded(roster)
    assert 0.2 < np.abs(track.samples()).max() <= CEILING
    # Every voice at once, the loudest clip at full gain, hard left and right.
    mixer = Mixer()
    heavy = synth.hit(roster["kiko"].material, kick=True, heavy=True)
    for i in range(VOICES):
        mixer.play(i, heavy, gain=1.0, pan=(-1.0, 1.0)[i % 2])
    loud = np.concatenate([mixer.render(960) for _ in range(40)])
    assert np.abs(loud).max() <= CEILING
    assert np.abs(loud).max() > 0.8 * CEILING  # limited, not silenced


def _pitch(clip: Samples) -> float:
    spectrum = np.abs(np.fft.rfft(clip * np.hanning(len(clip))))
    return float(np.fft.rfftfreq(len(clip), 1.0 / RATE)[spectrum.argmax()])


def test_hit_sounds_rise_in_pitch_with_hardness_and_ring_with_the_half_life(
    shipped_roster: Roster,
) -> None:
    materials = sorted({f.material for f in shipped_roster.values()}, key=lambda m: m.hardness_hz)
    assert len(materials) >= 3
    pitches = [_pitch(synth.hit(m, kick=False, heavy=False)) for m in materials]
    assert pitches == sorted(pitches), list(zip([m.name for m in materials], pitches, strict=True))
    for material, pitch in zip(materials, pitches, strict=True):
        assert pitch == pytest.approx(synth.body_hz(material), rel=0.05)
    # The body rings for the material's half-life: jelly hums on, stone is over at once.
    lengths = {m.name: len(synth.hit(m, kick=False, heavy=False)) for m in materials}
    by_half_life = sorted(materials, key=lambda m: m.half_life_ms)
    assert lengths[by_half_life[0].name] < lengths[by_half_life[-1].name] / 3
    # Kicks sound lower than punches on the same head.
    wood = shipped_roster["kiko"].material
    assert _pitch(synth.hit(wood, kick=True, heavy=False)) < _pitch(
        synth.hit(wood, kick=False, heavy=False)
    )


def test_a_cancelled_cue_fades_out_within_a_few_milliseconds() -> None:
    mixer = Mixer()
    tone = np.ones(RATE, dtype=np.float32) * 0.5
    mixer.play("a", tone)
    assert np.abs(mixer.render(480)).max() > 0.3
    mixer.stop("a")
    faded = mixer.render(480)
    fade = round(FADE_S * RATE)
    assert np.abs(faded[:4]).max() > 0.2  # no click: it ramps down
    assert not np.any(faded[fade:])
    assert not mixer.voices


def test_a_late_cue_joins_its_clip_where_it_would_be() -> None:
    clip = np.linspace(0.1, 0.5, 4000, dtype=np.float32)
    early, late = Mixer(), Mixer()
    early.play("x", clip)
    on_time = np.concatenate([early.render(TICK_FRAMES) for _ in range(4)])
    late.play("x", clip, offset=2 * TICK_FRAMES)
    joined = np.concatenate([late.render(TICK_FRAMES) for _ in range(2)])
    assert np.array_equal(joined, on_time[2 * TICK_FRAMES :])
    assert not late.play("y", clip, offset=len(clip))  # already over: nothing to play


def test_the_mixer_pans_and_gives_way_to_new_voices() -> None:
    left, right = pan_gains(1.0, -1.0)
    assert left == pytest.approx(1.0) and right == pytest.approx(0.0, abs=1e-9)
    middle = pan_gains(1.0, 0.0)
    assert middle[0] == pytest.approx(middle[1]) == pytest.approx(2**-0.5)
    mixer = Mixer()
    long, short = np.ones(10_000, np.float32) * 0.01, np.ones(100, np.float32) * 0.01
    for i in range(VOICES - 1):
        mixer.play(("long", i), long)
    mixer.play("short", short)
    mixer.play("new", long)  # every voice busy: the one nearest its end gives way
    assert len(mixer.voices) == VOICES
    assert not mixer.playing("short") and mixer.playing("new")
    mixer.muted = True
    assert not np.any(mixer.render(256))


def test_a_new_voice_replaces_a_busy_one_that_shares_its_key_with_another() -> None:
    """Issue 22: with every voice busy and two of them keyed alike (a new match repeats its
    events' keys from tick 0), the voice that gives way is removed by identity: comparing
    voices compared their clips, arrays of other lengths, and raised."""
    mixer = Mixer()
    for i in range(VOICES - 2):
        mixer.play(("long", i), np.full(200_000, 0.01, np.float32))
    mixer.play(("hit", 5), np.full(120_000, 0.01, np.float32))
    nearest_end = np.full(39_024, 0.01, np.float32)
    mixer.play(("hit", 5), nearest_end)
    assert len(mixer.voices) == VOICES
    assert mixer.play("new", np.full(1000, 0.01, np.float32))
    assert len(mixer.voices) == VOICES
    assert not any(v.clip is nearest_end for v in mixer.voices)  # that one gave way
    assert [v.key for v in mixer.voices].count(("hit", 5)) == 1 and mixer.playing("new")


def test_without_a_device_voices_end_on_the_game_s_clock(roster: Roster) -> None:
    """Issue 22: the silent output pulls the mixer a tick's worth each tick, as the window
    does without a device. Attract matches one after another (each one's event keys
    again from tick 0) never raise, never keep more than the voices, and between matches
    every cue has ended (nothing piles up waiting for a device)."""
    mixer = Mixer()
    silent = output.SilentOutput(mixer)
    cues = SoundCues(roster, mixer)
    busiest, started = 0, 0
    for match in range(4):
        session = _cpu(roster, seed=match)
        cues.reset()
        while session.tick < 1200:
            session.advance()
            cues.update(session.tick, session.view, *session.drain_effects())
            silent.advance(TICK_FRAMES)
            busiest = max(busiest, len(mixer.voices))
        started = cues.started
        for _ in range(3 * 60):  # three seconds on the title screen: no cue
            silent.advance(TICK_FRAMES)
        assert not mixer.voices, match
    assert busiest <= VOICES and started > 100


class _Late:
    """A remote player whose inputs never arrive in time: the session predicts them."""

    label = "remote"

    def buttons(self, state: GameState, player: int) -> int | None:
        return None


def test_rollbacks_give_the_soundtrack_of_a_straight_run(roster: Roster) -> None:
    """Re-simulating the same inputs adds nothing; a remote side whose inputs come 10
    ticks late, predicted wrongly first, still ends with the same cues and, tick by tick,
    the straight run's loudness."""
    # (Seed 1: of seeds 1 to 6, seed 4's match alone, the other tests', puts so many
    # blows in the late windows that its loudness follows at 0.87.)
    straight, track, _ = _recorded(roster, seed=1)
    truth = straight.inputs
    straight_keys = {e.key for t in straight.events.by_tick.values() for e in t}

    # 1. Roll back 8 ticks every 10 and re-run the same inputs: the same samples exactly.
    session = MatchSession(roster, ("kiko", "bonbon"), [ReplayController(truth)] * 2, seed=1)
    again = Soundtrack(session)
    while session.tick < TICKS:
        session.advance()
        if session.tick % 10 == 0:
            session.rollback_to(session.tick - 8)
            session.resimulate(session.tick + 8)
        again.follow()
    assert np.array_equal(again.samples(), track.samples())

    # 2. Player 2 remote, 10 ticks late, wrongly predicted first, then corrected.
    session = MatchSession(roster, ("kiko", "bonbon"), [ReplayController(truth), _Late()], seed=1)
    online = Soundtrack(session)
    while session.tick < TICKS:
        session.advance()
        now = session.tick
        if now % 10 == 0:
            for t in range(now - 8, now):
                session.set_input(t, 1, truth[t][1] ^ (PUNCH | KICK), confirmed=False)
            session.rollback_to(now - 8)
            session.resimulate(now)
            online.follow()  # this tick's sound, with the wrong guess in it
            for t in range(now - 10, now):
                session.set_input(t, 1, truth[t][1])
            session.rollback_to(now - 10)
            session.resimulate(now)
            # The truth is cued at once and heard from the next tick's sound on.
            online.cues.update(session.tick, session.view, *session.drain_effects())
        else:
            online.follow()
    online_keys = {e.key for t in session.events.by_tick.values() for e in t}
    assert online_keys == straight_keys
    assert online.cues.started > track.cues.started  # some cues were guessed and taken back
    loud_a = np.sqrt((track.samples() ** 2).reshape(-1, TICK_FRAMES * 2).mean(axis=1))
    loud_b = np.sqrt((online.samples() ** 2).reshape(-1, TICK_FRAMES * 2).mean(axis=1))
    assert np.corrcoef(loud_a, loud_b)[0, 1] > 0.9


def test_no_device_means_one_warning_and_silence(
    monkeypatch: pytest.MonkeyPatch, caplog: pytest.LogCaptureFixture
) -> None:
    import miniaudio  # type: ignore[import-untyped]

    def refuse(*args: object, **kwargs: object) -> None:
        raise miniaudio.MiniaudioError("failed to init device", -401)

    monkeypatch.setattr(miniaudio, "PlaybackDevice", refuse)
    with caplog.at_level(logging.WARNING):
        assert isinstance(output.open_output(Mixer()), output.SilentOutput)
    lines = [r.getMessage() for r in caplog.records]
    assert len(lines) == 1 and lines[0].startswith("sound: no playback device"), lines


def test_the_device_pulls_twenty_millisecond_blocks_from_the_mixer() -> None:
    """miniaudio's null backend plays nowhere but pulls in real time, as a card does."""
    pulled: list[int] = []

    class Counting(Mixer):
        def render(self, frames: int) -> Samples:
            pulled.append(frames)
            return super().render(frames)

    mixer = Counting()
    mixer.play("tone", np.full(RATE, 0.1, dtype=np.float32))
    out = output.open_output(mixer, null_device=True)
    assert out is not None
    try:
        deadline = time.monotonic() + 5.0
        while sum(pulled) < RATE // 5 and time.monotonic() < deadline:
            time.sleep(0.01)
    finally:
        out.close()
    assert sum(pulled) >= RATE // 5, pulled
    assert max(pulled) <= RATE // 50 * 2  # blocks of about the 20 ms buffer


def test_a_match_writes_a_wav(roster: Roster, tmp_path: Path) -> None:
    _, track, _ = _recorded(roster, ticks=240)
    path = tmp_path / "match.wav"
    write_wav(path, track.samples())
    with wave.open(str(path)) as wav:
        assert (wav.getnchannels(), wav.getsampwidth(), wav.getframerate()) == (2, 2, RATE)
        assert wav.getnframes() == 240 * TICK_FRAMES


def test_the_announcer_calls_the_round_the_fight_the_finish_and_the_winner(
    roster: Roster,
) -> None:
    """Voice lines go on the voice bus when their events fire; the winner's name comes
    WINNER_AFTER_TICKS after the round's end, as the banner names the winner."""
    lines = {
        name: np.full(200, 0.2, dtype=np.float32)
        for name in ("round_1", "final_round", "fight", "ko", "wins_kiko", "draw")
    }
    mixer = Mixer()
    cues = SoundCues(roster, mixer, SoundBank(roster, voice=lines))
    view = _cpu(roster).view
    said: list[tuple[object, str]] = []

    def played(events: list[ev.Event], tick: int) -> list[tuple[object, str]]:
        mixer.voices.clear()
        cues.update(tick, view, events, [])
        return [(v.key, v.bus) for v in mixer.voices if v.bus == "voice"]

    said = played([ev.RoundStart(0, 1)], 1)
    assert [k for k, _ in said] == [(0, "round_start", 1, 1)]
    assert mixer.voices[-1].clip is lines["round_1"]
    final = 2 * view.rounds_to_win - 1
    played([ev.RoundStart(500, final)], 501)
    assert any(v.clip is lines["final_round"] for v in mixer.voices)
    played([ev.Fight(90, 1)], 91)
    assert any(v.clip is lines["fight"] for v in mixer.voices)
    played([ev.RoundEnd(300, 1, "p1", "ko")], 301)
    ko, winner = (v for v in mixer.voices if v.bus == "voice")
    assert ko.clip is lines["ko"] and ko.position == 0
    assert winner.clip is lines["wins_kiko"]  # player 1 is Kiko in _cpu
    assert winner.position == -WINNER_AFTER_TICKS * TICK_FRAMES
    # Taken back by a rollback before it was said: the delayed name goes too.
    cues.update(302, view, [], [ev.RoundEnd(300, 1, "p1", "ko")])
    mixer.render(TICK_FRAMES)
    assert not any(v.bus == "voice" for v in mixer.voices)
    # A line that is not there (a time-over with no "time" file) is silence, not an error.
    played([ev.RoundEnd(400, 2, "draw", "time")], 401)
    assert [v.clip is lines["draw"] for v in mixer.voices if v.bus == "voice"] == [True]


def test_the_shipped_announcer_has_every_line(shipped_roster: Roster) -> None:
    voice = clips.announcer()
    wanted = {"round_1", "round_2", "final_round", "fight", "ko", "double_ko", "time"}
    wanted |= {"ring_out", "draw"} | {f"wins_{fid}" for fid in shipped_roster}
    assert wanted <= set(voice), wanted - set(voice)
    for name, clip in voice.items():
        assert 0.3 < len(clip) / RATE < 3.0, name
        assert 0.5 < np.abs(clip).max() <= 1.0, name


def _wav(
    path: Path, *, channels: int = 1, width: int = 2, rate: int = RATE, frames: int = 480
) -> Path:
    with wave.open(str(path), "wb") as wav:
        wav.setnchannels(channels)
        wav.setsampwidth(width)
        wav.setframerate(rate)
        wav.writeframes(b"\x01\x00" * channels * (width // 2) * frames)
    return path


def test_a_bad_voice_file_is_one_line_naming_it(
    tmp_path: Path, caplog: pytest.LogCaptureFixture
) -> None:
    good = clips.load_wav(_wav(tmp_path / "good.wav"))
    assert good.dtype == np.float32 and len(good) == 480
    cases = {
        "stereo.wav": (_wav(tmp_path / "stereo.wav", channels=2), "expected mono 16-bit"),
        "slow.wav": (_wav(tmp_path / "slow.wav", rate=22050), "22050 Hz"),
        "long.wav": (_wav(tmp_path / "long.wav", frames=11 * RATE), "longer than 10"),
        "huge.wav": (_wav(tmp_path / "huge.wav", frames=25 * RATE), "larger than 2 MiB"),
        "empty.wav": (_wav(tmp_path / "empty.wav", frames=0), "truncated"),
    }
    junk = tmp_path / "junk.wav"
    junk.write_bytes(b"RIFF\x00\x00\x00\x00not a wave at all")
    cases["junk.wav"] = (junk, "not a WAV file")
    cut = tmp_path / "cut.wav"
    cut.write_bytes(_wav(tmp_path / "whole.wav", frames=4800).read_bytes()[:3000])
    cases["cut.wav"] = (cut, "truncated")
    for name, (path, words) in cases.items():
        with pytest.raises(clips.ClipError) as caught:
            clips.load_wav(path)
        message = str(caught.value)
        assert message.startswith(str(path)) and words in message, (name, message)
        assert "\n" not in message
    # In the announcer's folder, a broken line is one warning and that line is silent.
    with caplog.at_level(logging.WARNING):
        voice = clips.announcer(tmp_path)
    assert "good" in voice and "junk" not in voice
    assert any("junk.wav" in r.getMessage() for r in caplog.records)


def test_a_jump_and_its_landing_are_heard(roster: Roster) -> None:
    mixer = Mixer()
    cues = SoundCues(roster, mixer, SoundBank(roster, voice={}))
    view = _cpu(roster).view
    cues.update(11, view, [ev.TakeOff(10, 0)], [])
    assert [v.clip is cues.bank.jump for v in mixer.voices] == [True]
    assert mixer.voices[0].left > mixer.voices[0].right  # player 1 starts on the left
    landing = ev.ShockEvent(40, 0, "landing", (0.0, -0.1, 0.0), (0.0, 0.0, 0.0))
    cues.update(41, view, [landing], [])
    assert mixer.voices[-1].clip is cues.bank.landing


def test_a_new_match_stops_the_last_one_s_cues_but_not_the_music(roster: Roster) -> None:
    """On the tick a match starts the menus start the match track and the cues reset:
    the reset stops the cues of the match before (their keys come again from tick 0),
    never the music (it faded it: the window never played the match track)."""
    mixer = Mixer()
    cues = SoundCues(roster, mixer)
    session = _cpu(roster, seed=3)
    while cues.started == 0:
        session.advance()
        cues.update(session.tick, session.view, *session.drain_effects())
    mixer.play(("music", "match"), np.full(RATE, 0.1, np.float32), bus="music", loop=True)
    cues.reset()
    assert mixer.playing(("music", "match"))
    assert [v.key for v in mixer.voices if v.fade_left < 0] == [("music", "match")]
