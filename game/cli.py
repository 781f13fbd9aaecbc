"""The command line: `python -m game COMMAND ...` (also installed as `chibi-shock`).

Every command prints its own output (JSON where asked) and turns any bad input into one
line on stderr, `chibi-shock: error: ...`, with exit status 2 (1 for a replay whose
checksum does not match).
"""

from __future__ import annotations

import argparse
import json
import logging
import sys
from collections.abc import Sequence
from pathlib import Path

from game import __version__
from game.bench import bench_sim
from game.replay import Replay, ReplayError, check_fighters, load_replay, save_replay
from game.runner import Controller, cpu_controller, idle_controller, run_match
from game.sim.cpu import LEVELS
from game.sim.fighters import FighterDef, load_roster
from game.sim.state import MatchConfig, new_game
from game.sim.tables import AssetError
from game.sim.trace import shock_trace, trace_list

DEFAULT_FIGHTERS = "bonbon,tetsu"


class CliError(Exception):
    """A bad argument or file: printed as one line, exit status 2."""


def main(argv: Sequence[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    logging.basicConfig(level=logging.WARNING, format="chibi-shock: %(message)s")
    if args.command is None:
        parser.print_help()
        return 0
    try:
        code: int = args.func(args)
        return code
    except (CliError, AssetError, ReplayError) as exc:
        print(f"chibi-shock: error: {exc}", file=sys.stderr)
        return 2
    except BrokenPipeError:
        return 0


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="chibi-shock",
        description="Chibi Shock: a 3D fighting game whose big-headed fighters feel every "
        "blow (the shock scale and mesh shield of Sega's 1996 patent JP H9-231409).",
    )
    parser.add_argument("--version", action="version", version=f"chibi-shock {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")

    sim = sub.add_parser("sim", help="run a match headless and print its result as JSON")
    sim.add_argument("--ticks", type=int, default=20_000, help="stop after N ticks")
    sim.add_argument("--seed", type=int, default=0, help="the match's RNG seed")
    _add_player_args(sim)
    sim.add_argument("--fighters", default=DEFAULT_FIGHTERS, help="p1,p2 fighter ids")
    sim.add_argument("--round-seconds", type=int, default=MatchConfig().round_seconds)
    sim.add_argument("--rounds-to-win", type=int, default=MatchConfig().rounds_to_win)
    sim.add_argument("--record", type=Path, help="write a replay of the match to FILE")
    sim.set_defaults(func=cmd_sim)

    rep = sub.add_parser("replay", help="play a replay file back")
    rep.add_argument("file", type=Path)
    rep.add_argument(
        "--headless", action="store_true", help="simulate only and print the result as JSON"
    )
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

    bench = sub.add_parser("bench", help="measure simulation speed")
    bench.add_argument("--sim", action="store_true", help="time the simulation and rollback")
    bench.add_argument("--json", action="store_true", help="print JSON")
    bench.add_argument("--ticks", type=int, default=3000, help="ticks per measured match")
    bench.set_defaults(func=cmd_bench)
    return parser


def _add_player_args(parser: argparse.ArgumentParser) -> None:
    levels = "|".join(f"cpu:{name}" for name in LEVELS)
    for player in ("p1", "p2"):
        parser.add_argument(
            f"--{player}",
            default="cpu",
            help=f"who plays {player}: cpu (normal), {levels}, or idle",
        )


def _controller(spec: str, flag: str) -> Controller:
    if spec == "idle":
        return idle_controller
    if spec == "cpu":
        return cpu_controller("normal")
    if spec.startswith("cpu:") and spec[4:] in LEVELS:
        return cpu_controller(spec[4:])
    raise CliError(f"{flag}: expected cpu, cpu:easy|normal|hard or idle, got {spec!r}")


def _fighter_pair(text: str, roster: dict[str, FighterDef]) -> tuple[str, str]:
    names = [n.strip() for n in text.split(",")]
    if len(names) != 2:
        raise CliError(f"--fighters: expected two ids like bonbon,tetsu, got {text!r}")
    for name in names:
        if name not in roster:
            raise CliError(f"--fighters: no fighter {name!r} (known: {', '.join(roster)})")
    return names[0], names[1]


def _positive(value: int, flag: str) -> int:
    if value <= 0:
        raise CliError(f"{flag}: must be a positive integer, got {value}")
    return value


def cmd_sim(args: argparse.Namespace) -> int:
    roster = load_roster()
    fighters = _fighter_pair(args.fighters, roster)
    controllers = (_controller(args.p1, "--p1"), _controller(args.p2, "--p2"))
    config = MatchConfig(
        round_seconds=_positive(args.round_seconds, "--round-seconds"),
        rounds_to_win=_positive(args.rounds_to_win, "--rounds-to-win"),
    )
    state = new_game(roster, fighters, seed=args.seed, config=config)
    run = run_match(state, controllers, max_ticks=_positive(args.ticks, "--ticks"))
    summary = run.summary()
    if args.record is not None:
        replay = Replay(
            seed=args.seed,
            fighters=fighters,
            fighter_digests=(roster[fighters[0]].digest, roster[fighters[1]].digest),
            config=config,
            players=(args.p1, args.p2),
            inputs=tuple(run.inputs),
            checksum=str(summary["checksum"]),
        )
        save_replay(args.record, replay)
    print(json.dumps(summary))
    return 0


def cmd_replay(args: argparse.Namespace) -> int:
    if not args.headless:
        raise CliError("replay: only --headless is available until the game window lands")
    replay = load_replay(args.file)
    roster = load_roster()
    check_fighters(args.file, replay, roster)
    state = new_game(roster, replay.fighters, seed=replay.seed, config=replay.config)
    run = run_match(state, None, max_ticks=len(replay.inputs), recorded=replay.inputs)
    summary = run.summary()
    print(json.dumps(summary))
    if summary["checksum"] != replay.checksum:
        print(
            f"chibi-shock: error: {args.file}: checksum mismatch: recorded {replay.checksum}, "
            f"replayed {summary['checksum']} (the simulation is not deterministic, or the "
            "file was edited)",
            file=sys.stderr,
        )
        return 1
    return 0


def cmd_shock_trace(args: argparse.Namespace) -> int:
    roster = load_roster()
    if args.list:
        print(json.dumps(trace_list(roster)))
        return 0
    if not args.fighter or not args.move:
        raise CliError("shock-trace: give --fighter and --move (or --list)")
    if args.fighter not in roster:
        raise CliError(f"--fighter: no fighter {args.fighter!r} (known: {', '.join(roster)})")
    attacks = [m.name for m in roster[args.fighter].attacks]
    if args.move not in attacks:
        raise CliError(
            f"--move: {args.fighter} has no attack {args.move!r} (known: {', '.join(attacks)})"
        )
    ticks = _positive(args.ticks, "--ticks")
    if args.rehit is not None and not 0 < args.rehit < ticks:
        raise CliError(f"--rehit: must be between 1 and {ticks - 1}, got {args.rehit}")
    trace = shock_trace(roster, args.fighter, args.move, args.from_axis, ticks, args.rehit)
    print(json.dumps(trace))
    return 0


def cmd_bench(args: argparse.Namespace) -> int:
    if not args.sim:
        raise CliError("bench: say what to measure: --sim")
    result = bench_sim(load_roster(), ticks=_positive(args.ticks, "--ticks"))
    if args.json:
        print(json.dumps(result))
    else:
        print(f"simulation: {result['sim_us_per_tick']:.1f} us per tick (median, CPU vs CPU)")
        print(f"rollback:   {result['rollback_ms']:.3f} ms for save + load + 8 ticks (median)")
    return 0
