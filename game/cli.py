"""The command line: `python -m game COMMAND ...` (also installed as `chibi-shock`).

Every command prints its own output (JSON where asked) and turns any bad input into one
line on stderr, `chibi-shock: error: ...`, with exit status 2 (1 for a replay whose
checksum does not match).
"""

from __future__ import annotations

import argparse
import contextlib
import gc
import json
import logging
import signal
import sys
import warnings
from collections.abc import Callable, Iterator, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any, NoReturn, TypeVar

from game import __version__
from game.bench import bench_sim
from game.cli_netplay import add_netplay_parser
from game.controllers import CpuController
from game.files import check_folder, write_target
from game.replay import (
    Replay,
    ReplayError,
    check_fighters,
    config_problem,
    load_replay,
    save_replay,
)
from game.runner import SIDE_VALUES, controller_for, run_match
from game.session import Controller, MatchSession, replay_session
from game.sim.fighters import FighterDef, load_roster
from game.sim.state import MAX_MATCH_TICKS, MatchConfig
from game.sim.tables import AssetError, clip, one_line
from game.sim.trace import shock_trace, trace_list

if TYPE_CHECKING:
    from game.app.flow import Side

DEFAULT_FIGHTERS = "bonbon,tetsu"
# Sane maxima for the counts the commands take.
MAX_TRACE_TICKS = 60 * 60  # a minute of one head's wobble
MAX_BENCH_TICKS = 60 * 60 * 10
MAX_BENCH_FRAMES = 10_000
SEED_BITS = 64
# Paths in error lines are clipped only past this (a real path is shorter).
PATH_CHARS = 240
T = TypeVar("T")


class CliError(Exception):
    """A bad argument or file: printed as one line, exit status 2."""


class OneLineParser(argparse.ArgumentParser):
    """argparse with every error on one line (`chibi-shock: error: ...`, a hint to
    `--help` after it), never a usage block over several."""

    def error(self, message: str) -> NoReturn:
        hint = f"see {self.prog} --help"
        self.exit(2, f"chibi-shock: error: {one_line(message)} ({hint})\n")


class OneLineFormatter(logging.Formatter):
    """Our warnings (`chibi-shock: sound: ...`, a settings file's) as the error lines are:
    one line, escaped, clipped (`tables.one_line`): what a file or a device said can hold
    a newline, an escape sequence or 60,000 characters."""

    def format(self, record: logging.LogRecord) -> str:
        return f"chibi-shock: {one_line(record.getMessage())}"


def _exit_on_signal(signum: int, _frame: object) -> None:
    """SIGTERM or SIGHUP: exit the way Ctrl+C does, through every `finally` (a write in
    progress removes its temporary file), with the shell's status for the signal."""
    raise SystemExit(128 + signum)


EXIT_SIGNALS = tuple(getattr(signal, n) for n in ("SIGTERM", "SIGHUP") if hasattr(signal, n))


@contextlib.contextmanager
def process_settings() -> Iterator[None]:
    """What the entry point sets for the whole process, for as long as a command runs,
    then put back as it was (a test calls `main` in-process dozens of times): SIGTERM and
    SIGHUP exit through every `finally`; library warnings (numpy's RuntimeWarning,
    trimesh's) never reach the player, since what a player can fix is one error line of
    ours and our own warnings go through logging; logging prints our warnings as one
    line each; and the garbage collector's frozen heap (`gc.freeze`, after loading) is
    thawed again."""
    handlers = {number: signal.getsignal(number) for number in EXIT_SIGNALS}
    root = logging.getLogger()
    level = root.level
    handler = logging.StreamHandler(sys.stderr)
    handler.setFormatter(OneLineFormatter())
    frozen = gc.get_freeze_count()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        for number in handlers:
            signal.signal(number, _exit_on_signal)
        root.addHandler(handler)
        root.setLevel(logging.WARNING)
        try:
            yield
        finally:
            root.removeHandler(handler)
            root.setLevel(level)
            for number, previous in handlers.items():
                # (None: set outside Python; the default is the nearest we can put back.)
                signal.signal(number, previous if previous is not None else signal.SIG_DFL)
            if frozen == 0:
                gc.unfreeze()


def main(argv: Sequence[str] | None = None) -> int:
    with process_settings():
        return _main(argv)


def _main(argv: Sequence[str] | None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    if args.command is None:
        args.func = cmd_title
    try:
        code: int = args.func(args)
        return code
    except (CliError, AssetError, ReplayError) as exc:
        print(f"chibi-shock: error: {one_line(str(exc))}", file=sys.stderr)
        return 2
    except BrokenPipeError:
        return 0
    except KeyboardInterrupt:
        return 130  # Ctrl+C (a host tired of waiting): the shell's status, no traceback


def build_parser() -> argparse.ArgumentParser:
    parser = OneLineParser(
        prog="chibi-shock",
        description="Chibi Shock: a 3D fighting game whose big-headed fighters feel every "
        "blow (the shock scale and mesh shield of Sega's 1996 patent JP H9-231409).",
    )
    parser.add_argument("--version", action="version", version=f"chibi-shock {__version__}")
    _add_window_args(parser, top=True)
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")

    sim = sub.add_parser("sim", help="run a match headless and print its result as JSON")
    sim.add_argument("--ticks", type=int, default=20_000, help="stop after N ticks")
    sim.add_argument("--seed", type=int, default=0, help="the match's RNG seed")
    _add_player_args(sim)
    sim.add_argument("--fighters", default=DEFAULT_FIGHTERS, help="p1,p2 fighter ids")
    sim.add_argument("--round-seconds", type=int, default=MatchConfig().round_seconds)
    sim.add_argument("--rounds-to-win", type=int, default=MatchConfig().rounds_to_win)
    sim.add_argument(
        "--kids", choices=KIDS_CHOICES[1:], default="none", help="Kids mode for p1, p2 or both"
    )
    sim.add_argument("--record", type=Path, help="write a replay of the match to FILE")
    sim.set_defaults(func=cmd_sim)

    rep = sub.add_parser("replay", help="play a replay file back")
    rep.add_argument("file", type=Path)
    rep.add_argument(
        "--headless", action="store_true", help="simulate only and print the result as JSON"
    )
    _add_window_args(rep)
    rep.set_defaults(func=cmd_replay)

    tr = sub.add_parser("shock-trace", help="print a head's shock scale after one blow")
    tr.add_argument("--list", action="store_true", help="list fighters and their attacks")
    tr.add_argument("--fighter", help="fighter id (the one struck)")
    tr.add_argument("--move", help="the attack that strikes it")
    tr.add_argument(
        "--from",
        dest="from_axis",
        choices=("x", "y", "z"),
        default="z",
        help="the head axis the blow comes along: x side, y top, z front",
    )
    tr.add_argument("--ticks", type=int, default=60)
    tr.add_argument("--rehit", type=int, help="land the same blow again at this tick")
    tr.add_argument("--json", action="store_true", help="print JSON (the only format)")
    tr.set_defaults(func=cmd_shock_trace)

    bench = sub.add_parser("bench", help="measure simulation and rendering speed")
    bench.add_argument("--sim", action="store_true", help="time the simulation and rollback")
    bench.add_argument("--render", action="store_true", help="time a full frame at 1280x720")
    bench.add_argument(
        "--audio", action="store_true", help="time the mixer: one 20 ms buffer, 16 voices"
    )
    bench.add_argument(
        "--netplay",
        action="store_true",
        help="time online frames and rollbacks over the fake network's poor preset",
    )
    bench.add_argument(
        "--latency",
        action="store_true",
        help="key down to the frame showing the move, in the game window",
    )
    bench.add_argument("--json", action="store_true", help="print JSON")
    bench.add_argument("--ticks", type=int, default=3000, help="ticks per measured match")
    bench.add_argument(
        "--frames", type=int, default=200, help="measured frames of --render (after warm-up)"
    )
    bench.set_defaults(func=cmd_bench)

    render = sub.add_parser("render", help="render a named scene offscreen to a PNG")
    render.add_argument("--scene", help="idle, shock-top, shock-side, shock-front, shield, ko")
    render.add_argument("--out", type=Path, help="the PNG file to write")
    render.add_argument("--size", default="1280x720", help="WIDTHxHEIGHT (default 1280x720)")
    render.add_argument(
        "--debug-volumes",
        action="store_true",
        help="draw the simulation's hit and hurt volumes over the models",
    )
    render.add_argument("--list", action="store_true", help="list the scenes")
    render.set_defaults(func=cmd_render)

    play = sub.add_parser("play", help="straight into a match in the game window")
    for player in ("p1", "p2"):
        play.add_argument(
            f"--{player}",
            default="keyboard" if player == "p1" else "cpu",
            help=f"who plays {player}: keyboard, gamepad, {SIDE_VALUES}",
        )
    play.add_argument("--fighters", default=DEFAULT_FIGHTERS, help="p1,p2 fighter ids")
    play.add_argument(
        "--cpu-level",
        default="normal",
        help="the level of a side given as plain `cpu`: 1 to 8, or easy|normal|hard",
    )
    play.add_argument(
        "--kids",
        choices=KIDS_CHOICES,
        default="auto",
        help="Kids mode (one button three times: the showcase combo) for p1, p2, both or "
        "none; auto: for a person against a CPU at level 1 or 2",
    )
    _add_window_args(play)
    play.set_defaults(func=cmd_play)

    demo = sub.add_parser("demo", help="the attract mode (CPU vs CPU) in the window, or --headless")
    demo.add_argument(
        "--headless", action="store_true", help="render offscreen to --out (--out implies it)"
    )
    demo.add_argument(
        "--seconds", type=float, help="how much of the match, with --headless (default 20)"
    )
    demo.add_argument(
        "--out",
        type=Path,
        help="FILE.gif: the match as an animated GIF; FILE.mp4: as a video with its sound; "
        "FILE.wav: its soundtrack alone (implies --headless)",
    )
    demo.add_argument(
        "--size",
        default=argparse.SUPPRESS,
        help="WIDTHxHEIGHT: the GIF's with --headless (default "
        "640x360), else the window's (default 1280x720)",
    )
    demo.add_argument("--seed", type=int, default=0)
    demo.add_argument("--fighters", default=DEFAULT_FIGHTERS, help="p1,p2 fighter ids")
    _add_window_args(demo, size=False)  # --size above serves both
    demo.set_defaults(func=cmd_demo)
    add_netplay_parser(sub)
    return parser


def _add_window_args(
    parser: argparse.ArgumentParser, *, size: bool = True, top: bool = False
) -> None:
    """The window's options, on the top-level parser (`top`: where their defaults are set)
    and again on each window command. A command's copy has no default of its own
    (SUPPRESS), so an option given before the command (`--quit-after 3 demo`) is kept."""

    def default(value: object) -> Any:
        return value if top else argparse.SUPPRESS

    parser.add_argument(
        "--fullscreen",
        action="store_true",
        default=default(False),
        help="open the window full screen",
    )
    if size:
        parser.add_argument(
            "--size", default=default(None), help="window size WIDTHxHEIGHT (default 1280x720)"
        )
    parser.add_argument(
        "--quit-after",
        type=float,
        metavar="SECONDS",
        default=default(None),
        help="close the window after this many seconds (scripted runs)",
    )
    parser.add_argument(
        "--capture",
        type=Path,
        metavar="FILE.png",
        default=default(None),
        help="save the last frame drawn as a PNG when the window closes",
    )
    parser.add_argument(
        "--no-sound",
        action="store_true",
        default=default(False),
        help="open no sound device: play silent, as on a machine without one",
    )
    parser.add_argument(
        "--status",
        action="store_true",
        default=default(False),
        help="print a line on stdout each time what the screen shows changes (scripted runs)",
    )


def _add_player_args(parser: argparse.ArgumentParser) -> None:
    for player in ("p1", "p2"):
        parser.add_argument(f"--{player}", default="cpu", help=f"who plays {player}: {SIDE_VALUES}")


def _controller(spec: str, flag: str) -> Controller:
    """A side's controller from its flag's value; a bad one is one line naming the flag."""
    try:
        return controller_for(spec)
    except ValueError as exc:
        raise CliError(f"{flag}: {exc}") from None


def _load_roster() -> dict[str, FighterDef]:
    """The shipped fighters; then the heap they made is frozen out of the cycle
    collector's reach. Everything loaded so far lives for the whole run, and without
    this a full collection walks all of it (poses, the modules; 7-11 ms once the
    renderer is loaded too) in the middle of some tick."""
    roster = load_roster()
    gc.collect()
    gc.freeze()
    return roster


def _fighter_pair(text: str, roster: dict[str, FighterDef]) -> tuple[str, str]:
    names = [n.strip() for n in text.split(",")]
    if len(names) != 2:
        raise CliError(f"--fighters: expected two ids like bonbon,tetsu, got {clip(text)!r}")
    for name in names:
        if name not in roster:
            raise CliError(f"--fighters: no fighter {clip(name)!r} (known: {', '.join(roster)})")
    return names[0], names[1]


def _positive(value: int, flag: str, maximum: int) -> int:
    """A count from the command line, 1 to `maximum` (every count has a sane maximum:
    none can make a command run for hours or take unbounded memory)."""
    if not 0 < value <= maximum:
        raise CliError(f"{flag}: must be an integer from 1 to {maximum}, got {clip(str(value))}")
    return value


def _seed(value: int) -> int:
    if not 0 <= value < 1 << SEED_BITS:
        raise CliError(f"--seed: must be from 0 to 2**{SEED_BITS} - 1, got {clip(str(value))}")
    return value


def _rule(value: int, flag: str, name: str) -> int:
    """A match rule from the command line, in the same range a replay's config must be."""
    problem = config_problem(name, value)
    if problem:
        raise CliError(f"{flag}: {problem}")
    return value


def _output(path: Path, flag: str) -> Path:
    """A file to write, checked before any work starts (`files.write_target`): a file
    name (not `.`, `/` or empty), not a directory, a device or a symlink loop, in a folder
    that exists and can be written in (a temporary is made there and removed). A symlink
    is written through."""
    try:
        write_target(path, probe=True)
    except OSError as exc:
        shown = clip(str(path), PATH_CHARS)
        raise CliError(f"{flag}: {shown}: {exc.strerror}") from None
    return path


def output_folder(folder: Path, what: str) -> Path:
    """A folder files will be written in (the desync dumps'), checked before any work."""
    try:
        check_folder(folder)
    except OSError as exc:
        shown = clip(str(exc.filename or folder), PATH_CHARS)
        raise CliError(f"{what}: {shown}: {exc.strerror}") from None
    return folder


def cmd_sim(args: argparse.Namespace) -> int:
    record = None if args.record is None else _output(args.record, "--record")
    roster = _load_roster()
    fighters = _fighter_pair(args.fighters, roster)
    controllers = (_controller(args.p1, "--p1"), _controller(args.p2, "--p2"))
    config = MatchConfig(
        round_seconds=_rule(args.round_seconds, "--round-seconds", "round_seconds"),
        rounds_to_win=_rule(args.rounds_to_win, "--rounds-to-win", "rounds_to_win"),
        kids=KIDS_BITS[args.kids],
    )
    ticks = _positive(args.ticks, "--ticks", MAX_MATCH_TICKS)
    session = MatchSession(
        roster, fighters, controllers, seed=_seed(args.seed), config=config, views=False
    )
    run = run_match(session, max_ticks=ticks)
    summary = run.summary()
    if record is not None:
        try:
            save_replay(record, session.to_replay())
        except OSError as exc:
            raise CliError(f"{record}: cannot write: {exc.strerror}") from None
    print(json.dumps(summary))
    return 0


def cmd_replay(args: argparse.Namespace) -> int:
    if args.capture is not None:
        _output(args.capture, "--capture")
    replay = load_replay(args.file)
    roster = _load_roster()
    check_fighters(args.file, replay, roster)
    if not args.headless:
        return _window(args, "replay", replay=replay)
    session = replay_session(replay, roster, views=False)
    run = run_match(session, max_ticks=len(replay.inputs), until_over=False)
    summary = run.summary()
    print(json.dumps(summary))
    if summary["checksum"] != replay.checksum:
        line = (
            f"{args.file}: checksum mismatch: recorded {replay.checksum}, replayed "
            f"{summary['checksum']} (the simulation is not deterministic, or the file was "
            "edited)"
        )
        print(f"chibi-shock: error: {one_line(line)}", file=sys.stderr)
        return 1
    return 0


def cmd_shock_trace(args: argparse.Namespace) -> int:
    roster = _load_roster()
    if args.list:
        print(json.dumps(trace_list(roster)))
        return 0
    if not args.fighter or not args.move:
        raise CliError("shock-trace: give --fighter and --move (or --list)")
    if args.fighter not in roster:
        raise CliError(f"--fighter: no fighter {clip(args.fighter)!r} (known: {', '.join(roster)})")
    attacks = [m.name for m in roster[args.fighter].attacks]
    if args.move not in attacks:
        raise CliError(
            f"--move: {args.fighter} has no attack {clip(args.move)!r} "
            f"(known: {', '.join(attacks)})"
        )
    ticks = _positive(args.ticks, "--ticks", MAX_TRACE_TICKS)
    if args.rehit is not None and not 0 < args.rehit < ticks:
        raise CliError(f"--rehit: must be between 1 and {ticks - 1}, got {args.rehit}")
    trace = shock_trace(roster, args.fighter, args.move, args.from_axis, ticks, args.rehit)
    print(json.dumps(trace))
    return 0


def cmd_bench(args: argparse.Namespace) -> int:
    if not (args.sim or args.render or args.latency or args.audio or args.netplay):
        raise CliError(
            "bench: say what to measure: --sim, --render, --audio, --netplay and/or --latency"
        )
    roster = _load_roster()
    result: dict[str, Any] = {}
    if args.sim:
        result.update(bench_sim(roster, ticks=_positive(args.ticks, "--ticks", MAX_BENCH_TICKS)))
    if args.render:
        from game.render.bench import bench_render  # GL only when asked for

        frames = _positive(args.frames, "--frames", MAX_BENCH_FRAMES)
        result.update(_gl(lambda: bench_render(roster, frames=frames)))
    if args.latency:
        result.update(_latency(roster))
    if args.audio:
        from game.audio.offline import bench_mixer

        result.update(bench_mixer(roster))
    if args.netplay:
        from game.net.bench import bench_netplay

        result.update(bench_netplay(roster))
    if args.json:
        print(json.dumps(result))
        return 0
    if args.sim:
        tick, rollback, cpu = (
            result["fight_tick_us"],
            result["rollback_ms"],
            result["cpu_decision_us"],
        )
        print(
            f"fight tick: p50 {tick['p50']:.1f} us, p99 {tick['p99']:.1f} us, "
            f"worst {tick['max']:.1f} us ({result['fight_ticks']} ticks: save + step + "
            "events + view)"
        )
        print(
            f"rollback:   p50 {rollback['p50']:.3f} ms, p99 {rollback['p99']:.3f} ms, "
            f"worst {rollback['max']:.3f} ms (load + 8 x (save + step) + 2 views, "
            f"{result['rollbacks']} rollbacks)"
        )
        print(
            f"CPU:        p50 {cpu['p50']:.1f} us, p99 {cpu['p99']:.1f} us, "
            f"worst {cpu['max']:.1f} us per decision"
        )
        print(
            f"state:      save {result['save_us']:.1f} us, load {result['load_us']:.1f} us, "
            f"checksum {result['checksum_us']:.1f} us, view {result['view_us']:.1f} us"
        )
    if args.latency:
        print(
            f"latency:    key down to the frame showing the move: median "
            f"{result['median_ms']:.1f} ms, worst {result['max_ms']:.1f} ms over "
            f"{int(result['presses'])} presses; shown on the move's first tick: "
            f"{'yes' if result['ticks_late'] == 0 else 'no'}"
        )
    if args.audio:
        buffer = result["buffer_ms"]
        print(
            f"mixer:      p50 {buffer['p50']:.3f} ms, p99 {buffer['p99']:.3f} ms, worst "
            f"{buffer['max']:.3f} ms per {result['buffer_frames']}-frame (20 ms) buffer, "
            f"{result['voices']} voices"
        )
    if args.netplay:
        length, cost, frame = (
            result["rollback_ticks"] or {"p50": 0, "p99": 0, "max": 0},
            result["rollback_cost_ms"] or {"p50": 0, "p99": 0, "max": 0},
            result["netplay_frame_ms"],
        )
        print(
            f"netplay:    {result['rollbacks_per_second']:.2f} rollbacks a second a side under "
            f"{result['netplay_preset']} ({result['netplay_seconds']:.0f} s of play); "
            f"length p50 {length['p50']:.0f}, p99 {length['p99']:.0f}, worst "
            f"{length['max']:.0f} ticks"
        )
        print(
            f"rollback:   p50 {cost['p50']:.3f} ms, p99 {cost['p99']:.3f} ms, worst "
            f"{cost['max']:.3f} ms (load + N x (save + step) + views)"
        )
        print(
            f"net frame:  p50 {frame['p50']:.3f} ms, p99 {frame['p99']:.3f} ms, worst "
            f"{frame['max']:.3f} ms ({result['netplay_frames']} frames: packets, rollback, "
            f"tick, sends; {result['netplay_waits']} waited)"
        )
    if args.render:
        fps = 1000.0 / result["frame_ms"]
        print(
            f"full frame: {result['frame_ms']:.2f} ms at 1280x720 ({fps:.0f} fps; p99 "
            f"{result['frame_p99_ms']:.2f} ms, worst {result['frame_max_ms']:.2f} ms), "
            f"{int(result['triangles'])} triangles"
        )
        print(
            f"baseline:   {result['baseline_ms']:.2f} ms (same triangles, flat colour), "
            f"ratio {result['frame_ms'] / result['baseline_ms']:.2f}"
        )
    return 0


def _latency(roster: dict[str, FighterDef]) -> dict[str, float]:
    from game.app.controls import default_bindings
    from game.app.latency import measure_latency
    from game.app.window import WindowError

    try:
        return measure_latency(roster, default_bindings())
    except WindowError as exc:
        raise CliError(f"bench --latency needs a display: {exc}") from None


def _size(text: str, flag: str) -> tuple[int, int]:
    try:
        w, h = (int(v) for v in text.lower().split("x"))
    except ValueError:
        raise CliError(f"{flag}: expected WIDTHxHEIGHT like 1280x720, got {clip(text)!r}") from None
    if not (16 <= w <= 7680 and 16 <= h <= 4320):
        raise CliError(f"{flag}: {w}x{h} is out of range (16x16 to 7680x4320)")
    return w, h


def _gl(work: Callable[[], T]) -> T:
    """Run GL work; a missing EGL/GL or a broken model or shader is one line."""
    from game.render.gl import RenderError

    try:
        return work()
    except RenderError as exc:
        raise CliError(str(exc)) from None


def cmd_render(args: argparse.Namespace) -> int:
    from game.render.offscreen import OffscreenTarget, save_png
    from game.render.renderer import DrawOptions
    from game.render.scenes import SCENES

    if args.list:
        print("\n".join(SCENES))
        return 0
    if args.scene not in SCENES:
        raise CliError(f"--scene: expected one of {', '.join(SCENES)}, got {clip(args.scene)!r}")
    if args.out is None:
        raise CliError("render: give --out FILE.png")
    out = _output(args.out, "--out")
    size = _size(args.size, "--size")
    roster = _load_roster()
    director = SCENES[args.scene](roster)

    def draw() -> None:
        target = OffscreenTarget(roster, size)
        options = DrawOptions(debug_volumes=args.debug_volumes)
        try:
            image = target.frame(director.view, director.presentation, options)
        finally:
            target.release()
        try:
            save_png(image, out)
        except OSError as exc:
            raise CliError(f"{out}: cannot write: {exc.strerror}") from None

    _gl(draw)
    return 0


def cmd_demo(args: argparse.Namespace) -> int:
    if args.out is not None:
        args.headless = True  # a clip is only ever rendered offscreen
    if not args.headless:
        if args.seconds is not None:
            raise CliError(
                "demo: --seconds is for a clip (with --out FILE.gif, .mp4 or .wav); "
                "the window runs until a key (or --quit-after SECONDS)"
            )
        return _window(args, "attract")
    if args.out is None:
        raise CliError("demo: give --out FILE.gif, FILE.mp4 or FILE.wav")
    _output(args.out, "--out")
    if args.seconds is None:
        args.seconds = 20.0
    if not 0 < args.seconds <= 600:
        raise CliError(f"--seconds: must be in (0, 600], got {args.seconds}")
    suffix = args.out.suffix.lower()
    if suffix not in (".gif", ".wav", ".mp4"):
        raise CliError(
            f"--out: {clip(str(args.out))} must end in .gif or .mp4 (the match; the MP4 "
            "with its sound) or .wav (its sound)"
        )
    roster = _load_roster()
    fighters = _fighter_pair(args.fighters, roster)
    if suffix == ".wav":
        return _demo_wav(args, roster, fighters)
    from game.render.demo import render_demo

    size = _size(args.size or "640x360", "--size")

    def progress(done: int, total: int) -> None:
        if done == 1 or done % 60 < 3 or done == total:
            percent = done * 100 // total
            print(f"\rdemo: {percent:3d}% ({done}/{total} ticks)", end="", file=sys.stderr)

    def work() -> int:
        try:
            return render_demo(
                roster,
                fighters,
                seconds=args.seconds,
                out=args.out,
                size=size,
                seed=_seed(args.seed),
                progress=progress,
                video=suffix == ".mp4",
            )
        except OSError as exc:
            raise CliError(f"{args.out}: cannot write: {exc.strerror}") from None

    frames = _gl(work)
    print(f"\ndemo: wrote {args.out} ({frames} frames)", file=sys.stderr)
    return 0


def _demo_wav(
    args: argparse.Namespace, roster: dict[str, FighterDef], fighters: tuple[str, str]
) -> int:
    """The attract match's soundtrack, without drawing it: streamed to the file a tick at a
    time (memory stays flat), written whole or not at all."""
    from game.audio.offline import stream_demo_wav
    from game.files import atomic_write_with

    seed = _seed(args.seed)

    def write(tmp: Path) -> None:
        stream_demo_wav(roster, fighters, seconds=args.seconds, seed=seed, path=tmp)

    try:
        atomic_write_with(args.out, write)
    except OSError as exc:
        raise CliError(f"{args.out}: cannot write: {exc.strerror}") from None
    print(f"demo: wrote {args.out} ({args.seconds:.1f} s of sound)", file=sys.stderr)
    return 0


def cmd_title(args: argparse.Namespace) -> int:
    return _window(args, "title")


def cmd_play(args: argparse.Namespace) -> int:
    return _window(args, "play")


# Kids mode on the command line: `auto` (play only) follows the select screen's rule.
KIDS_CHOICES = ("auto", "none", "p1", "p2", "both")
KIDS_BITS = {"none": 0, "p1": 1, "p2": 2, "both": 3}


def play_sides(
    p1: str,
    p2: str,
    cpu_level: str,
    fighters_text: str,
    roster: dict[str, FighterDef],
    kids: str = "auto",
) -> list[Side]:
    """The two sides of `play`: `keyboard` (its half of the keyboard), `gamepad` (the next
    pad), or any value `sim` takes (`cpu` at `--cpu-level`, `cpu:LEVEL`, `idle`,
    `pattern:...`), which plays as a CPU side."""
    from game.app.flow import Side, level_index

    fighters = _fighter_pair(fighters_text, roster)
    ids = list(roster)
    plain_cpu = _controller(f"cpu:{cpu_level}", "--cpu-level")
    sides = []
    next_pad = 2  # device 2 + n is gamepad n
    for player, kind in enumerate((p1, p2)):
        side = Side(cpu=True, device=-1, fighter=ids.index(fighters[player]), ready=True)
        if kind == "keyboard":
            side.cpu, side.device = False, player  # the two halves of the keyboard
        elif kind == "gamepad":
            side.cpu, side.device, next_pad = False, next_pad, next_pad + 1
        else:
            controller = plain_cpu if kind == "cpu" else _controller(kind, f"--p{player + 1}")
            if isinstance(controller, CpuController):
                # A CPU side shows its level on the select screen after the match.
                side.level = level_index(controller.level)
            else:
                side.controller = controller
        if kids != "auto" and not side.cpu:
            side.kids = bool(KIDS_BITS[kids] >> player & 1)
        sides.append(side)
    return sides


def _window(
    args: argparse.Namespace,
    start: str,
    replay: Replay | None = None,
) -> int:
    """Open the game window on the title screen, straight into a match, or in attract."""
    from game.app.controls import controls_path, load_bindings
    from game.app.flow import Flow
    from game.app.replays import ReplayStore, replays_dir
    from game.app.sound_settings import load_volumes, sound_path
    from game.app.window import GameWindow, RunOptions, WindowError
    from game.cli_netplay import net_hooks
    from game.render.gl import RenderError

    if args.capture is not None:
        _output(args.capture, "--capture")
    size = _size(getattr(args, "size", None) or "1280x720", "--size")
    roster = _load_roster()
    bindings, warnings = load_bindings(controls_path())
    volumes, sound_warnings = load_volumes(sound_path())
    for warning in warnings + sound_warnings:
        logging.warning("%s", warning)
    options = RunOptions(
        size=size,
        fullscreen=args.fullscreen,
        quit_after_s=args.quit_after,
        capture=args.capture,
        sound=not args.no_sound,
        status=sys.stdout if args.status else None,
    )
    flow = Flow(
        roster,
        store=ReplayStore(replays_dir()),
        volumes=volumes,
        sound_file=sound_path(),
        net=net_hooks(roster, local_port=_local_port(args)),
    )
    if start == "play":
        flow.start_match(
            play_sides(args.p1, args.p2, args.cpu_level, args.fighters, roster, args.kids)
        )
    elif start == "attract":
        flow.start_attract()
    elif start == "online":
        _start_online(flow, args, roster)
    elif start == "watch":
        flow.address = _checked_address(args.address)
        flow.start_watching(args.address)
    elif replay is not None:
        flow.start_replay(replay)
    try:
        window = GameWindow(roster, bindings, options)
    except WindowError as exc:
        raise CliError(
            f"{exc}; without a display try the headless demo: "
            "python -m game demo --headless --seconds 20 --out demo.gif"
        ) from None
    try:
        return window.run(flow)
    except RenderError as exc:
        raise CliError(str(exc)) from None
    finally:
        flow.leave_online()  # the other side hears at once that this one has gone
        window.close()


def _checked_address(address: str) -> str:
    """`netplay join/watch HOST:PORT` for the window: a bad address is a line here, not
    a screen once the window is up."""
    from game.net.udp import NetError, resolve

    try:
        resolve(address)
    except NetError as exc:
        raise CliError(str(exc)) from None
    return address


def _local_port(args: argparse.Namespace) -> int:
    """`netplay join/watch --port`: the local UDP port the window joins from (0: any)."""
    if getattr(args, "mode", None) not in ("join", "watch"):
        return 0
    if not 0 <= args.port <= 65535:
        raise CliError(f"--port: {args.port} is not a port (0 to 65535)")
    return int(args.port)


def _start_online(flow: Any, args: argparse.Namespace, roster: dict[str, FighterDef]) -> None:
    """`netplay host` / `netplay join` in the window: straight to the fighter pick."""
    from game.net import protocol

    flow.online_delay = args.delay  # (checked to be 0..4 by cmd_netplay)
    if args.mode == "host":
        if not 0 < args.port <= 65535:
            raise CliError(f"--port: {args.port} is not a port (1 to 65535)")
        flow.host_port = args.port
        flow.match_seed = _seed(args.seed)
        flow.online_rules = MatchConfig(
            round_seconds=_rule(args.round_seconds, "--round-seconds", "round_seconds"),
            rounds_to_win=_rule(args.rounds_to_win, "--rounds-to-win", "rounds_to_win"),
        )
        flow.start_online(protocol.HOST, str(args.port), fighter=list(roster).index(args.fighter))
    else:
        flow.address = _checked_address(args.address)
        flow.start_online(protocol.GUEST, args.address, fighter=list(roster).index(args.fighter))
