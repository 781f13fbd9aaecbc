"""The screen flow, driven headless by scripted pads, as the window drives it."""

from __future__ import annotations

import datetime
from pathlib import Path

from game.app.devices import Pad
from game.app.flow import (
    ATTRACT_AFTER_TICKS,
    LEVEL_NAMES,
    MENU_AFTER_MATCH_TICKS,
    RESULTS_AFTER_TICKS,
    Flow,
    Side,
    level_index,
)
from game.app.replays import ReplayStore
from game.app.sound_settings import load_volumes
from game.replay import load_replay
from game.sim import events as ev
from game.sim.components import Health
from game.sim.fighters import FighterDef
from tests.pads import DOWN, KICK, NONE, PUNCH, RIGHT, START


def press(flow: Flow, pad: Pad, device: int = 0, devices: int = 2) -> None:
    """Press on one device for a tick, then release for a tick."""
    pads = [NONE] * devices
    pads[device] = pad
    flow.tick(pads)
    flow.tick([NONE] * devices)


def idle(flow: Flow, ticks: int, devices: int = 2) -> list[ev.Event]:
    events: list[ev.Event] = []
    for _ in range(ticks):
        events.extend(flow.tick([NONE] * devices))
    return events


def test_title_select_match_pause_results_title(roster: dict[str, FighterDef]) -> None:
    flow = Flow(roster)
    assert flow.screen == "title"
    press(flow, PUNCH)  # 1P VS CPU
    assert flow.screen == "select" and not flow.sides[0].cpu and flow.sides[1].cpu
    press(flow, RIGHT)  # player 1 picks the next fighter
    assert flow.sides[0].fighter == 1
    press(flow, PUNCH)  # ready
    press(flow, Pad(up=True))  # the CPU side: a harder level
    assert flow.sides[1].level == level_index("normal") + 1
    assert LEVEL_NAMES[flow.sides[1].level] == "5"
    press(flow, PUNCH)  # CPU ready: the match starts
    assert flow.screen == "match" and flow.match is not None
    assert flow.match.fighter_def(flow.match.fighters[0]).id == list(roster)[1]
    idle(flow, 100)
    press(flow, START)
    assert flow.screen == "pause"
    tick = flow.match.tick
    idle(flow, 30)
    assert flow.match.tick == tick  # paused: the simulation does not move
    press(flow, PUNCH)  # RESUME
    assert flow.screen == "match"
    # Finish the match quickly: knock player 1 out twice.
    for _ in range(2):
        p1 = flow.match.world.component(flow.match.fighters[0], Health)
        p1.hp = 0
        events = idle(flow, 400)
        assert any(isinstance(e, ev.RoundEnd) for e in events)
    idle(flow, RESULTS_AFTER_TICKS + 200)
    assert flow.screen == "results"
    assert flow.match.match.winner == "p2"
    press(flow, DOWN)
    press(flow, DOWN)
    press(flow, DOWN)  # TITLE
    press(flow, PUNCH)
    assert flow.screen == "title" and flow.match is None


def test_rematch_and_character_select_from_results(roster: dict[str, FighterDef]) -> None:
    flow = Flow(roster)
    press(flow, Pad(down=True))
    press(flow, Pad(down=True))  # WATCH
    press(flow, PUNCH)
    assert flow.screen == "select" and all(s.cpu for s in flow.sides)
    press(flow, PUNCH)
    press(flow, PUNCH)
    assert flow.screen == "match"
    first = flow.match
    idle(flow, 20000)
    assert flow.screen == "results"
    press(flow, PUNCH)  # REMATCH
    assert flow.screen == "match" and flow.match is not first
    idle(flow, 20000)
    press(flow, DOWN)
    press(flow, DOWN)
    press(flow, PUNCH)  # CHARACTER SELECT
    assert flow.screen == "select" and not any(s.ready for s in flow.sides)


def test_attract_mode_after_idle_and_back_on_any_input(roster: dict[str, FighterDef]) -> None:
    flow = Flow(roster)
    idle(flow, ATTRACT_AFTER_TICKS - 1)
    assert flow.screen == "title"
    events = idle(flow, 2)
    assert flow.screen == "attract" and flow.match is not None
    events = idle(flow, 2000)
    assert any(isinstance(e, ev.Hit) for e in events)  # a real fight is going on
    press(flow, Pad(guard=True), device=1)
    assert flow.screen == "title" and flow.match is None


def test_attract_mode_loops(roster: dict[str, FighterDef]) -> None:
    flow = Flow(roster)
    idle(flow, ATTRACT_AFTER_TICKS + 1)
    first = flow.match
    idle(flow, 20000)
    assert flow.screen == "attract" and flow.match is not first and flow.attract_count >= 2


def test_unplugged_pad_pauses_naming_the_player_until_it_returns(
    roster: dict[str, FighterDef],
) -> None:
    flow = Flow(roster)
    press(flow, PUNCH)
    press(flow, PUNCH)
    press(flow, PUNCH)
    assert flow.screen == "match"
    held = [Pad(right=True), NONE]
    flow.tick(held)
    flow.tick([None, NONE])  # device 0 (player 1's) pulled out
    assert flow.screen == "pause" and "P1" in flow.message
    tick = flow.match.tick
    for _ in range(10):
        flow.tick([None, NONE])
    flow.tick([None, PUNCH])  # menus do not let the game go on without the controller
    flow.tick([None, NONE])
    assert flow.screen == "pause" and flow.match.tick == tick
    flow.tick([NONE, NONE])  # it is back
    assert flow.message == ""
    press(flow, START)
    assert flow.screen == "match"


def test_another_device_can_take_over_an_unplugged_side(roster: dict[str, FighterDef]) -> None:
    flow = Flow(roster)
    press(flow, PUNCH, devices=3)
    press(flow, PUNCH, devices=3)
    press(flow, PUNCH, devices=3)
    flow.tick([None, NONE, NONE])
    assert flow.screen == "pause"
    flow.tick([None, NONE, START])
    assert flow.sides[0].device == 2 and flow.message == ""


def test_pause_restart_round_and_quit(roster: dict[str, FighterDef]) -> None:
    flow = Flow(roster)
    press(flow, Pad(down=True))
    press(flow, PUNCH)  # 2P VERSUS
    assert flow.sides[1].device < 0  # player 2 has not joined yet
    press(flow, PUNCH, device=1)  # joins
    assert flow.sides[1].device == 1 and not flow.sides[1].ready
    press(flow, PUNCH, device=0)
    press(flow, PUNCH, device=1)
    assert flow.screen == "match"
    idle(flow, 200)
    p2 = flow.match.world.component(flow.match.fighters[1], Health)
    p2.hp = 50
    press(flow, START, device=1)
    assert flow.screen == "pause"
    press(flow, DOWN)
    press(flow, PUNCH)  # RESTART ROUND
    p2 = flow.match.world.component(flow.match.fighters[1], Health)
    assert flow.screen == "match" and p2.hp == p2.max_hp
    assert flow.match.match.phase == "intro"
    press(flow, START)
    for _ in range(4):
        press(flow, DOWN)  # QUIT TO TITLE
    press(flow, PUNCH)
    assert flow.screen == "pause" and flow.confirming == "QUIT TO TITLE"
    press(flow, Pad(left=True))  # YES
    press(flow, PUNCH)
    assert flow.screen == "title"


def test_controls_screen_and_quit(roster: dict[str, FighterDef]) -> None:
    flow = Flow(roster)
    for _ in range(5):
        press(flow, DOWN)
    press(flow, PUNCH)
    assert flow.screen == "controls"
    press(flow, KICK)
    assert flow.screen == "title"
    assert flow.cursor == 5  # back on CONTROLS, where it was
    press(flow, DOWN)
    press(flow, DOWN)
    press(flow, PUNCH)  # QUIT: are you sure?
    assert not flow.quit and flow.confirming == "QUIT"
    press(flow, Pad(left=True))  # YES
    press(flow, PUNCH)
    assert flow.quit


def test_the_sound_screen_sets_and_saves_the_volumes(
    roster: dict[str, FighterDef], tmp_path: Path
) -> None:
    saved = tmp_path / "sound.toml"
    flow = Flow(roster, sound_file=saved)
    for _ in range(6):
        press(flow, DOWN)
    press(flow, PUNCH)  # SOUND
    assert flow.screen == "sound" and flow.cursor == 0
    press(flow, Pad(right=True))  # master 80 -> 90
    press(flow, DOWN)
    press(flow, DOWN)
    press(flow, DOWN)  # music
    for _ in range(9):
        press(flow, Pad(left=True))  # 70 -> 0, and no lower
    assert flow.volumes.of("master") == 90 and flow.volumes.of("music") == 0
    assert not saved.exists()  # written when leaving, once
    press(flow, KICK)
    assert flow.screen == "title" and flow.cursor == 6  # back on SOUND
    volumes, warnings = load_volumes(saved)
    assert warnings == [] and volumes == flow.volumes
    # From the pause menu too, back to the pause menu; nothing changed, nothing written.
    saved.unlink()
    flow.start_match([Side(cpu=False, device=0), Side(cpu=True, device=-1, fighter=1)])
    press(flow, START)
    for _ in range(3):
        press(flow, DOWN)
    press(flow, PUNCH)
    assert flow.screen == "sound"
    press(flow, START)
    assert flow.screen == "pause" and flow.cursor == 3
    assert not saved.exists()


def test_a_new_challenger_joins_a_match_against_the_cpu(roster: dict[str, FighterDef]) -> None:
    flow = Flow(roster)
    press(flow, PUNCH, devices=3)
    press(flow, PUNCH, devices=3)
    press(flow, PUNCH, devices=3)
    assert flow.screen == "match" and flow.sides[1].cpu
    idle(flow, 100, devices=3)
    press(flow, START, device=2, devices=3)  # a gamepad plugged in mid-game presses start
    assert flow.screen == "select" and not flow.sides[1].cpu and flow.sides[1].device == 2
    assert "CHALLENGER" in flow.message
    press(flow, PUNCH, device=0, devices=3)
    press(flow, PUNCH, device=2, devices=3)
    assert flow.screen == "match" and flow.message == ""


def test_replay_screen_plays_the_recorded_inputs_exactly(roster: dict[str, FighterDef]) -> None:
    from game.sim.state import checksum
    from tests.scenario import play_cpu

    live = play_cpu(roster, ("kiko", "tetsu"), seed=4, max_ticks=900)
    flow = Flow(roster)
    flow.start_replay(live.session.to_replay())
    assert flow.screen == "replay"
    idle(flow, 900)
    assert flow.match is not None and checksum(flow.match) == checksum(live.state)
    idle(flow, RESULTS_AFTER_TICKS)
    assert flow.quit  # the recording is over
    other = Flow(roster)
    other.start_replay(live.session.to_replay())
    idle(other, 10)
    press(other, PUNCH)  # any input leaves the replay
    assert other.screen == "title"


def test_a_notice_shows_for_a_while_then_goes(roster: dict[str, FighterDef]) -> None:
    flow = Flow(roster)
    flow.announce("GAMEPAD 1 CONNECTED: PRESS START TO JOIN", seconds=1.0)
    idle(flow, 59)
    assert flow.notice.startswith("GAMEPAD 1")
    idle(flow, 1)
    assert flow.notice == ""


def _store(tmp_path: object) -> ReplayStore:
    from pathlib import Path

    assert isinstance(tmp_path, Path)
    clock = iter(datetime.datetime(2026, 12, 14, 15, 30, s) for s in range(60))
    return ReplayStore(tmp_path / "replays", now=lambda: next(clock))


def test_a_human_match_is_saved_and_replays_to_the_same_checksum(
    roster: dict[str, FighterDef], tmp_path: object
) -> None:
    """Two people play (with a round restarted from the pause menu), save the replay
    from the results screen, and watch it from REPLAYS: the very same match."""
    from game.sim.state import checksum

    store = _store(tmp_path)
    flow = Flow(roster, store=store)
    press(flow, DOWN)
    press(flow, PUNCH)  # 2P VERSUS
    press(flow, PUNCH, device=1)  # player 2 joins
    press(flow, PUNCH, device=0)
    press(flow, PUNCH, device=1)
    assert flow.screen == "match"
    fists = [Pad(right=True), Pad(punch=True), NONE, Pad(kick=True), Pad(left=True, guard=True)]
    for t in range(300):
        flow.tick([fists[t % 5], fists[(t // 3) % 5]])
    press(flow, START)
    press(flow, DOWN)
    press(flow, PUNCH)  # RESTART ROUND
    assert flow.match is not None and flow.match.match.phase == "intro"
    for t in range(12000):
        if flow.screen == "results":
            break
        flow.tick([fists[(t // 2) % 5], fists[(t // 7) % 5]])
    assert flow.screen == "results"
    played = checksum(flow.match) if flow.match else ""
    winner = flow.match.match.winner if flow.match else None
    idle(flow, MENU_AFTER_MATCH_TICKS)
    press(flow, DOWN)
    press(flow, PUNCH)  # SAVE REPLAY
    saved = store.listing()
    assert len(saved) == 1 and flow.message.startswith("SAVED AS")
    names = [roster[f].name.lower() for f in roster][:2]
    assert saved[0].name.startswith(f"2026-12-14_1530-00_{names[0]}-vs-{names[1]}_")
    assert saved[0].name.endswith(("-wins.replay.json", "draw.replay.json"))
    press(flow, PUNCH)  # saving again writes no second file
    assert len(store.listing()) == 1
    replay = load_replay(saved[0])
    assert replay.players == ("human", "human")
    assert any(name == "restart_round" for _, name in replay.commands)

    press(flow, DOWN)
    press(flow, DOWN)
    press(flow, PUNCH)  # TITLE: the cursor on 2P VERSUS, the item last chosen
    assert flow.screen == "title" and flow.cursor == 1
    for _ in range(3):
        press(flow, DOWN)
    press(flow, PUNCH)  # REPLAYS
    assert flow.screen == "replays" and flow.replay_files == saved
    press(flow, PUNCH)  # watch it
    assert flow.screen == "replay"
    idle(flow, len(replay.inputs))
    assert flow.match is not None and checksum(flow.match) == played == replay.checksum
    assert flow.match.match.winner == winner
    idle(flow, RESULTS_AFTER_TICKS)
    assert flow.screen == "replays" and not flow.quit  # back to the list, not out


def test_a_broken_saved_replay_says_so_and_the_list_stays(
    roster: dict[str, FighterDef], tmp_path: object
) -> None:
    store = _store(tmp_path)
    store.folder.mkdir(parents=True)
    (store.folder / "2026-01-01_0000-00_a-vs-b_draw.replay.json").write_text("{", "utf-8")
    flow = Flow(roster, store=store)
    for _ in range(4):
        press(flow, DOWN)
    press(flow, PUNCH)  # REPLAYS
    assert flow.screen == "replays" and len(flow.replay_files) == 1
    press(flow, PUNCH)
    assert flow.screen == "replays"
    assert "truncated or corrupt" in flow.message
    press(flow, KICK)
    assert flow.screen == "title"


def test_no_saved_replays_yet(roster: dict[str, FighterDef], tmp_path: object) -> None:
    flow = Flow(roster, store=_store(tmp_path))
    for _ in range(4):
        press(flow, DOWN)
    press(flow, PUNCH)
    assert flow.screen == "replays" and flow.message == "NO SAVED REPLAYS YET"
    press(flow, PUNCH)  # nothing to watch
    assert flow.screen == "replays"


def _to_results(flow: Flow) -> None:
    """A CPU-vs-CPU match (Watch) played to its results screen."""
    for _ in range(2):
        press(flow, DOWN)
    press(flow, PUNCH)  # WATCH
    press(flow, PUNCH)
    press(flow, PUNCH)
    assert flow.screen == "match"
    for _ in range(40000):
        if flow.screen == "results":
            return
        flow.tick([NONE, NONE])
    raise AssertionError("the match never ended")


def test_a_punch_held_or_mashed_from_the_match_does_not_pick_rematch(
    roster: dict[str, FighterDef],
) -> None:
    flow = Flow(roster)
    _to_results(flow)
    # Mashing punch as the results appear, then holding it: nothing is chosen.
    for t in range(MENU_AFTER_MATCH_TICKS):
        flow.tick([PUNCH if t % 2 else NONE, NONE])
    for _ in range(30):
        flow.tick([PUNCH, NONE])
    assert flow.screen == "results"
    flow.tick([NONE, NONE])  # let go: the menu answers from now on
    press(flow, PUNCH)
    assert flow.screen == "match"  # REMATCH


def test_kick_resumes_from_pause(roster: dict[str, FighterDef]) -> None:
    flow = Flow(roster)
    press(flow, PUNCH)  # 1P VS CPU
    press(flow, PUNCH)
    press(flow, PUNCH)
    assert flow.screen == "match"
    press(flow, START)
    assert flow.screen == "pause"
    press(flow, KICK)
    assert flow.screen == "match"


def test_one_player_chosen_with_player_2_keys_can_pick_with_player_1_keys(
    roster: dict[str, FighterDef],
) -> None:
    flow = Flow(roster)
    press(flow, START, device=1)  # Backspace: player 2's start key
    assert flow.screen == "select"
    press(flow, Pad(right=True), device=0)
    assert flow.sides[0].fighter == 1
    press(flow, PUNCH, device=0)  # ready with player 1's keys: they play the match
    assert flow.sides[0].ready and flow.sides[0].device == 0


def test_any_key_ends_the_attract_mode(roster: dict[str, FighterDef]) -> None:
    flow = Flow(roster)
    idle(flow, ATTRACT_AFTER_TICKS + 1)
    assert flow.screen == "attract"
    idle(flow, 30)
    assert flow.screen == "attract"
    flow.tick([NONE, NONE], key=True)  # Enter, Space or X: no control, but a key
    assert flow.screen == "title"


def _knocked_out_to_results(flow: Flow) -> None:
    """1P VS CPU, player 1 knocked out twice: the results screen, answering."""
    press(flow, PUNCH)
    press(flow, PUNCH)
    press(flow, PUNCH)
    assert flow.screen == "match" and flow.match is not None
    for _ in range(800):
        if flow.screen == "results":
            break
        if flow.match.match.phase == "fight":
            flow.match.world.component(flow.match.fighters[0], Health).hp = 0
        flow.tick([NONE, NONE])
    assert flow.screen == "results"
    idle(flow, MENU_AFTER_MATCH_TICKS)


UP = Pad(up=True)
LEFT = Pad(left=True)


def test_the_menus_stop_at_their_ends_rather_than_wrap_onto_quit(
    roster: dict[str, FighterDef],
) -> None:
    flow = Flow(roster)
    press(flow, UP)  # on the first item: stays there, not on QUIT
    assert flow.cursor == 0
    for _ in range(12):
        press(flow, DOWN)
    assert flow.cursor == 7  # QUIT, the last: no further
    press(flow, UP)
    press(flow, UP)
    press(flow, UP)
    press(flow, PUNCH)  # REPLAYS
    assert flow.screen == "replays"
    press(flow, KICK)
    for _ in range(6):
        press(flow, UP)
    assert flow.cursor == 0
    press(flow, PUNCH)  # 1P VS CPU
    press(flow, PUNCH)
    press(flow, PUNCH)
    press(flow, START)
    assert flow.screen == "pause"
    press(flow, UP)  # on RESUME: stays (no wrap onto QUIT TO TITLE)
    press(flow, PUNCH)
    assert flow.screen == "match"


def test_quit_asks_first_and_no_is_chosen(roster: dict[str, FighterDef]) -> None:
    flow = Flow(roster)
    for _ in range(7):
        press(flow, DOWN)
    press(flow, START)  # QUIT (Esc chooses on the title)
    assert flow.confirming == "QUIT" and not flow.quit
    press(flow, PUNCH)  # NO, chosen at first
    assert not flow.quit and not flow.confirming and flow.cursor == 7
    for no in (START, KICK):  # Esc again, or kick: NO, never YES
        press(flow, PUNCH)
        assert flow.confirming == "QUIT"
        press(flow, no)
        assert not flow.quit and not flow.confirming
    press(flow, PUNCH)
    press(flow, LEFT)  # YES
    press(flow, RIGHT)  # NO
    press(flow, PUNCH)
    assert not flow.quit
    press(flow, PUNCH)
    press(flow, UP)  # YES (up works too)
    press(flow, PUNCH)
    assert flow.quit


def test_quit_to_title_from_pause_asks_first(roster: dict[str, FighterDef]) -> None:
    flow = Flow(roster)
    press(flow, PUNCH)
    press(flow, PUNCH)
    press(flow, PUNCH)
    press(flow, START)
    for _ in range(4):
        press(flow, DOWN)
    press(flow, PUNCH)  # QUIT TO TITLE
    assert flow.screen == "pause" and flow.confirming == "QUIT TO TITLE"
    assert flow.match is not None
    tick = flow.match.tick
    press(flow, START)  # Esc: NO; still paused, the menu on QUIT TO TITLE
    assert flow.screen == "pause" and not flow.confirming and flow.cursor == 4
    assert flow.match.tick == tick
    press(flow, PUNCH)
    press(flow, PUNCH)  # NO
    assert flow.screen == "pause" and flow.session is not None
    press(flow, PUNCH)
    press(flow, LEFT)
    press(flow, PUNCH)  # YES
    assert flow.screen == "title" and flow.session is None


def test_start_on_the_results_picks_nothing(roster: dict[str, FighterDef]) -> None:
    """Esc (the keyboard's start) on the results, cursor on REMATCH: no rematch."""
    flow = Flow(roster)
    _knocked_out_to_results(flow)
    assert flow.cursor == 0
    press(flow, START)
    press(flow, START, device=1)
    assert flow.screen == "results"
    press(flow, PUNCH)
    assert flow.screen == "match"  # REMATCH, with punch


def test_the_title_cursor_comes_back_to_the_item_last_chosen(
    roster: dict[str, FighterDef], tmp_path: Path
) -> None:
    flow = Flow(roster, store=_store(tmp_path))
    for item, back in ((2, KICK), (3, KICK), (4, KICK), (1, KICK)):  # WATCH, ONLINE...
        while flow.cursor < item:
            press(flow, DOWN)
        while flow.cursor > item:
            press(flow, UP)
        press(flow, PUNCH)
        assert flow.screen != "title"
        press(flow, back)
        assert flow.screen == "title" and flow.cursor == item, (item, flow.cursor)
    press(flow, UP)
    press(flow, PUNCH)  # 1P VS CPU, to a match and back from its pause
    press(flow, PUNCH)
    press(flow, PUNCH)
    press(flow, START)
    for _ in range(4):
        press(flow, DOWN)
    press(flow, PUNCH)
    press(flow, LEFT)
    press(flow, PUNCH)
    assert flow.screen == "title" and flow.cursor == 0
    press(flow, DOWN)
    press(flow, DOWN)
    idle(flow, ATTRACT_AFTER_TICKS + 1)  # left on WATCH: the attract mode, then back
    assert flow.screen == "attract"
    press(flow, PUNCH)
    assert flow.screen == "title" and flow.cursor == 2


def test_a_held_direction_repeats_in_the_menus(roster: dict[str, FighterDef]) -> None:
    """400 ms held, then every 100 ms: counted in the flow's 60 Hz ticks."""
    flow = Flow(roster)
    seen = []
    for _ in range(24 + 1 + 6 * 3):
        flow.tick([DOWN, NONE])
        seen.append(flow.cursor)
    assert seen[0] == 1 and seen[23] == 1  # pressed, then held 23 ticks: no repeat yet
    assert seen[24] == 2 and seen[29] == 2 and seen[30] == 3 and seen[36] == 4
    assert seen[42] == 5
    flow.tick([NONE, NONE])
    flow.tick([DOWN, NONE])
    assert flow.cursor == 6  # let go and pressed again: one step, the count starts over


def test_a_held_direction_does_not_flicker_kids_mode(roster: dict[str, FighterDef]) -> None:
    flow = Flow(roster)
    press(flow, PUNCH)  # 1P VS CPU
    on = flow.kids_on(0)
    for _ in range(120):
        flow.tick([DOWN, NONE])
    assert flow.kids_on(0) is not on  # toggled once, by the press, not by the hold


def test_the_results_line_stays_on_the_results(
    roster: dict[str, FighterDef], tmp_path: Path
) -> None:
    """SAVED AS ... is the results screen's: CHARACTER SELECT does not show it."""
    flow = Flow(roster, store=_store(tmp_path))
    _knocked_out_to_results(flow)
    press(flow, DOWN)
    press(flow, PUNCH)  # SAVE REPLAY
    assert flow.message.startswith("SAVED AS")
    press(flow, DOWN)
    press(flow, PUNCH)  # CHARACTER SELECT
    assert flow.screen == "select" and flow.message == ""


def test_m_mutes_and_says_so(roster: dict[str, FighterDef]) -> None:
    flow = Flow(roster)
    flow.key_named("mute")
    assert flow.muted and flow.notice == "SOUND OFF"
    flow.key_named("mute")
    assert not flow.muted and flow.notice == "SOUND ON"
    flow.screen = "address"  # typing a host's name: M is a letter there
    flow.key_named("mute")
    assert not flow.muted
