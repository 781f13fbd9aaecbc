"""The ONLINE screens of the flow: host or join, the address typed in, the fighter,
the handshake, the match over the link, its results and the rematch.

    title -> online (HOST | JOIN | BACK) -> [address] -> online_select -> connecting
          -> match (the peer's frames) -> results (REMATCH | SAVE REPLAY |
             CHARACTER SELECT | TITLE) -> connecting ... (a rematch: a new handshake)

Each side picks its fighter on its own machine; the host's seed and rules win. The flow
reaches the network only through `NetHooks` (the window's caller opens real sockets, a
test hands in the fake network), and reads time only through its clock. A match online
is never paused: START opens a menu over it (RESUME / LEAVE MATCH) while it runs on.

The link's state shows on screen: the ping and the rollback ticks of the last second
in a corner, F1 a panel with more; after 750 ms without a packet "CONNECTION
INTERRUPTED" and a countdown; after 5000 ms (or at once when the other side leaves)
the results screen says "OPPONENT DISCONNECTED".
"""

from __future__ import annotations

import logging
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING

from game.app.devices import NEUTRAL_PAD, MenuPress, Pad, to_buttons
from game.app.menus import (
    ALONE_RESULT_ITEMS,
    MENU_AFTER_MATCH_TICKS,
    ONLINE_ITEMS,
    ONLINE_PAUSE_ITEMS,
    RESULT_ITEMS,
    RESULTS_AFTER_TICKS,
    WATCH_RESULT_ITEMS,
    device_of,
    first_press,
    move_cursor,
    next_seed,
)
from game.controllers import HeldController
from game.net import protocol as p
from game.net.handshake import Handshake
from game.net.online import write_desync_dumps
from game.net.peer import DEFAULT_DELAY, DESYNC, DISCONNECTED, RollbackPeer
from game.net.peer import online_peer as make_peer
from game.net.spectate import DONE, GONE, REFUSED, Spectator, SpectatorHub
from game.net.transport import Transport
from game.net.udp import DEFAULT_PORT, NetError
from game.sim.events import Event

if TYPE_CHECKING:
    from game.app.flow import Flow

log = logging.getLogger(__name__)

ADDRESS_CHARS = frozenset("0123456789abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ.:-[]")
MAX_ADDRESS = 64
DEFAULT_ADDRESS = f"127.0.0.1:{DEFAULT_PORT}"
WATCHER = 2  # an OnlineLink's role when it only watches
JOIN_WAIT_MS = 10_000.0  # a guest's handshake gives up after this without an answer
REMATCH_WAIT_MS = 30_000.0  # waiting for the other side to choose REMATCH too


@dataclass
class NetHooks:
    """How the flow reaches the network."""

    host: Callable[[int], Transport]  # a transport listening on this UDP port
    join: Callable[[str], Transport]  # a transport to the host at "HOST:PORT"
    clock: Callable[[], float]  # milliseconds, monotonic
    desync_folder: Path | None = None  # where a desync's dumps go
    close: Callable[[Transport], None] = lambda transport: None
    # A host lets go of a guest that went silent in the handshake (another may come).
    forget: Callable[[Transport], None] = lambda transport: None
    # A host's spectators, served beside the match on the host's transport (None: the
    # transport cannot take them).
    spectators: Callable[[Transport], SpectatorHub | None] = lambda transport: None


@dataclass
class OnlineLink:
    """One online session: the transport, and the handshake or the match on it."""

    role: int  # p.HOST, p.GUEST or WATCHER
    where: str  # "UDP port 7500" or the host's address, as the screens say it
    transport: Transport | None = None
    fighter: int = 0  # the pick, an index into the roster
    device: int = 0  # the device the local player plays on
    delay: int = DEFAULT_DELAY
    shake: Handshake | None = None
    peer: RollbackPeer | None = None
    hand: HeldController = field(default_factory=HeldController)
    waiting_since_ms: float = 0.0
    rematch: bool = False
    panel: bool = False  # F1: the network panel
    failure: str = ""
    dumps: list[Path] = field(default_factory=list)
    hub: SpectatorHub | None = None  # a host's spectators
    previous_token: int = 0  # in a rematch's handshake, the last match's token
    spectator: Spectator | None = None  # watching, not playing
    hint: str = ""  # while connecting: no answer yet (it goes on trying)
    ended_why: str = ""  # a match cut short: why (the results' heading)
    told_gone: bool = False  # the results have said the other side has gone
    offered: tuple[str, ...] = ()  # the results menu's items as last answered


def start_online(flow: Flow, role: int, where: str = "", *, fighter: int = 0) -> None:
    """Straight to picking a fighter to host with (`where`: the port, as text) or to
    join `where` with: the command line's `netplay host` / `netplay join`."""
    leave_online(flow)
    port_or_address = where or (str(DEFAULT_PORT) if role == p.HOST else DEFAULT_ADDRESS)
    link = OnlineLink(role=role, where=port_or_address, fighter=fighter, delay=flow.online_delay)
    flow.message = ""
    if role == p.HOST and flow.net is not None:
        # It listens from now on, so "HOSTING ON UDP PORT" is true while it picks and a
        # guest that comes meanwhile is heard once the pick is made.
        try:
            link.transport = flow.net.host(int(port_or_address))
        except (NetError, ValueError, OSError) as exc:
            flow.screen, flow.cursor = "online", 0
            flow.message = _screen_text(str(exc))
            return
        link.where = f"UDP port {port_or_address}"
        link.hub = flow.net.spectators(link.transport)
    flow.online = link
    flow.screen = "online_select"


def leave_online(flow: Flow) -> None:
    """Tell the other side (if a match or a handshake is on) and close the link."""
    link = flow.online
    if link is None:
        return
    if link.peer is not None and link.peer.status not in (DISCONNECTED, DESYNC):
        link.peer.leave()
    elif link.spectator is not None and link.transport is not None:
        for _ in range(3):
            link.transport.send(p.encode(p.Bye(), link.spectator.token))
    elif link.shake is not None:
        link.shake.leave()  # (a rematch's: under the last match's token too)
    if link.hub is not None:
        link.hub.close()
    if link.transport is not None and flow.net is not None:
        flow.net.close(link.transport)
    flow.online = None


def type_text(flow: Flow, text: str) -> None:
    """Characters typed on the keyboard (the window's char callback)."""
    if flow.screen != "address":
        return
    kept = "".join(c for c in text if c in ADDRESS_CHARS)
    if kept and flow.address_fresh:  # the old address was selected: typing replaces it
        flow.address, flow.address_fresh = "", False
    flow.address = (flow.address + kept)[:MAX_ADDRESS]


def key_named(flow: Flow, name: str) -> None:
    """A key the address field answers to: "backspace", "enter", "escape"."""
    if flow.screen == "address":
        if name == "backspace":
            flow.address = "" if flow.address_fresh else flow.address[:-1]
            flow.address_fresh = False
        elif name == "enter" and flow.address:
            _address_entered(flow)
        elif name == "escape":
            _back_to_online_menu(flow)
    elif name == "f1" and flow.online is not None:
        flow.online.panel = not flow.online.panel


def _back_to_online_menu(flow: Flow) -> None:
    """Esc (or a pad's back) on the address: the ONLINE menu, on the item it came from."""
    flow.screen = "online"
    flow.cursor = ONLINE_ITEMS.index("WATCH" if flow.address_for == "watch" else "JOIN")
    flow.message = ""
    # The Esc that did it is the keyboard's START too: not the menu's to take as a choice.
    flow.menu_locked, flow.menu_lock_ticks = True, 2


def _address_entered(flow: Flow) -> None:
    """ENTER on the address: join it (to pick a fighter first) or watch it. The socket
    is opened and the address looked up now: a bad one is said here, on this screen."""
    flow.address_fresh = False
    if flow.address_for == "watch":
        start_watching(flow, flow.address)
        if flow.online is None:
            flow.screen = "address"  # (with the reason: try another)
    else:
        transport = _open_join(flow, flow.address)
        if transport is None:
            return
        start_online(flow, p.GUEST, flow.address, fighter=flow.online_fighter)
        assert flow.online is not None
        flow.online.transport = transport
    # The ENTER (or the pad's confirm) that did it is not the next screen's.
    flow.menu_locked, flow.menu_lock_ticks = True, 2


def _open_join(flow: Flow, address: str) -> Transport | None:
    """A socket to the host at `address`; None, with the reason on screen, if not."""
    if flow.net is None:
        flow.message = "ONLINE PLAY IS OFF IN THIS RUN"
        return None
    try:
        return flow.net.join(address)
    except (NetError, ValueError, OSError) as exc:
        flow.message = _screen_text(str(exc))
        return None


def start_watching(flow: Flow, address: str) -> None:
    """Watch the match the host at `address` plays (`netplay watch`, or WATCH)."""
    leave_online(flow)
    flow.message = ""
    transport = _open_join(flow, address)
    if transport is None or flow.net is None:
        flow.screen = "online"
        return
    flow.online = link = OnlineLink(role=WATCHER, where=address, transport=transport)
    link.spectator = Spectator(transport, flow.net.clock, flow.roster)
    flow.screen = "connecting"


# -- the screens ------------------------------------------------------------------


def tick_online(flow: Flow, live: list[Pad], presses: list[MenuPress]) -> None:
    press = first_press(presses)
    flow.cursor = move_cursor(flow.cursor, press, len(ONLINE_ITEMS))
    if press.back:
        flow.to_title()
    elif press.confirm or press.start:
        choice = ONLINE_ITEMS[flow.cursor]
        if choice == "HOST":
            start_online(flow, p.HOST, str(flow.host_port), fighter=flow.online_fighter)
        elif choice in ("JOIN", "WATCH"):
            flow.screen, flow.address_for = "address", choice.lower()
            flow.address_fresh = bool(flow.address)
            flow.message = ""
        else:
            flow.to_title()


def tick_address(flow: Flow, live: list[Pad], presses: list[MenuPress]) -> None:
    # Typed on the keyboard (type_text, key_named); a gamepad's confirm or back, too.
    for device, press in enumerate(presses):
        if device < 2:
            continue  # the keyboard's halves: their keys are letters being typed
        if press.confirm and flow.address:
            _address_entered(flow)
        elif press.back:
            _back_to_online_menu(flow)
        if flow.screen != "address":
            return


def tick_online_select(flow: Flow, live: list[Pad], presses: list[MenuPress]) -> None:
    link = flow.online
    assert link is not None
    if link.peer is not None and not link.peer.gone:
        link.peer.frame()  # (CHARACTER SELECT after a match: the other side hears us)
    if link.hub is not None:
        link.hub.serve()
    press = first_press(presses)
    count = len(flow.roster)
    link.fighter = (link.fighter + press.right - press.left) % count
    if press.back:
        role = link.role
        leave_online(flow)
        flow.screen, flow.cursor = "online", ONLINE_ITEMS.index(_item_of(role))
    elif press.confirm or press.start:
        link.device = device_of(presses)
        flow.online_fighter = link.fighter
        _connect(flow)


def _item_of(role: int) -> str:
    return "HOST" if role == p.HOST else "JOIN" if role == p.GUEST else "WATCH"


def _connect(flow: Flow) -> None:
    """Open the link (if not open yet) and start a handshake on it."""
    link = flow.online
    assert link is not None
    if flow.net is None:
        flow.message = "ONLINE PLAY IS OFF IN THIS RUN"
        return
    if link.transport is None:
        try:
            if link.role == p.HOST:
                link.transport = flow.net.host(int(link.where))
                link.where = f"UDP port {link.where}"
                link.hub = flow.net.spectators(link.transport)
            else:
                link.transport = flow.net.join(link.where)
        except (NetError, ValueError, OSError) as exc:
            flow.message = _screen_text(str(exc))
            return
    ids = flow.fighter_ids
    transport, net = link.transport, flow.net
    forget = None
    if link.role == p.HOST and not link.rematch:
        forget = lambda: net.forget(transport)  # noqa: E731
        # What came while it picked (it listens from HOST on) may be a guest that has
        # given up since: start clean (a live guest sends its Sync again in 200 ms).
        transport.receive()
        forget()
    if link.peer is not None:
        link.previous_token = link.peer.token
    link.shake = Handshake(
        transport,
        flow.net.clock,
        flow.roster,
        role=link.role,
        fighter=ids[link.fighter],
        label="human",
        delay=link.delay,
        seed=flow.match_seed,
        config=flow.online_rules,
        previous_token=link.previous_token,
        forget_peer=forget,
    )
    flow.match_seed = next_seed(flow.match_seed)
    if link.hub is not None:
        link.hub.between_matches()  # new spectators wait for the next match's setup
    link.peer = None
    link.failure = ""
    link.waiting_since_ms = flow.net.clock()
    flow.message = ""
    flow.screen = "connecting"


def tick_connecting(flow: Flow, live: list[Pad], presses: list[MenuPress]) -> None:
    link = flow.online
    assert link is not None and flow.net is not None
    press = first_press(presses)
    if press.back:
        leave_online(flow)
        flow.screen, flow.cursor = "online", ONLINE_ITEMS.index(_item_of(link.role))
        flow.message = ""
        return
    if link.failure:
        return  # the reason stays on screen until KICK
    if link.spectator is not None:
        spectator = link.spectator
        spectator.frame()
        if spectator.failure:
            link.failure = _screen_text(f"{link.where}: {spectator.failure}", wrapped=True)
        elif spectator.session is not None:
            flow.session = spectator.session
            flow.sides, flow.over_ticks, flow.saved_to = [], 0, None
            flow.screen = "watching"
        return
    assert link.shake is not None
    shake = link.shake
    shake.poll()
    if link.hub is not None:
        link.hub.serve()  # spectators of the last match still catching up
    waited = flow.net.clock() - link.waiting_since_ms
    if shake.failure is not None:
        link.failure = _screen_text(shake.failure, wrapped=True)
    elif link.rematch and not shake.done and waited > REMATCH_WAIT_MS:
        link.failure = "THE OTHER SIDE DID NOT COME BACK FOR A REMATCH"
    elif shake.done:
        _start_online_match(flow)
    elif link.role == p.HOST:
        # Still waiting; a guest that came may have been turned away (the line says why).
        turned = shake.turned_away
        link.hint = _screen_text(f"turned away {turned}", wrapped=True) if turned else ""
    elif not link.rematch and link.role == p.GUEST:
        # No answer yet: it goes on trying (the host may still be picking its fighter),
        # and after 10 s says what to check; KICK gives up.
        quiet = shake.theirs is None and waited > JOIN_WAIT_MS
        link.hint = (
            _screen_text(
                f"no answer yet after {waited / 1000:.0f} s: the host may still be picking, "
                "or not hosting (is its UDP port open?). still trying",
                wrapped=True,
            )
            if quiet
            else ""
        )
    return


def _start_online_match(flow: Flow) -> None:
    link = flow.online
    assert link is not None and link.shake is not None and flow.net is not None
    assert link.transport is not None
    setup = link.shake.setup()
    link.hand = HeldController()
    link.peer = make_peer(setup, flow.roster, link.hand, link.transport, flow.net.clock)
    flow.session = link.peer.session
    if link.hub is not None:
        link.hub.start(link.peer.session, setup)
    flow.sides = []
    flow.over_ticks = 0
    flow.saved_to = None
    flow.message = ""
    flow.screen = "match"


def _step_online(flow: Flow, live: list[Pad]) -> None:
    """One frame of the online match: the local device into the hand, the peer's
    frame (it runs the tick, or waits for the other side)."""
    link = flow.online
    assert link is not None and link.peer is not None
    peer = link.peer
    pad = live[link.device] if 0 <= link.device < len(live) else NEUTRAL_PAD
    link.hand.held = to_buttons(pad, peer.local) if flow.screen == "match" else 0
    peer.frame()
    if link.hub is not None:
        link.hub.serve()
    if peer.status == DESYNC and not link.dumps and peer.desync is not None:
        _online_over(flow, _desync_said(flow, peer))
    elif peer.status == DISCONNECTED and flow.screen in ("match", "online_pause"):
        _online_over(flow, "OPPONENT LEFT" if peer.peer_left else "OPPONENT DISCONNECTED")


def _desync_said(flow: Flow, peer: RollbackPeer) -> str:
    """A desync: its dumps written (once) to the data folder, and the line saying so."""
    link = flow.online
    assert link is not None and peer.desync is not None
    if not link.dumps and flow.net is not None and flow.net.desync_folder is not None:
        try:
            link.dumps = write_desync_dumps(peer, flow.net.desync_folder, flow.roster)
        except OSError as exc:
            log.warning("cannot write the desync dump: %s", exc)
    where = f": DUMP IN {link.dumps[0]}" if link.dumps else ""
    return f"DESYNC AT TICK {peer.desync.tick}{where}"


def _online_over(flow: Flow, message: str) -> None:
    """The match was cut short: the results say why; spectators are told it is over."""
    if flow.online is not None:
        flow.online.ended_why, flow.online.told_gone = message, True
        if flow.online.hub is not None:
            flow.online.hub.close()
    flow.screen = "results"
    flow.cursor = len(result_items(flow)) - 1  # on TITLE: a rematch is not possible
    if flow.online is not None:
        flow.online.offered = result_items(flow)
    flow.message = message
    flow.menu_locked, flow.menu_lock_ticks = True, MENU_AFTER_MATCH_TICKS


def tick_online_match(flow: Flow, live: list[Pad], presses: list[MenuPress]) -> list[Event]:
    link = flow.online
    assert link is not None and link.peer is not None and flow.session is not None
    if 0 <= link.device < len(presses) and presses[link.device].start:
        flow.screen, flow.cursor = "online_pause", 0
    _step_online(flow, live)
    if flow.screen == "match" and link.peer.status == "done":
        flow.over_ticks += 1
        if flow.over_ticks >= RESULTS_AFTER_TICKS:
            flow.screen = "results"
            flow.cursor = 0
            link.offered = result_items(flow)
            flow.menu_locked, flow.menu_lock_ticks = True, MENU_AFTER_MATCH_TICKS
            if not flow.session.over:  # a host's tick limit (a scripted run) ended it
                flow.message = f"THE HOST ENDED THE MATCH AT TICK {flow.session.tick}"
    return []


def tick_online_pause(flow: Flow, live: list[Pad], presses: list[MenuPress]) -> None:
    """START online: a menu over the match, which runs on (the other side plays)."""
    press = first_press(presses)
    if flow.confirming:  # LEAVE MATCH: "are you sure" (the match runs on meanwhile)
        if flow.answered(press):
            leave_online(flow)
            flow.to_title()
            return
    else:
        flow.cursor = move_cursor(flow.cursor, press, len(ONLINE_PAUSE_ITEMS))
        if press.start or press.back or (press.confirm and flow.cursor == 0):
            flow.screen = "match"
        elif press.confirm:
            flow.ask(ONLINE_PAUSE_ITEMS[flow.cursor])
    _step_online(flow, live)
    return


def tick_online_results(flow: Flow, press: MenuPress) -> None:
    link = flow.online
    assert link is not None
    if link.spectator is not None:
        _spectator_results(flow, press)
        return
    if link.hub is not None:
        link.hub.serve()  # spectators still catching up get the end too
    if link.peer is not None and not link.peer.gone:
        link.peer.frame()  # acks for the other side; hears it leave
    if link.peer is not None and link.peer.rematch_asked and not flow.message:
        flow.message = "THE OTHER SIDE WANTS A REMATCH"
    if link.peer is not None and link.peer.gone and not link.told_gone:
        # (Heard here, in the last frames of the match, or by a poll between frames.)
        link.told_gone = True
        if link.peer.status == DESYNC:  # the other side's last checksum, come late
            flow.message = _desync_said(flow, link.peer)
        elif not flow.message or flow.message == "THE OTHER SIDE WANTS A REMATCH":
            flow.message = "OPPONENT LEFT" if link.peer.peer_left else "OPPONENT DISCONNECTED"
    items = result_items(flow)
    if link.offered and link.offered != items:
        # The other side has gone (REMATCH and CHARACTER SELECT went): the cursor stays
        # on its item, or goes to TITLE.
        was = link.offered[min(flow.cursor, len(link.offered) - 1)]
        flow.cursor = items.index(was) if was in items else len(items) - 1
    link.offered = items
    flow.cursor = move_cursor(flow.cursor, press, len(items))
    if not press.confirm:  # (not start: Esc must not pick REMATCH)
        return
    choice = items[flow.cursor]
    if choice == "REMATCH":
        link.rematch = True
        _connect(flow)
    elif choice == "SAVE REPLAY":
        if link.peer is None or link.peer.status != "done":
            flow.message = "NO REPLAY: THE MATCH DID NOT FINISH"
        else:
            flow.save_replay()
    elif choice == "CHARACTER SELECT":
        link.rematch = True
        flow.screen, flow.message = "online_select", ""
    else:
        leave_online(flow)
        flow.to_title()


def tick_watching(flow: Flow, live: list[Pad], presses: list[MenuPress]) -> None:
    """Watching: the match runs as its confirmed inputs come; KICK or START leaves."""
    link = flow.online
    assert link is not None and link.spectator is not None
    press = first_press(presses)
    if press.back or press.start:
        flow.to_title()
        return
    spectator = link.spectator
    spectator.frame()
    if spectator.status in (GONE, REFUSED):
        _online_over(flow, _screen_text(spectator.failure))
    elif spectator.status == DONE:
        flow.over_ticks += 1
        if flow.over_ticks >= RESULTS_AFTER_TICKS:
            flow.screen, flow.cursor = "results", len(WATCH_RESULT_ITEMS) - 1
            flow.menu_locked, flow.menu_lock_ticks = True, MENU_AFTER_MATCH_TICKS


def _spectator_results(flow: Flow, press: MenuPress) -> None:
    flow.cursor = move_cursor(flow.cursor, press, len(WATCH_RESULT_ITEMS))
    if not press.confirm:
        return
    choice = WATCH_RESULT_ITEMS[flow.cursor]
    link = flow.online
    assert link is not None and link.spectator is not None
    if choice == "SAVE REPLAY" and link.spectator.status == DONE:
        flow.save_replay()
    elif choice == "SAVE REPLAY":
        flow.message = "NO REPLAY: THE MATCH DID NOT FINISH"
    else:
        flow.to_title()


def result_items(flow: Flow) -> tuple[str, ...]:
    """The results menu: a spectator's has no REMATCH or CHARACTER SELECT, nor has a
    player's once the other side has gone (left, disconnected, out of sync)."""
    link = flow.online
    if link is None:
        return RESULT_ITEMS
    if link.spectator is not None:
        return WATCH_RESULT_ITEMS
    if link.peer is None or link.peer.gone:
        return ALONE_RESULT_ITEMS
    return RESULT_ITEMS


# The flow's screens this module runs: flow.tick(pads) hands them the live pads and
# the menu presses of the tick.
ONLINE_SCREENS: dict[str, Callable[[Flow, list[Pad], list[MenuPress]], None]] = {
    "online": tick_online,
    "address": tick_address,
    "online_select": tick_online_select,
    "connecting": tick_connecting,
    "online_pause": tick_online_pause,
    "watching": tick_watching,
}


def _screen_text(text: str, *, wrapped: bool = False) -> str:
    """An error line as the menus show it: capitals, one line not past the screen (or,
    `wrapped`, whole: a screen that wraps it over lines)."""
    line = " ".join(text.split()).upper()
    return line if wrapped or len(line) <= 96 else line[:93] + "..."
