"""The screens a player goes through, as a state machine stepped once per 60 Hz tick.

    title -> select -> match <-> pause
                         |-> results -> (rematch | save replay | select | title)
    title -> replays (saved matches) -> replay -> replays
    title --(20 s idle)--> attract (CPU vs CPU, loops) --(any input)--> title
    title -> online (HOST | JOIN | WATCH): the screens of game/app/online.py

QUIT (title), QUIT TO TITLE (pause) and LEAVE MATCH (online) ask "are you sure" first, NO
chosen; menus stop at their ends and repeat a held direction (game/app/menus.py).

`Flow.tick(pads)` takes each device's controls for the tick, moves the menus and
advances the match's `MatchSession` (a person's side is a controller holding what their
device reads this very tick; the CPU's is the CPU policy), and returns the tick's events.
It draws nothing and reads no clock (saved replays are named by the store's clock), so
tests drive it with scripted pads exactly as the window does with real ones.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path

from game.app import online
from game.app.devices import (
    NEUTRAL_PAD,
    NO_PRESS,
    MenuPress,
    Pad,
    menu_press,
    newly_pressed,
    to_buttons,
)
from game.app.menus import (
    CONFIRM_NO,
    DIRECTIONS,
    LEAVING_ITEMS,
    MENU_AFTER_MATCH_TICKS,
    PAUSE_ITEMS,
    RESULT_ITEMS,
    RESULTS_AFTER_TICKS,
    TITLE_ITEMS,
    answer_confirm,
    device_of,
    first_press,
    held_ticks,
    move_cursor,
    next_seed,
    with_repeats,
)
from game.app.online import DEFAULT_ADDRESS, NetHooks, OnlineLink
from game.app.replays import ReplayStore
from game.app.sound_settings import CHANNELS, Volumes, save_volumes
from game.controllers import CpuController, HeldController
from game.net.peer import DEFAULT_DELAY
from game.net.udp import DEFAULT_PORT
from game.replay import Replay, ReplayError, check_fighters
from game.session import Controller, MatchSession, replay_session
from game.sim import rng
from game.sim.constants import TICK_HZ
from game.sim.cpu import LEVEL_ALIASES, LEVELS
from game.sim.events import Event
from game.sim.fighters import FighterDef
from game.sim.state import GameState, MatchConfig

ATTRACT_AFTER_TICKS = 20 * TICK_HZ
UNJOINED = -2  # a person's side no device has claimed yet (2P versus, before P2 joins)
# The SOUND screen: a volume a line (left / right: VOLUME_STEP percent), then BACK.
SOUND_ITEMS = (*(c.upper() for c in CHANNELS), "BACK")
VOLUME_STEP = 10
REPLAYS_SHOWN = 8  # lines of the replay list on screen at once
# The CPU levels as the select screen names them: 1 to 8, the named ones with their names.
# Kids mode is on by default for a person against a CPU at this level or under.
KIDS_LEVELS = 2
LEVEL_NAMES = tuple(
    " ".join([number, *(alias for alias, n in LEVEL_ALIASES.items() if n == number)])
    for number in LEVELS
)


def level_index(level: str) -> int:
    """A CPU level's index into LEVEL_NAMES, from its number or name ("4", "normal")."""
    return list(LEVELS).index(LEVEL_ALIASES.get(level, level))


@dataclass
class Side:
    """Who plays one side: a person (on device `device`) or the CPU at `level`. A side
    given by the command line as `idle` or a pattern is a CPU side whose `controller`
    plays instead of the CPU policy."""

    cpu: bool
    device: int  # index into the pads passed to tick (ignored for the CPU)
    fighter: int = 0  # index into the roster
    level: int = field(default_factory=lambda: level_index("normal"))  # into LEVEL_NAMES
    ready: bool = False
    controller: Controller | None = None
    # Kids mode for a person's side: None follows the rule (on against a CPU at level 1
    # or 2), True / False as the player set it on the select screen.
    kids: bool | None = None


@dataclass
class Flow:
    roster: Mapping[str, FighterDef]
    screen: str = "title"
    cursor: int = 0
    # The title's item last chosen (or moved to): the cursor is back there on the title.
    title_cursor: int = 0
    # A leaving item chosen (QUIT, QUIT TO TITLE, LEAVE MATCH): "are you sure", asked
    # over the menu until answered; the answer chosen (CONFIRM_ITEMS: NO at first).
    confirming: str = ""
    confirm_answer: int = CONFIRM_NO
    # M: the sound off (the window's mixer follows it), said on screen.
    muted: bool = False
    idle_ticks: int = 0
    sides: list[Side] = field(default_factory=list)
    session: MatchSession | None = None
    # Where SAVE REPLAY writes and REPLAYS lists; None: the game keeps no replays.
    store: ReplayStore | None = None
    match_seed: int = 1
    over_ticks: int = 0
    previous_screen: str = ""
    message: str = ""
    # A passing line at the bottom of the screen (a gamepad plugged in), and its ticks.
    notice: str = ""
    notice_ticks: int = 0
    quit: bool = False
    attract_count: int = 0
    unplugged: set[int] = field(default_factory=set)
    # The REPLAYS list, and whether the replay being watched came from it (else from
    # the command line: the window closes when it ends).
    replay_files: list[Path] = field(default_factory=list)
    replay_from_list: bool = False
    replay_ticks: int = 0
    saved_to: Path | None = None
    # The screen and cursor CONTROLS was opened from, to come back to.
    previous_cursor: int = 0
    # The sound volumes (the window's mixer follows them), and the file the SOUND screen
    # saves them to when they were changed (None: not saved).
    volumes: Volumes = field(default_factory=Volumes)
    sound_file: Path | None = None
    volumes_changed: bool = False
    # Ticks (and a release of every control) before the results menu answers.
    menu_lock_ticks: int = 0
    menu_locked: bool = False
    # Online play: how the flow reaches the network (None: it cannot), the link of the
    # session on now, the address JOIN types and the port HOST listens on.
    net: NetHooks | None = None
    online: OnlineLink | None = None
    address: str = DEFAULT_ADDRESS
    address_for: str = "join"  # what ENTER on the address does: "join" or "watch"
    # The address shown is the last one, selected: the first key typed replaces it.
    address_fresh: bool = False
    host_port: int = DEFAULT_PORT
    online_rules: MatchConfig = field(default_factory=MatchConfig)  # a host's; they win
    online_delay: int = DEFAULT_DELAY  # this side's input delay online, ticks
    online_fighter: int = 0  # the last fighter picked online: the next pick starts there
    _hands: list[HeldController] = field(default_factory=list)
    _before: list[Pad] = field(default_factory=list)
    # Per device, the ticks each direction has been held (menus repeat it), and this
    # tick's presses without the repeats (a toggle answers only to a press).
    _held: list[tuple[int, ...]] = field(default_factory=list)
    _fresh: list[MenuPress] = field(default_factory=list)

    @property
    def fighter_ids(self) -> list[str]:
        return list(self.roster)

    @property
    def match(self) -> GameState | None:
        """The state of the match on screen, if any (read-only: the session owns it)."""
        return self.session.state if self.session is not None else None

    # -- the tick -----------------------------------------------------------------------

    def tick(self, pads: Sequence[Pad | None], *, key: bool = False) -> list[Event]:
        """One 60 Hz tick. `pads[i]` is device i's controls, None if it is unplugged;
        `key`: some key went down this tick, bound or not (the window's key callback)."""
        live = [p if p is not None else NEUTRAL_PAD for p in pads]
        while len(self._before) < len(live):
            self._before.append(NEUTRAL_PAD)
            self._held.append((0,) * len(DIRECTIONS))
        presses = [menu_press(p, self._before[i]) for i, p in enumerate(live)]
        self._held = [held_ticks(self._held[i], p) for i, p in enumerate(live)]
        self._fresh = presses
        presses = [with_repeats(p, self._held[i]) for i, p in enumerate(presses)]
        # Any newly pressed control or key at all (guard, Enter, X included): wakes the
        # title, ends attract.
        anything = key or any(newly_pressed(p, self._before[i]) for i, p in enumerate(live))
        if self.menu_locked:
            if self.menu_lock_ticks:
                self.menu_lock_ticks -= 1
            if not self.menu_lock_ticks and not any(p.any() for p in live):
                self.menu_locked = False
            else:
                presses = [NO_PRESS for _ in presses]
                self._fresh = presses
        self._before = list(live)
        if self.notice_ticks:
            self.notice_ticks -= 1
            if not self.notice_ticks:
                self.notice = ""
        screen, message = self.screen, self.message
        events: list[Event] = []
        if self.screen in online.ONLINE_SCREENS:
            online.ONLINE_SCREENS[self.screen](self, live, presses)
        else:
            events = getattr(self, f"_tick_{self.screen}")(live, presses, pads, anything)
        if self.screen != screen:
            self._left(screen, message)
        return events

    def _left(self, screen: str, message: str) -> None:
        """The flow has just left `screen`: what that screen said (a replay SAVED AS,
        a refusal) and an unanswered "are you sure" stay behind; a line set on the way
        out (HERE COMES A NEW CHALLENGER, OPPONENT LEFT) is the next screen's."""
        if self.message == message:
            self.message = ""
        self.confirming, self.confirm_answer = "", CONFIRM_NO

    # -- online play (game.app.online) ----------------------------------------------------

    def start_online(self, role: int, where: str = "", *, fighter: int = 0) -> None:
        online.start_online(self, role, where, fighter=fighter)

    def leave_online(self) -> None:
        online.leave_online(self)

    def start_watching(self, address: str) -> None:
        online.start_watching(self, address)

    def type_text(self, text: str) -> None:
        online.type_text(self, text)

    def key_named(self, name: str) -> None:
        if name == "mute":
            if self.screen != "address":  # there, M is a letter of a host's name
                self.toggle_mute()
            return
        online.key_named(self, name)

    def toggle_mute(self) -> None:
        """M: the sound off or back on, and a line saying which."""
        self.muted = not self.muted
        self.announce("SOUND OFF" if self.muted else "SOUND ON", 1.5)

    def announce(self, text: str, seconds: float = 3.0) -> None:
        """Show `text` at the bottom of every screen for a while."""
        self.notice, self.notice_ticks = text, round(seconds * TICK_HZ)

    def kids_on(self, index: int) -> bool:
        """Whether side `index` plays in Kids mode: never the CPU; a person as set on the
        select screen, else on against a CPU at level KIDS_LEVELS or under."""
        side = self.sides[index]
        if side.cpu:
            return False
        if side.kids is not None:
            return side.kids
        other = self.sides[1 - index]
        return (
            other.cpu and other.controller is None and int(list(LEVELS)[other.level]) <= KIDS_LEVELS
        )

    def start_match(self, sides: list[Side], seed: int | None = None) -> None:
        self.sides = sides
        if seed is not None:
            self.match_seed = seed
        ids = self.fighter_ids
        self._hands = [HeldController() for _ in sides]
        controllers: list[Controller] = [
            (side.controller or CpuController(list(LEVELS)[side.level])) if side.cpu else hand
            for side, hand in zip(sides, self._hands, strict=True)
        ]
        kids = sum(1 << i for i in range(len(sides)) if self.kids_on(i))
        self.session = MatchSession(
            self.roster,
            (ids[sides[0].fighter], ids[sides[1].fighter]),
            controllers,
            seed=self.match_seed,
            config=MatchConfig(kids=kids),
        )
        self.match_seed = next_seed(self.match_seed)
        self.over_ticks = 0
        self.screen = "match"
        self.message = ""
        self.saved_to = None

    # -- screens ------------------------------------------------------------------------

    def _tick_title(
        self, live: list[Pad], presses: list[MenuPress], pads: Sequence[Pad | None], anything: bool
    ) -> list[Event]:
        self.idle_ticks = 0 if anything else self.idle_ticks + 1
        press = first_press(presses)
        if self.confirming:
            if self.answered(press):
                self.quit = True
            return []
        self.cursor = move_cursor(self.cursor, press, len(TITLE_ITEMS))
        self.title_cursor = self.cursor
        if press.confirm or press.start:
            choice = TITLE_ITEMS[self.cursor]
            if choice in LEAVING_ITEMS:
                self.ask(choice)
            elif choice == "1P VS CPU":
                self._to_select(
                    [
                        Side(cpu=False, device=device_of(presses)),
                        Side(cpu=True, device=-1, fighter=1),
                    ]
                )
            elif choice == "2P VERSUS":
                # Player 2 joins in the select screen from any other device.
                chooser = device_of(presses)
                self._to_select(
                    [Side(cpu=False, device=chooser), Side(cpu=False, device=UNJOINED, fighter=1)]
                )
            elif choice == "WATCH":
                self._to_select([Side(cpu=True, device=-1), Side(cpu=True, device=-1, fighter=1)])
            elif choice == "ONLINE":
                self.screen, self.cursor, self.message = "online", 0, ""
            elif choice == "REPLAYS":
                self._to_replays()
            elif choice == "CONTROLS":
                self._to_controls("title")
            elif choice == "SOUND":
                self._to_sound("title")
        elif self.idle_ticks >= ATTRACT_AFTER_TICKS:
            self.start_attract()
        return []

    def ask(self, item: str) -> None:
        """A leaving item chosen: "are you sure" first, NO chosen."""
        self.confirming, self.confirm_answer = item, CONFIRM_NO

    def answered(self, press: MenuPress) -> bool:
        """One tick of the "are you sure" on screen: True once answered YES; NO (or kick,
        or start) puts the menu back as it was."""
        self.confirm_answer, yes = answer_confirm(self.confirm_answer, press)
        if yes is not None:
            self.confirming, self.confirm_answer = "", CONFIRM_NO
        return bool(yes)

    def _to_select(self, sides: list[Side]) -> None:
        count = len(self.roster)
        for side in sides:
            side.fighter %= count
        self.sides = sides
        self.screen = "select"
        self.cursor = 0

    def _join(self, side: Side, presses: list[MenuPress]) -> None:
        """A device no side uses presses punch or start: it takes this side."""
        taken = {s.device for s in self.sides if not s.cpu}
        for i, p in enumerate(presses):
            if (p.confirm or p.start) and i not in taken:
                side.device = i
                return

    def _tick_select(
        self, live: list[Pad], presses: list[MenuPress], pads: Sequence[Pad | None], anything: bool
    ) -> list[Event]:
        """Each person picks with their own device (left/right, punch = ready, kick =
        back). Then CPU sides are picked in turn, by the first person (or, in Watch, by
        any device): left/right the fighter, up/down the CPU level."""
        count = len(self.roster)
        humans = [s for s in self.sides if not s.cpu]
        cpus = [s for s in self.sides if s.cpu]
        readied_now = False
        # 1P vs CPU: whichever device chose it, any device acts for the person here, and
        # the one that readies the fighter plays the match (Backspace on the title, then
        # player 1's keys, must not leave that player locked out).
        solo = len(humans) == 1 and bool(cpus)
        for side in humans:
            if side.device == UNJOINED:
                self._join(side, presses)
                continue
            source = side.device
            press = presses[side.device] if 0 <= side.device < len(presses) else NO_PRESS
            if solo and not side.ready and not press.any():
                press, source = first_press(presses), device_of(presses)
                if press.confirm or press.start:
                    side.device = source
            if side.ready:
                if press.back and not any(c.ready for c in cpus):
                    side.ready = False
                continue
            if press.back and not any(s.ready for s in self.sides):
                self.to_title()
                return []
            side.fighter = (side.fighter + press.right - press.left) % count
            fresh = self._fresh[source] if 0 <= source < len(self._fresh) else NO_PRESS
            if (press.up or press.down) and (fresh.up or fresh.down):  # (held: no flicker)
                side.kids = not self.kids_on(self.sides.index(side))
            if press.confirm or press.start:
                side.ready = readied_now = True
        if all(h.ready for h in humans) and not readied_now:
            pending = next((c for c in cpus if not c.ready), None)
            press = (
                presses[humans[0].device]
                if humans and 0 <= humans[0].device < len(presses)
                else first_press(presses)
            )
            if pending is not None:
                if press.back:
                    done = [c for c in cpus if c.ready]
                    if done:
                        done[-1].ready = False
                    elif humans:
                        humans[-1].ready = False
                    else:
                        self.to_title()
                        return []
                else:
                    pending.fighter = (pending.fighter + press.right - press.left) % count
                    levels = len(LEVEL_NAMES)
                    pending.level = (pending.level + press.up - press.down) % levels
                    if press.confirm or press.start:
                        pending.ready = True
        if all(s.ready for s in self.sides):
            self.message = ""
            self.start_match(self.sides)
        return []

    def _tick_match(
        self, live: list[Pad], presses: list[MenuPress], pads: Sequence[Pad | None], anything: bool
    ) -> list[Event]:
        assert self.match is not None
        if self.online is not None:
            return online.tick_online_match(self, live, presses)
        # A person's pad pulled out mid-match: their input goes neutral and the game pauses.
        for side_index, side in enumerate(self.sides):
            if side.cpu:
                continue
            gone = side.device >= len(pads) or pads[side.device] is None
            if gone and side.device not in self.unplugged:
                self.unplugged.add(side.device)
                self.message = f"P{side_index + 1}: CONTROLLER DISCONNECTED"
                self.previous_screen, self.screen = "match", "pause"
                self.cursor = 0
                return []
        for side in self.sides:
            if not side.cpu and 0 <= side.device < len(presses) and presses[side.device].start:
                self.previous_screen, self.screen = "match", "pause"
                self.cursor = 0
                return []
        # Here comes a new challenger: a free device presses start against the CPU.
        if any(s.cpu for s in self.sides) and any(not s.cpu for s in self.sides):
            taken = {s.device for s in self.sides if not s.cpu}
            for i, p in enumerate(presses):
                if p.start and i not in taken and i < len(pads) and pads[i] is not None:
                    cpu_side = next(s for s in self.sides if s.cpu)
                    cpu_side.cpu, cpu_side.device, cpu_side.controller = False, i, None
                    for side in self.sides:
                        side.ready = False
                    self.message = "HERE COMES A NEW CHALLENGER!"
                    self.session = None
                    self.screen = "select"
                    return []
        events = self._step_match(live)
        if self.match.match.phase == "match_over":
            self.over_ticks += 1
            if self.over_ticks >= RESULTS_AFTER_TICKS:
                self.screen = "results"
                self.cursor = 0
                self.menu_locked, self.menu_lock_ticks = True, MENU_AFTER_MATCH_TICKS
        return events

    def _step_match(self, live: list[Pad]) -> list[Event]:
        """One tick of the match: each person's device, read this tick, into their hand."""
        assert self.session is not None
        for player, (side, hand) in enumerate(zip(self.sides, self._hands, strict=True)):
            if not side.cpu:
                pad = live[side.device] if 0 <= side.device < len(live) else NEUTRAL_PAD
                hand.held = to_buttons(pad, player)
        return self.session.advance()

    def _tick_pause(
        self, live: list[Pad], presses: list[MenuPress], pads: Sequence[Pad | None], anything: bool
    ) -> list[Event]:
        # A pad that comes back, or any other device pressing start, takes the side over.
        for side in self.sides:
            if side.cpu or side.device not in self.unplugged:
                continue
            if side.device < len(pads) and pads[side.device] is not None:
                self.unplugged.discard(side.device)
            else:
                for i, p in enumerate(presses):
                    taken = {s.device for s in self.sides if not s.cpu}
                    if p.start and i not in taken and i < len(pads) and pads[i] is not None:
                        self.unplugged.discard(side.device)
                        side.device = i
                        break
        waiting = any(not s.cpu and s.device in self.unplugged for s in self.sides)
        if not waiting and self.message:
            self.message = ""
        press = first_press(presses)
        if self.confirming:  # (answered once the pad is back; the menu under it holds)
            if not waiting and self.answered(press):
                self.to_title()
            return []
        self.cursor = move_cursor(self.cursor, press, len(PAUSE_ITEMS))
        if waiting:
            return []
        # Start, kick (back) or RESUME carry on with the match.
        if press.start or press.back or (press.confirm and PAUSE_ITEMS[self.cursor] == "RESUME"):
            self.screen = "match"
        elif press.confirm:
            choice = PAUSE_ITEMS[self.cursor]
            if choice == "RESTART ROUND":
                assert self.session is not None
                # Logged by the session, so the replay restarts the round at this tick too.
                self.session.command("restart_round")
                self.screen = "match"
            elif choice == "CONTROLS":
                self._to_controls("pause")
            elif choice == "SOUND":
                self._to_sound("pause")
            elif choice in LEAVING_ITEMS:
                self.ask(choice)
        return []

    def _tick_results(
        self, live: list[Pad], presses: list[MenuPress], pads: Sequence[Pad | None], anything: bool
    ) -> list[Event]:
        press = first_press(presses)
        if self.online is not None:
            online.tick_online_results(self, press)
            return []
        self.cursor = move_cursor(self.cursor, press, len(RESULT_ITEMS))
        # Punch or Enter only: Esc (the keyboard's start), pressed to pause or to get
        # away, must not pick REMATCH.
        if press.confirm:
            choice = RESULT_ITEMS[self.cursor]
            if choice == "REMATCH":
                for side in self.sides:
                    side.ready = True
                self.start_match(self.sides)
            elif choice == "SAVE REPLAY":
                self.save_replay()
            elif choice == "CHARACTER SELECT":
                for side in self.sides:
                    side.ready = False
                self.screen = "select"
            else:
                self.to_title()
        return []

    def _tick_controls(
        self, live: list[Pad], presses: list[MenuPress], pads: Sequence[Pad | None], anything: bool
    ) -> list[Event]:
        press = first_press(presses)
        if press.back or press.confirm or press.start:
            # Back where CONTROLS was chosen, the cursor still on it.
            self.screen = self.previous_screen or "title"
            self.cursor = self.previous_cursor
        return []

    def _tick_sound(
        self, live: list[Pad], presses: list[MenuPress], pads: Sequence[Pad | None], anything: bool
    ) -> list[Event]:
        press = first_press(presses)
        self.cursor = move_cursor(self.cursor, press, len(SOUND_ITEMS))
        on_back = SOUND_ITEMS[self.cursor] == "BACK"
        if not on_back and (press.left or press.right):
            channel = CHANNELS[self.cursor]
            step = VOLUME_STEP if press.right else -VOLUME_STEP
            self.volumes = self.volumes.changed(channel, self.volumes.of(channel) + step)
            self.volumes_changed = True
        if press.back or press.start or (press.confirm and on_back):
            if self.volumes_changed and self.sound_file is not None:
                try:
                    save_volumes(self.sound_file, self.volumes)
                except OSError as exc:
                    self.announce(f"CANNOT SAVE {self.sound_file.name}: {exc.strerror}")
            self.volumes_changed = False
            self.screen = self.previous_screen or "title"
            self.cursor = self.previous_cursor
        return []

    def _to_sound(self, came_from: str) -> None:
        self.previous_screen, self.previous_cursor = came_from, self.cursor
        self.screen = "sound"
        self.cursor = 0

    def _to_controls(self, came_from: str) -> None:
        self.previous_screen, self.previous_cursor = came_from, self.cursor
        self.screen = "controls"

    def start_attract(self) -> None:
        count = len(self.roster)
        self.attract_count += 1
        # Different fighters each loop, from the same fixed sequence every time.
        a = int(rng.draw(rng.seed_state(self.attract_count), 0) * count)
        b = (a + 1 + int(rng.draw(rng.seed_state(self.attract_count), 1) * (count - 1))) % count
        self.start_match(
            [
                Side(cpu=True, device=-1, fighter=a, level=level_index("hard")),
                Side(cpu=True, device=-1, fighter=b, level=level_index("normal")),
            ],
            seed=1000 + self.attract_count,
        )
        self.screen = "attract"

    def _tick_attract(
        self, live: list[Pad], presses: list[MenuPress], pads: Sequence[Pad | None], anything: bool
    ) -> list[Event]:
        if anything:
            self.to_title()
            return []
        events = self._step_match(live)
        assert self.match is not None
        if self.match.match.phase == "match_over":
            self.over_ticks += 1
            if self.over_ticks >= RESULTS_AFTER_TICKS:
                self.start_attract()
        return events

    def save_replay(self) -> None:
        """SAVE REPLAY: the match just played, into the store, named for who won."""
        if self.session is None or self.store is None:
            self.message = "REPLAYS ARE OFF"
            return
        if self.saved_to is not None:
            self.message = f"SAVED AS {self.saved_to.name}"
            return
        view = self.session.view
        names = (view.fighters[0].name, view.fighters[1].name)
        try:
            path = self.store.save(self.session.to_replay(), names, view.winner or "")
        except ReplayError as exc:
            self.message = f"COULD NOT SAVE: {exc}"[:90]
            return
        self.saved_to = path
        self.message = f"SAVED AS {path.name}"

    def _to_replays(self) -> None:
        self.replay_files = self.store.listing() if self.store is not None else []
        self.screen = "replays"
        self.cursor = 0
        self.message = "" if self.replay_files else "NO SAVED REPLAYS YET"

    def _tick_replays(
        self, live: list[Pad], presses: list[MenuPress], pads: Sequence[Pad | None], anything: bool
    ) -> list[Event]:
        """The saved replays, newest first: up/down to choose, punch to watch, kick back."""
        press = first_press(presses)
        if press.back:
            self.to_title()
            return []
        if not self.replay_files:
            return []
        self.cursor = move_cursor(self.cursor, press, len(self.replay_files))
        if press.confirm or press.start:
            path = self.replay_files[self.cursor]
            assert self.store is not None
            try:
                replay = self.store.load(path)
                check_fighters(path, replay, dict(self.roster))
            except ReplayError as exc:
                # One line naming the file and what is wrong; the list stays.
                self.message = str(exc)[-90:]
                return []
            self.start_replay(replay, from_list=True)
        return []

    def start_replay(self, replay: Replay, *, from_list: bool = False) -> None:
        """Watch a recorded match: its own inputs and commands, tick by tick; any input
        ends it."""
        self.session = replay_session(replay, self.roster)
        self.replay_ticks = len(replay.inputs)
        self.replay_from_list = from_list
        self.over_ticks = 0
        self.message = ""
        self.screen = "replay"

    def _tick_replay(
        self, live: list[Pad], presses: list[MenuPress], pads: Sequence[Pad | None], anything: bool
    ) -> list[Event]:
        assert self.session is not None
        session = self.session
        if anything:
            self._end_replay()
            return []
        # Every recorded tick, the match-over ones too: the replay's checksum is the
        # state's after all of them.
        if session.tick < self.replay_ticks:
            return session.advance()
        self.over_ticks += 1
        if self.over_ticks >= RESULTS_AFTER_TICKS:
            self._end_replay()
        return []

    def _end_replay(self) -> None:
        if self.replay_from_list:
            cursor = self.cursor
            self._to_replays()
            self.cursor = min(cursor, max(0, len(self.replay_files) - 1))
            self.session = None
        elif self.screen == "replay" and self.over_ticks >= RESULTS_AFTER_TICKS:
            self.quit = True  # the recording is over: back to the shell that asked for it
        else:
            self.to_title()

    def to_title(self) -> None:
        online.leave_online(self)
        self.screen = "title"
        self.cursor = self.title_cursor  # where it was left: the item last chosen
        self.idle_ticks = 0
        self.session = None
        self.message = ""
