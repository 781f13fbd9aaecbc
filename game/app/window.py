"""The game window: glfw, an OpenGL 3.3 core context, the fixed-step loop, drawing.

Each frame: the accumulator (`loop.FixedStep`) says how many 60 Hz ticks are due; before
each tick the window polls glfw and hands each device's queued presses and releases to
the tick (`window_input`: every press counts, however slow the frame), so input acts in
the tick it reaches; after a tick that stepped the match, its view is extracted. Then
the frame is drawn between the last two views (alpha), letterboxed to 16:9, and the loop
sleeps to its own frame cap (software GL ignores vsync).
"""

from __future__ import annotations

import gc
import logging
import time
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import TextIO, cast

import glfw
import moderngl
from PIL import Image

from game.app.controls import Bindings
from game.app.devices import GamepadState, Pad
from game.app.flow import Flow
from game.app.loop import FixedStep
from game.app.screens import draw_screen, letterbox
from game.app.sound_settings import Volumes
from game.app.status import StatusReport
from game.app.ui_sound import Glance, UiSound
from game.app.window_input import WindowInput
from game.audio.cues import SoundCues
from game.audio.mixer import Mixer
from game.audio.output import Output, SilentOutput, open_output
from game.audio.synth import RATE
from game.render.offscreen import save_png
from game.render.overlay import OverlayRenderer
from game.render.presentation import Presentation
from game.render.renderer import Renderer
from game.sim.constants import TICK_SECONDS
from game.sim.fighters import FighterDef
from game.sim.view import MatchView

log = logging.getLogger(__name__)

FRAME_CAP_HZ = 60


class WindowError(RuntimeError):
    """No display, or no OpenGL 3.3 context on it: one line for the player."""


@dataclass
class RunOptions:
    size: tuple[int, int] = (1280, 720)
    fullscreen: bool = False
    # For tests and screenshots: stop after this many seconds and save the last frame.
    quit_after_s: float | None = None
    capture: Path | None = None
    # Open the sound device (without one, or with sound off, the game plays silent).
    sound: bool = True
    # For scripts and tests: a line on this stream each time what the screen shows
    # changes (game/app/status.py), so that they wait for the screen, not for a time.
    status: TextIO | None = None


class GameWindow:
    def __init__(
        self, roster: Mapping[str, FighterDef], bindings: Bindings, options: RunOptions
    ) -> None:
        self.roster = roster
        self.bindings = bindings
        self.options = options
        self._errors: list[str] = []
        glfw.set_error_callback(lambda code, text: self._errors.append(_text(text)))
        if not glfw.init():
            reason = self._errors[-1] if self._errors else "glfw could not start"
            raise WindowError(f"no display to open a window on ({reason})")
        glfw.window_hint(glfw.CONTEXT_VERSION_MAJOR, 3)
        glfw.window_hint(glfw.CONTEXT_VERSION_MINOR, 3)
        glfw.window_hint(glfw.OPENGL_PROFILE, glfw.OPENGL_CORE_PROFILE)
        glfw.window_hint(glfw.OPENGL_FORWARD_COMPAT, True)
        width, height = options.size
        monitor = glfw.get_primary_monitor() if options.fullscreen else None
        if monitor is not None:
            mode = glfw.get_video_mode(monitor)
            width, height = mode.size.width, mode.size.height
        window = glfw.create_window(width, height, "Chibi Shock", monitor, None)
        if not window:
            glfw.terminate()
            reason = self._errors[-1] if self._errors else "no OpenGL 3.3 core context"
            raise WindowError(f"cannot open a window ({reason})")
        self.window = window
        self._windowed = (100, 100, options.size[0], options.size[1])
        glfw.make_context_current(window)
        glfw.swap_interval(1)
        self.input = WindowInput(bindings, _gamepad_state)
        glfw.set_key_callback(window, self._on_key)
        glfw.set_char_callback(window, self._on_char)
        self.ctx = moderngl.create_context()
        self.renderer = Renderer(self.ctx, roster)
        self.menu_overlay = OverlayRenderer(self.ctx, self.renderer.overlay.atlas)
        # Sound: the cues follow the match's event log; the device pulls from the mixer on
        # its own thread. Without a device the mixer still runs (and is silent), pulled a
        # tick's worth each tick (`output.advance`) so its voices end and free up.
        self.mixer = Mixer()
        self.sound = SoundCues(roster, self.mixer)
        self.ui_sound = UiSound(self.mixer)  # the menus' sounds and the music
        self.output: Output | SilentOutput = (
            open_output(self.mixer) if options.sound else SilentOutput(self.mixer)
        )

    # -- input ----------------------------------------------------------------------------

    def _on_key(self, window: object, key: int, scancode: int, action: int, mods: int) -> None:
        command = self.input.key(key, action, mods)
        if command == "fullscreen":
            self.toggle_fullscreen()

    def _on_char(self, window: object, codepoint: int) -> None:
        self.input.char(codepoint)

    def toggle_fullscreen(self) -> None:
        monitor = glfw.get_window_monitor(self.window)
        if monitor:
            x, y, w, h = self._windowed
            glfw.set_window_monitor(self.window, None, x, y, w, h, 0)  # type: ignore[arg-type]
        else:
            x, y = glfw.get_window_pos(self.window)
            w, h = glfw.get_window_size(self.window)
            self._windowed = (x, y, w, h)
            target = glfw.get_primary_monitor()
            if target:
                mode = glfw.get_video_mode(target)
                glfw.set_window_monitor(
                    self.window, target, 0, 0, mode.size.width, mode.size.height, mode.refresh_rate
                )

    def read_pads(self) -> list[Pad | None]:
        """Device 0 and 1: the two keyboard halves; 2 + n: gamepad n (None if absent)."""
        return self.input.read_pads()

    # -- the loop -------------------------------------------------------------------------

    def run(self, flow: Flow, probe: Callable[[Flow, float], None] | None = None) -> int:
        """Play until the window closes or the flow quits. `probe(flow, t)` is told the
        time each frame was presented (the latency benchmark listens there)."""
        # Every model now rather than at a match's first frame (no hitch there); then
        # everything the window holds for the whole run is frozen out of the cycle
        # collector's reach: a full collection of it costs 7-11 ms, longer than a frame,
        # and would otherwise land in the middle of some tick.
        for fighter in self.roster.values():
            self.renderer.model(fighter)
        gc.collect()
        gc.freeze()

        def joystick(jid: int, event: int) -> None:
            # A pad plugged in can join: Start against the CPU, PUNCH in the select screen,
            # or Start to take over a side whose pad was pulled out.
            if event == glfw.CONNECTED and glfw.joystick_is_gamepad(jid):
                flow.announce(f"GAMEPAD {jid + 1} CONNECTED: PRESS START TO JOIN")
            elif event == glfw.DISCONNECTED:
                flow.announce(f"GAMEPAD {jid + 1} DISCONNECTED")

        glfw.set_joystick_callback(joystick)
        clock = time.perf_counter
        step = FixedStep()
        presentation = Presentation()
        applied: Volumes | None = None
        shown = flow.session
        # Whether the match on screen ran in the last tick: drawing between its last two
        # views only makes sense while it does (paused, or a replay at its end, it holds).
        running = False
        started = last = clock()
        frame_budget = 1.0 / FRAME_CAP_HZ
        quit_after = self.options.quit_after_s
        status = StatusReport(self.options.status) if self.options.status is not None else None
        frames = 0
        while not glfw.window_should_close(self.window) and not flow.quit:
            now = clock()
            due = step.advance(now - last)
            last = now
            peer = flow.online.peer if flow.online is not None else None
            # Online, a tick lasts what the peer asks (time sync lengthens it a little
            # while this side runs ahead).
            step.tick_seconds = peer.frame_ms() / 1000.0 if peer is not None else TICK_SECONDS
            if due == 0:
                glfw.poll_events()
                self.input.poll()  # a pad's press seen now still reaches the next tick
            for _ in range(due):
                glfw.poll_events()
                self.input.poll()
                self.input.hand_typing(flow)
                pads = self.read_pads()
                tick_before = flow.session.tick if flow.session is not None else -1
                glance = Glance.of(flow)
                flow.tick(pads, key=self.input.take_any_key())
                self.mixer.muted = flow.muted  # (M: the flow says SOUND OFF / ON)
                if flow.volumes is not applied:  # set at start, or on the SOUND screen
                    applied = flow.volumes
                    applied.apply(self.mixer)
                self.ui_sound.update(glance, flow)
                if status is not None:
                    status.update(flow)
                session = flow.session
                if session is not shown:
                    # A new match (or none): no effects carried over from the last one.
                    presentation, shown = Presentation(), session
                    self.sound.reset()
                running = session is not None and session.tick != tick_before
                if session is not None:
                    # Effects and sounds come from the session's event log: fired once
                    # per event, cancelled if a rollback took the event back (online, a
                    # rollback can come on a frame that runs no tick: a stall).
                    fired, cancelled = session.drain_effects()
                    if running or fired or cancelled:
                        presentation.update(session.view, fired, cancelled)
                        self.sound.update(session.tick, session.view, fired, cancelled)
                self.output.advance(round(step.tick_seconds * RATE))  # the tick's sound
            view = shown.view if shown is not None else None
            previous = shown.previous_view if shown is not None and running else None
            final = quit_after is not None and clock() - started >= quit_after
            self.draw(
                flow,
                presentation,
                view,
                previous,
                step.alpha,
                frames,
                self.options.capture if final else None,
            )
            if probe is not None:
                probe(flow, clock())
            frames += 1
            if final:
                break
            spare = frame_budget - (clock() - now)
            if spare > 0 and peer is not None:
                _poll_while(peer.poll, spare)  # the ping is the network's, not the frame's
            elif spare > 0:
                time.sleep(spare)
        return 0

    def draw(
        self,
        flow: Flow,
        presentation: Presentation,
        view: MatchView | None,
        previous: MatchView | None,
        alpha: float,
        frames: int,
        capture: Path | None = None,
    ) -> None:
        fb_w, fb_h = glfw.get_framebuffer_size(self.window)
        box = letterbox(fb_w, fb_h)
        if box is None:
            return  # minimised: nothing to draw into
        self.ctx.screen.use()
        self.ctx.viewport = (0, 0, fb_w, fb_h)
        self.ctx.clear(0.0, 0.0, 0.0, 1.0)
        draw_screen(
            self.renderer,
            self.menu_overlay,
            self.bindings,
            flow,
            box,
            frames,
            view=view,
            previous=previous,
            presentation=presentation,
            alpha=alpha,
        )
        if capture is not None:
            self.capture(capture)
        glfw.swap_buffers(self.window)

    def capture(self, path: Path) -> None:
        """The frame just drawn (before it is swapped away), as a PNG."""
        fb_w, fb_h = glfw.get_framebuffer_size(self.window)
        data = self.ctx.screen.read(viewport=(0, 0, fb_w, fb_h), components=3, alignment=1)
        image = Image.frombytes("RGB", (fb_w, fb_h), data).transpose(
            Image.Transpose.FLIP_TOP_BOTTOM
        )
        save_png(image, path)

    def close(self) -> None:
        self.output.close()
        self.ctx.release()
        glfw.destroy_window(self.window)
        glfw.terminate()


def _poll_while(poll: Callable[[], None], seconds: float) -> None:
    """Sleep `seconds` in 1 ms slices, calling `poll` between them."""
    end = time.perf_counter() + seconds
    while True:
        poll()
        left = end - time.perf_counter()
        if left <= 0:
            return
        time.sleep(min(0.001, left))


def _gamepad_state(jid: int) -> GamepadState | None:
    if not glfw.joystick_present(jid) or not glfw.joystick_is_gamepad(jid):
        return None
    state = glfw.get_gamepad_state(jid)
    # ctypes arrays of buttons and axes: indexable like the Protocol says.
    return cast(GamepadState, state) if state is not None else None


def _text(value: object) -> str:
    if isinstance(value, bytes):
        return value.decode("utf-8", "replace")
    return str(value)
