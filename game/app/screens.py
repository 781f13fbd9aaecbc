"""Drawing the screens around the fight: title, character select, pause, results, controls,
the attract overlay. Each screen is the 3D scene (the match's view, or a preview of the
fighters) with the menu text laid over it through the same glyph atlas as the HUD. The
match is read from its `MatchView` only; the flow gives the menus' own state.
"""

from __future__ import annotations

import math

from game.app.controls import ACTIONS, Bindings
from game.app.flow import (
    LEVEL_NAMES,
    REPLAYS_SHOWN,
    SOUND_ITEMS,
    UNJOINED,
    Flow,
)
from game.app.menus import (
    CONFIRM_ITEMS,
    CONFIRM_QUESTIONS,
    ONLINE_ITEMS,
    ONLINE_PAUSE_ITEMS,
    PAUSE_ITEMS,
    TITLE_ITEMS,
)
from game.app.online import REMATCH_WAIT_MS, result_items
from game.app.replays import title_of
from game.looks import look_of
from game.net.peer import DISCONNECTED_MS
from game.net.udp import local_address
from game.render.hud import GOLD, RED, WHITE
from game.render.overlay import Color, OverlayBatch, OverlayRenderer
from game.render.presentation import CameraRig, Presentation, camera_target
from game.render.renderer import DEFAULT_OPTIONS, DrawOptions, Renderer
from game.sim.fighters import FighterDef
from game.sim.state import DRAW, new_game
from game.sim.view import REASON_TEXT, MatchView, extract

ASPECT = 16 / 9
# Screens drawn over a match (the rest show the two fighters standing in the ring).
SCENE_SCREENS = ("match", "attract", "replay", "pause", "results", "online_pause", "watching")
WORLD_ONLY = DrawOptions(overlay=False)
DIM: Color = (0.0, 0.0, 0.0, 0.55)
GREY: Color = (0.75, 0.78, 0.85, 1.0)
SELECTED: Color = (0.2, 0.35, 0.75, 0.9)  # behind selected text (the address to replace)
TITLE_PULL = 1.6
# The select screen's fighter description (sizes at 720 lines, the first that fits in two
# lines: 28 is 21 pixels at 960x540) and its CPU level / Kids mode line, on a dark panel.
SELECT_TEXT_PX = (28.0, 25.0, 22.0)
SELECT_SETTING_PX = 26.0
SELECT_PANEL: Color = (0.04, 0.03, 0.08, 0.72)
SELECT_PANEL_TOP_PX = 556
TITLE_RAISE_M = 0.55


def letterbox(width: int, height: int) -> tuple[int, int, int, int] | None:
    """The largest 16:9 viewport centred in the framebuffer; None when minimised (0x0)."""
    if width <= 0 or height <= 0:
        return None
    w = min(width, round(height * ASPECT))
    h = min(height, round(w / ASPECT))
    if w <= 0 or h <= 0:
        return None
    return (width - w) // 2, (height - h) // 2, w, h


def draw_screen(
    renderer: Renderer,
    menus: OverlayRenderer,
    bindings: Bindings,
    flow: Flow,
    box: tuple[int, int, int, int],
    frames: int,
    *,
    view: MatchView | None = None,
    previous: MatchView | None = None,
    presentation: Presentation | None = None,
    alpha: float = 1.0,
) -> None:
    """One frame of whatever screen the flow is on, into the bound framebuffer's `box`.

    `view` is the match's view after its last tick (None without a match), `previous` the
    one before; a live match is drawn `alpha` of the way between them.
    """
    x, y, w, h = box
    if flow.screen in SCENE_SCREENS and view is not None:
        # (An online match runs on under its menu: it is drawn live, its HUD kept.)
        live = flow.screen in ("match", "attract", "replay", "watching", "online_pause")
        # Behind a menu the fight is a dimmed backdrop: no HUD banners under the menu's text.
        options = DEFAULT_OPTIONS if live else WORLD_ONLY
        renderer.draw(
            view,
            (w, h),
            presentation,
            options,
            alpha=alpha if live else 1.0,
            origin=(x, y),
            previous=previous if live else None,
        )
    else:
        backdrop = preview(flow, frames)
        # On the title the camera stands further back and aims higher, so the fighters
        # stand below the name and the menu rather than behind them.
        camera = Presentation(camera=title_camera(backdrop)) if flow.screen == "title" else None
        renderer.draw(backdrop, (w, h), camera, WORLD_ONLY, origin=(x, y))
    blink = (frames // 30) % 2 == 0
    if flow.screen != "match" or flow.notice or flow.online is not None:
        menus.draw(
            menu_key(flow, bindings, blink, view),
            lambda batch: draw_menu(batch, flow, bindings, w, h, blink, view),
            w,
            h,
        )


def title_camera(view: MatchView) -> CameraRig:
    """The match camera for `view`, TITLE_PULL times as far out, aimed TITLE_RAISE_M up."""
    rig = camera_target(view)
    (ex, ey, ez), (tx, ty, tz) = rig.eye, rig.target
    return CameraRig(
        (tx + (ex - tx) * TITLE_PULL, ty + (ey - ty) * TITLE_PULL, tz + (ez - tz) * TITLE_PULL),
        (tx, ty + TITLE_RAISE_M, tz),
    )


def preview(flow: Flow, turn_ticks: int) -> MatchView:
    """Two fighters standing in the ring, turning slowly: the title and select backdrop."""
    ids = flow.fighter_ids
    if flow.online is not None:  # the pick, and its mirror in second colours
        pair = (ids[flow.online.fighter], ids[flow.online.fighter])
    elif flow.sides:
        pair = (ids[flow.sides[0].fighter], ids[flow.sides[1].fighter])
    else:
        pair = (ids[0], ids[1 % len(ids)])
    view = extract(new_game(flow.roster, pair))
    # They idle (their idle pose plays on its loop) and, on the select screen, turn; only
    # the pose's frame and the facing change (the debug volumes, never drawn here, stay
    # as extracted).
    shown = []
    for i, fighter in enumerate(view.fighters):
        loop = flow.roster[fighter.fighter_id].poses[fighter.pose].loop_frames or 1
        fighter = fighter._replace(frame=1 + turn_ticks % loop)
        if flow.screen in ("select", "online_select"):
            angle = turn_ticks * 0.02 + (math.pi if i else 0.0)
            fighter = fighter._replace(facing=(math.cos(angle), math.sin(angle)))
        shown.append(fighter)
    return view._replace(fighters=(shown[0], shown[1]))


def menu_key(
    flow: Flow, bindings: Bindings, blink: bool, view: MatchView | None = None
) -> tuple[object, ...]:
    """Everything `draw_menu` reads: equal keys, identical menus."""
    sides = tuple((s.cpu, s.fighter, s.level, s.ready, s.device) for s in flow.sides)
    results = None
    if flow.screen == "results" and view is not None:
        results = (view.winner, view.results, view.name_of("p1"), view.name_of("p2"))
    return (
        flow.screen,
        flow.cursor,
        sides,
        flow.message,
        flow.notice,
        blink,
        id(bindings),
        results,
        tuple(flow.replay_files) if flow.screen == "replays" else (),
        flow.volumes if flow.screen == "sound" else None,
        online_key(flow) if flow.online is not None or flow.screen == "address" else None,
        (flow.confirming, flow.confirm_answer),
    )


def online_key(flow: Flow) -> tuple[object, ...]:
    """What the online screens and the network HUD show, as `menu_key` compares it."""
    link = flow.online
    if link is None:
        return (flow.address, flow.address_for, flow.address_fresh)
    peer = link.peer
    figures: tuple[object, ...] = ()
    if peer is not None:
        stats = peer.stats
        now = peer.clock()
        figures = (
            round(stats.ping_ms),
            stats.recent_rollback_ticks(now),
            peer.interrupted and math.ceil((DISCONNECTED_MS - peer.silent_ms()) / 1000),
            link.panel
            and (
                round(stats.jitter_ms),
                round(stats.loss * 100),
                round(peer.frame_advantage, 1),
                stats.rollbacks_in_last_second(now),
                stats.longest_rollback,
                stats.waits,
                stats.dropped + stats.refused,
            ),
        )
    waited: tuple[int, ...] = ()
    if flow.screen == "connecting" and flow.net is not None:
        waited = (int((flow.net.clock() - link.waiting_since_ms) // 1000),)
    return (
        flow.address,
        link.fighter,
        link.failure,
        link.where,
        link.rematch,
        link.hint,
        link.ended_why,
        waited,
        figures,
    )


def draw_menu(
    batch: OverlayBatch,
    flow: Flow,
    bindings: Bindings,
    width: int,
    height: int,
    blink: bool,
    view: MatchView | None = None,
) -> None:
    u = height / 720.0
    screen = flow.screen
    if flow.notice:  # (SOUND OFF, GAMEPAD 2 CONNECTED) at the bottom, over any scene
        _backed(batch, flow.notice, width / 2, 690 * u, 22 * u, WHITE, u)
    if screen == "title":
        batch.text(
            "CHIBI SHOCK",
            width / 2,
            90 * u,
            120 * u,
            GOLD,
            align="center",
            shadow=(0.3, 0.05, 0.0, 0.9),
        )
        batch.text("every blow is felt", width / 2, 220 * u, 34 * u, WHITE, align="center")
        _items(batch, TITLE_ITEMS, flow.cursor, width / 2, 282 * u, u, spacing=46.0)
        batch.text(
            title_hint(bindings),
            width / 2,
            660 * u,
            24 * u,
            GREY,
            align="center",
        )
    elif screen == "select":
        _select(batch, flow, width, height, u)
    elif screen == "online":
        _online_menu(batch, flow, width, u)
    elif screen == "address":
        _address(batch, flow, width, u, blink)
    elif screen == "online_select":
        _online_select(batch, flow, width, u)
    elif screen == "connecting":
        _connecting(batch, flow, width, u, blink)
    elif screen == "online_pause":
        batch.box(0, 96 * u, width, height - 96 * u, DIM)  # the health bars stay clear
        batch.text("MENU", width / 2, 150 * u, 96 * u, GOLD, align="center")
        _items(batch, ONLINE_PAUSE_ITEMS, flow.cursor, width / 2, 300 * u, u)
        batch.text(
            "the match goes on: the other side is still playing",
            width / 2,
            460 * u,
            28 * u,
            GREY,
            align="center",
        )
    elif screen in ("pause", "results", "controls", "sound"):
        batch.box(0, 0, width, height, DIM)
        if screen == "pause":
            batch.text("PAUSE", width / 2, 150 * u, 96 * u, GOLD, align="center")
            if flow.message:
                batch.text(
                    flow.message, width / 2, 270 * u, 36 * u, (1.0, 0.4, 0.3, 1.0), align="center"
                )
                batch.text(
                    "reconnect it, or press START on another controller",
                    width / 2,
                    320 * u,
                    28 * u,
                    WHITE,
                    align="center",
                )
            else:
                _items(batch, PAUSE_ITEMS, flow.cursor, width / 2, 300 * u, u)
        elif screen == "results":
            over = view is not None and view.winner is not None
            why = flow.online.ended_why if flow.online is not None and not over else ""
            rounds = _results(batch, view, width, u, title=why or None)
            items = result_items(flow)
            _items(batch, items, flow.cursor, width / 2, (270 + 40 * rounds) * u, u)
            if flow.message and flow.message != why:  # a replay saved, the other side...
                batch.text(flow.message, width / 2, 655 * u, 24 * u, GREY, align="center")
        elif screen == "sound":
            _sound(batch, flow, width, u)
        else:
            _controls(batch, bindings, width, u)
    elif screen == "replays":
        _replays(batch, flow, width, u)
    elif screen in ("replay", "watching"):
        # Small, under the timer: clear of the banners and the fighters' heads.
        label = "REPLAY" if screen == "replay" else "WATCHING"
        batch.text(label, width * 0.5, 100 * u, 36 * u, GOLD, align="center")
        if screen == "watching":
            batch.text("KICK: leave", width - 16 * u, 690 * u, 20 * u, GREY, align="right")
    elif screen == "attract":
        # Small, under the timer, and PRESS START at the very bottom: neither covers the
        # round banner (in the band below the fighters' feet) nor a head.
        batch.text("DEMO", width / 2, 100 * u, 36 * u, GOLD, align="center")
        if blink:
            batch.text("PRESS START", width / 2, 676 * u, 30 * u, WHITE, align="center")
    if screen in ("match", "online_pause") and flow.online is not None:
        _net_hud(batch, flow, width, u)
    if flow.confirming:
        _confirm(batch, flow, width, u)


def _confirm(batch: OverlayBatch, flow: Flow, width: int, u: float) -> None:
    """ "Are you sure": a small panel over the menu, YES / NO (NO chosen at first)."""
    question = CONFIRM_QUESTIONS.get(flow.confirming, "ARE YOU SURE?")
    panel_w = max(460 * u, batch.atlas.measure(question, 44 * u) + 80 * u)
    left = (width - panel_w) / 2
    batch.box(left - 3 * u, 297 * u, panel_w + 6 * u, 156 * u, GOLD)  # its frame
    batch.box(left, 300 * u, panel_w, 150 * u, (0.05, 0.04, 0.1, 1.0))
    batch.text(question, width / 2, 318 * u, 44 * u, WHITE, align="center")
    for i, item in enumerate(CONFIRM_ITEMS):
        chosen = i == flow.confirm_answer
        batch.text(
            f"> {item} <" if chosen else item,
            width / 2 + (i - 0.5) * 200 * u,
            384 * u,
            44 * u,
            GOLD if chosen else GREY,
            align="center",
        )


def _online_menu(batch: OverlayBatch, flow: Flow, width: int, u: float) -> None:
    batch.box(0, 0, width, 720 * u, DIM)
    batch.text("ONLINE", width / 2, 70 * u, 96 * u, GOLD, align="center")
    _items(batch, ONLINE_ITEMS, flow.cursor, width / 2, 220 * u, u)
    lines = (
        f"HOST: wait for a friend on UDP port {flow.host_port}",
        "(over the internet, forward that port to this machine on your router)",
        "JOIN: type the host's address and port   WATCH: the same, to watch its match",
    )
    for row, line in enumerate(lines):
        batch.text(line, width / 2, (500 + 36 * row) * u, 26 * u, GREY, align="center")
    if flow.message:
        batch.text(flow.message, width / 2, 630 * u, 26 * u, RED, align="center")


def _address(batch: OverlayBatch, flow: Flow, width: int, u: float, blink: bool) -> None:
    batch.box(0, 0, width, 720 * u, DIM)
    batch.text(flow.address_for.upper(), width / 2, 70 * u, 96 * u, GOLD, align="center")
    batch.text("THE HOST'S ADDRESS", width / 2, 250 * u, 32 * u, GREY, align="center")
    batch.box(width * 0.2, 300 * u, width * 0.6, 70 * u, (0.0, 0.0, 0.0, 0.7))
    if flow.address_fresh:  # the last address, selected: typing replaces it
        w = batch.atlas.measure(flow.address, 44 * u)
        batch.box((width - w) / 2 - 6 * u, 308 * u, w + 12 * u, 54 * u, SELECTED)
        batch.text(flow.address, width / 2, 312 * u, 44 * u, WHITE, align="center")
    else:
        shown = flow.address + ("_" if blink else " ")
        batch.text(shown, width / 2, 312 * u, 44 * u, WHITE, align="center")
    if flow.message:
        _backed(batch, flow.message, width / 2, 390 * u, 26 * u, RED, u)
    batch.text(
        f"type it (like 192.168.1.20:7500)   ENTER: {flow.address_for}   BACKSPACE: rub out"
        "   ESC: back",
        width / 2,
        450 * u,
        26 * u,
        GREY,
        align="center",
    )


def _backed(
    batch: OverlayBatch, text: str, x: float, y: float, size: float, color: Color, u: float
) -> None:
    """A line centred at x on a dark band, readable over a scene (an error over heads)."""
    w = batch.atlas.measure(text, size)
    batch.box(x - w / 2 - 10 * u, y - 4 * u, w + 20 * u, size * 1.35, (0.0, 0.0, 0.0, 0.65))
    batch.text(text, x, y, size, color, align="center")


def _online_select(batch: OverlayBatch, flow: Flow, width: int, u: float) -> None:
    link = flow.online
    assert link is not None
    fighter = flow.roster[flow.fighter_ids[link.fighter]]
    batch.text("CHOOSE YOUR FIGHTER", width / 2, 40 * u, 56 * u, GOLD, align="center")
    doing = (
        f"HOSTING ON UDP PORT {link.where.split()[-1]}"
        if link.role == 0
        else (f"JOINING {link.where}")
    )
    if link.role == 0:
        doing += f": tell the other side your address ({local_address()})"
    batch.text(doing, width / 2, 110 * u, 30 * u, GREY, align="center")
    batch.text(f"< {fighter.name.upper()} >", width / 2, 494 * u, 52 * u, WHITE, align="center")
    bottom = _about(batch, fighter, "", width / 2, width * 0.6, u)
    batch.text(
        "LEFT / RIGHT: choose   PUNCH: ready   KICK: back", width / 2, bottom + 14 * u, 24 * u,
        GREY, align="center",
    )  # fmt: skip
    if flow.message:
        _backed(batch, flow.message, width / 2, 160 * u, 28 * u, RED, u)


def _connecting(batch: OverlayBatch, flow: Flow, width: int, u: float, blink: bool) -> None:
    link = flow.online
    assert link is not None
    batch.box(0, 0, width, 720 * u, DIM)
    if link.failure:
        batch.text("NO MATCH", width / 2, 150 * u, 80 * u, GOLD, align="center")
        for row, line in enumerate(_wrap(batch, link.failure, 30 * u, width * 0.85)):
            batch.text(line, width / 2, (300 + 40 * row) * u, 30 * u, RED, align="center")
        batch.text("KICK: back", width / 2, 620 * u, 28 * u, GREY, align="center")
        return
    if link.rematch:
        heading = "WAITING FOR THE OTHER SIDE"
        if flow.net is not None:
            left = (REMATCH_WAIT_MS - (flow.net.clock() - link.waiting_since_ms)) / 1000
            where = f"to choose REMATCH too ({max(0, math.ceil(left))} s)"
    elif link.role == 0:
        heading = "WAITING FOR AN OPPONENT"
    elif link.spectator is not None:
        heading = "ASKING TO WATCH"
    else:
        heading = "CONNECTING"
    batch.text(
        heading + (" ..." if blink else ""), width / 2, 200 * u, 56 * u, GOLD, align="center"
    )
    if not link.rematch or flow.net is None:
        where = (
            f"on {link.where}: tell them your address ({local_address()})"
            if link.role == 0
            else f"to {link.where}"
        )
    batch.text(where, width / 2, 300 * u, 30 * u, WHITE, align="center")
    if link.hint:
        for row, line in enumerate(_wrap(batch, link.hint, 26 * u, width * 0.85)):
            _backed(batch, line, width / 2, (380 + 38 * row) * u, 26 * u, RED, u)
    batch.text("KICK: cancel", width / 2, 620 * u, 28 * u, GREY, align="center")


def _net_hud(batch: OverlayBatch, flow: Flow, width: int, u: float) -> None:
    """Online: the ping and the rollback ticks of the last second, small, bottom right;
    F1 a panel with the rest; CONNECTION INTERRUPTED and its countdown."""
    link = flow.online
    if link is None or link.peer is None:
        return
    peer = link.peer
    stats = peer.stats
    now = peer.clock()
    # Ticks re-simulated in the last second: frames a second.
    line = f"PING {stats.ping_ms:.0f} ms   ROLLBACK {stats.recent_rollback_ticks(now)} f/s"
    w = batch.atlas.measure(line, 20 * u)
    batch.box(width - w - 24 * u, 686 * u, w + 16 * u, 28 * u, (0.0, 0.0, 0.0, 0.45))
    batch.text(line, width - 16 * u, 690 * u, 20 * u, GREY, align="right")
    if link.panel:
        rows = (
            f"PING       {stats.ping_ms:.0f} ms",
            f"JITTER     {stats.jitter_ms:.0f} ms",
            f"LOSS       {stats.loss * 100:.0f} %",
            f"AHEAD      {round(peer.frame_advantage, 1) + 0.0:+.1f} frames",  # (no -0.0)
            f"ROLLBACKS  {stats.rollbacks_in_last_second(now)} /s",
            f"LONGEST    {stats.longest_rollback} ticks",
            f"WAITED     {stats.waits} frames",
            f"DELAY      {peer.delay} ticks",
            f"DROPPED    {stats.dropped + stats.refused} packets",
        )
        batch.box(12 * u, 440 * u, 380 * u, (22 + 28 * len(rows)) * u, (0.0, 0.0, 0.0, 0.6))
        for row, text in enumerate(rows):
            batch.text(text, 24 * u, (452 + 28 * row) * u, 22 * u, WHITE)
    if peer.interrupted:
        left = max(0, math.ceil((DISCONNECTED_MS - peer.silent_ms()) / 1000))
        batch.box(0, 300 * u, width, 110 * u, (0.0, 0.0, 0.0, 0.6))
        batch.text("CONNECTION INTERRUPTED", width / 2, 312 * u, 52 * u, RED, align="center")
        batch.text(f"{left}", width / 2, 370 * u, 32 * u, WHITE, align="center")


def title_hint(bindings: Bindings) -> str:
    """The title screen's line on how to use the menus, naming the keys actually bound
    (each player's first key for the action)."""

    def keys(*actions: str) -> str:
        return " / ".join(
            " ".join(bindings.key_names[p].get(a, ("-",))[0] for a in actions) for p in (0, 1)
        )

    return f"{keys('punch')} / ENTER: choose   {keys('kick')}: back   {keys('up', 'down')}: move"


def _results(
    batch: OverlayBatch, view: MatchView | None, width: int, u: float, title: str | None = None
) -> int:
    """Who won the match and each round, and how (or `title`: why it ended before its
    end); returns the number of round lines."""
    heading, lines = "DRAW GAME", []
    if view is not None:
        # (In a mirror match, with the side: P2 KIKO WINS.)
        if view.winner not in (None, DRAW):
            heading = f"{view.name_of(view.winner)} WINS"
        lines = [
            f"ROUND {r.round}: {view.name_of(r.winner)}  ({REASON_TEXT.get(r.reason, r.reason)})"
            for r in view.results
        ]
    if title is not None:  # a short reason large; a long one (a desync's dump) wrapped
        size = 56 * u if batch.atlas.measure(title, 56 * u) <= width * 0.9 else 28 * u
        for row, line in enumerate(_wrap(batch, title, size, width * 0.9)[:3]):
            batch.text(line, width / 2, 130 * u + row * size * 1.2, size, RED, align="center")
    else:
        batch.text(heading, width / 2, 110 * u, 96 * u, GOLD, align="center")
    for i, line in enumerate(lines):
        batch.text(line, width / 2, (235 + 40 * i) * u, 30 * u, WHITE, align="center")
    return len(lines)


def _replays(batch: OverlayBatch, flow: Flow, width: int, u: float) -> None:
    """The saved replays, newest first, a window of them around the cursor."""
    batch.box(0, 0, width, 720 * u, DIM)
    batch.text("REPLAYS", width / 2, 60 * u, 72 * u, GOLD, align="center")
    files = flow.replay_files
    first = max(0, min(flow.cursor - REPLAYS_SHOWN // 2, len(files) - REPLAYS_SHOWN))
    for row, path in enumerate(files[first : first + REPLAYS_SHOWN]):
        selected = first + row == flow.cursor
        text = title_of(path)
        batch.text(
            f"> {text} <" if selected else text,
            width / 2,
            (170 + row * 52) * u,
            30 * u,
            GOLD if selected else WHITE,
            align="center",
        )
    if len(files) > REPLAYS_SHOWN:
        batch.text(
            f"{flow.cursor + 1} / {len(files)}", width / 2, 595 * u, 24 * u, GREY, align="center"
        )
    if flow.message:
        batch.text(flow.message, width / 2, 625 * u, 24 * u, (1.0, 0.4, 0.3, 1.0), align="center")
    batch.text(
        "PUNCH: watch   KICK: back   up / down: choose",
        width / 2,
        668 * u,
        24 * u,
        GREY,
        align="center",
    )


def _items(
    batch: OverlayBatch,
    items: tuple[str, ...],
    cursor: int,
    x: float,
    y: float,
    u: float,
    spacing: float = 62.0,
) -> None:
    for i, item in enumerate(items):
        selected = i == cursor
        text = f"> {item} <" if selected else item
        batch.text(
            text, x, y + i * spacing * u, 44 * u, GOLD if selected else WHITE, align="center"
        )


def _sound(batch: OverlayBatch, flow: Flow, width: int, u: float) -> None:
    """The SOUND screen: each channel's volume, left / right to change it."""
    batch.text("SOUND", width / 2, 60 * u, 72 * u, GOLD, align="center")
    lines = tuple(
        f"{item}  {flow.volumes.of(item.lower())} %" if item != "BACK" else item
        for item in SOUND_ITEMS
    )
    _items(batch, lines, flow.cursor, width / 2, 200 * u, u)
    batch.text(
        "UP / DOWN: choose   LEFT / RIGHT: volume   KICK: back (saved)   M: mute",
        width / 2,
        650 * u,
        26 * u,
        GREY,
        align="center",
    )


def _select(batch: OverlayBatch, flow: Flow, width: int, height: int, u: float) -> None:
    # WATCH has no one of "your" own: the player picks both CPU fighters.
    watching = bool(flow.sides) and all(s.cpu for s in flow.sides)
    heading = "CHOOSE THE FIGHTERS: CPU VS CPU" if watching else "CHOOSE YOUR FIGHTER"
    batch.text(heading, width / 2, 40 * u, 56 * u, GOLD, align="center")
    if flow.message:  # (HERE COMES A NEW CHALLENGER!) between the heading and the labels
        _backed(batch, flow.message, width / 2, 104 * u, 26 * u, RED, u)
    ids = flow.fighter_ids
    for i, side in enumerate(flow.sides):
        fighter = flow.roster[ids[side.fighter]]
        x = width * (0.25 if i == 0 else 0.75)
        who = "CPU" if side.cpu else f"P{i + 1}"
        batch.text(who, x, 138 * u, 40 * u, GREY, align="center")
        if side.device == UNJOINED:
            batch.text("PRESS PUNCH TO JOIN", x, 500 * u, 36 * u, WHITE, align="center")
            continue
        if i == 1 and flow.sides[0].fighter == side.fighter:
            batch.text("SECOND COLOURS", x, 466 * u, 24 * u, GREY, align="center")
        batch.text(
            f"< {fighter.name.upper()} >",
            x,
            494 * u,
            52 * u,
            GOLD if side.ready else WHITE,
            align="center",
        )
        # What the fighter is like, in words (the head's material without one), and the
        # CPU level or Kids mode: on a dark panel, large enough to read at 960x540, over
        # whatever floor or fighter is behind.
        setting = ""
        if side.cpu:
            setting = f"LEVEL: {LEVEL_NAMES[side.level].upper()} (up/down)"
        elif fighter.showcase:
            # Kids mode: one button three times plays the fighter's showcase combo.
            setting = f"KIDS MODE: {'ON' if flow.kids_on(i) else 'OFF'} (up/down)"
        bottom = _about(batch, fighter, setting, x, width * 0.47, u)
        if side.ready:
            batch.text("READY", x, bottom + 4 * u, 34 * u, GOLD, align="center")


def _about(
    batch: OverlayBatch, fighter: FighterDef, setting: str, x: float, width: float, u: float
) -> float:
    """Under a fighter's name on a pick screen: what it is like, in words (the head's
    material without them), and `setting` (its CPU level, Kids mode), on a dark panel
    centred at x, large enough to read at 960x540 over any floor or fighter; returns the
    panel's bottom."""
    description = look_of(fighter.id).description or f"{fighter.material.name} head"
    size, lines = _fitted(batch, description, SELECT_TEXT_PX, width, u)
    rows = [(line, size, WHITE) for line in lines]
    if setting:
        rows.append((setting, SELECT_SETTING_PX * u, GREY))
    step = 1.2
    panel_w = max(batch.atlas.measure(text, s) for text, s, _ in rows) + 24 * u
    panel_h = sum(s * step for _, s, _ in rows) + 12 * u
    top = SELECT_PANEL_TOP_PX * u
    batch.box(x - panel_w / 2, top, panel_w, panel_h, SELECT_PANEL)
    y = top + 6 * u
    for text, text_size, color in rows:
        batch.text(text, x, y, text_size, color, align="center")
        y += text_size * step
    return top + panel_h


def _fitted(
    batch: OverlayBatch, text: str, sizes: tuple[float, ...], width: float, u: float
) -> tuple[float, list[str]]:
    """`text` wrapped at the largest of `sizes` (at 720 lines) that takes at most two
    lines of `width`, else at the smallest; with that size in pixels."""
    for size in sizes:
        lines = _wrap(batch, text, size * u, width)
        if len(lines) <= 2:
            return size * u, lines
    return sizes[-1] * u, _wrap(batch, text, sizes[-1] * u, width)


def _wrap(batch: OverlayBatch, text: str, size_px: float, width: float) -> list[str]:
    """`text` in lines no wider than `width` at `size_px`, broken between words."""
    lines: list[str] = []
    for word in text.split():
        if lines and batch.atlas.measure(f"{lines[-1]} {word}", size_px) <= width:
            lines[-1] = f"{lines[-1]} {word}"
        else:
            lines.append(word)
    return lines


def _controls(batch: OverlayBatch, bindings: Bindings, width: int, u: float) -> None:
    # The heading's line, then the P1 / P2 KEYS headers under it, clear of it.
    batch.text("CONTROLS", width / 2, 36 * u, 72 * u, GOLD, align="center")
    for i, action in enumerate(ACTIONS):
        y = 178 * u + i * 46 * u
        batch.text(action.upper(), width * 0.2, y, 32 * u, GREY)
        for p in (0, 1):
            keys = " / ".join(bindings.key_names[p].get(action, ()))
            batch.text(keys, width * (0.45 + 0.25 * p), y, 32 * u, WHITE)
    batch.text("P1 KEYS", width * 0.45, 128 * u, 28 * u, GOLD)
    batch.text("P2 KEYS", width * 0.70, 128 * u, 28 * u, GOLD)
    batch.text(
        "GAMEPAD: X punch, A kick, B guard, START pause; d-pad or left stick",
        width / 2,
        580 * u,
        28 * u,
        WHITE,
        align="center",
    )
    batch.text("KICK: back", width / 2, 650 * u, 26 * u, GREY, align="center")
