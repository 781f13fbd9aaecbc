"""`python -m game netplay ...`: online play over UDP, and the sync test.

- `netplay host [--port 7500]` waits for one opponent, `netplay join HOST:PORT` connects
  to a host. In the window by default; with `--headless` no window: the side is played
  by `--input` (a CPU level or a pattern) and the run ends with one JSON object, the
  final *confirmed* checksum in it (two such runs print the same one).
- `netplay synctest --ticks N --distance D`: every tick roll back D ticks and
  re-simulate; exit status 1 at the first tick that comes out differently.

Errors are one line, as everywhere on the command line. Exit status, the same for
host, join and watch: 0, the match was played (or watched) to its end; 1, a match began
and was cut short (the link lost: the other side left or went silent, the host while
watching; or a desync), with its JSON and one line; 2, no match was played (a bad
argument, no answer, no one joined, a refused handshake or Watch), one line.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path
from typing import TYPE_CHECKING, Any

from game.net import protocol as p
from game.net.door import GuestDoor
from game.net.fakenet import PRESETS, Damage
from game.net.peer import DEFAULT_DELAY, DESYNC, DISCONNECTED, online_peer
from game.net.udp import (
    DEFAULT_PORT,
    Address,
    NetError,
    UdpTransport,
    open_socket,
    resolve,
    show,
)
from game.runner import SIDE_VALUES
from game.sim.state import MatchConfig

if TYPE_CHECKING:
    from collections.abc import Mapping

    from game.app.online import NetHooks
    from game.net.peer import RollbackPeer
    from game.session import Controller
    from game.sim.fighters import FighterDef

DEFAULT_FIGHTER = "bonbon"
MAX_WAIT_S = 24 * 3600  # --wait: a day at most
DEFAULT_SYNCTEST_TICKS = 600


def add_netplay_parser(sub: Any) -> None:
    net = sub.add_parser("netplay", help="play online (host, join) or run the sync test")
    modes = net.add_subparsers(dest="mode", metavar="MODE", required=True)
    host = modes.add_parser("host", help="wait for one opponent on a UDP port")
    host.add_argument("--port", type=int, default=DEFAULT_PORT, help="the UDP port to listen on")
    host.add_argument("--seed", type=int, default=0, help="the match's RNG seed (the host's wins)")
    host.add_argument("--round-seconds", type=int, default=MatchConfig().round_seconds)
    host.add_argument("--rounds-to-win", type=int, default=MatchConfig().rounds_to_win)
    host.add_argument(
        "--wait",
        type=float,
        metavar="SECONDS",
        help="give up if no one has joined after this long (default: wait)",
    )
    join = modes.add_parser("join", help="connect to a host")
    join.add_argument("address", help="the host's HOST:PORT (the port defaults to 7500)")
    join.add_argument("--port", type=int, default=0, help="the local UDP port (default: any)")
    join.add_argument(
        "--wait", type=float, metavar="SECONDS", default=10.0, help="how long to try (10)"
    )
    watch = modes.add_parser("watch", help="watch a match a host plays (a spectator)")
    watch.add_argument("address", help="the host's HOST:PORT (the port defaults to 7500)")
    watch.add_argument("--port", type=int, default=0, help="the local UDP port (default: any)")
    watch.add_argument(
        "--headless", action="store_true", help="no window: JSON at the end of the match"
    )
    watch.add_argument("--record", help="write a replay of the match to FILE")
    watch.set_defaults(func=cmd_watch)
    for mode in (host, join):
        mode.add_argument("--fighter", default=DEFAULT_FIGHTER, help="the fighter you play")
        mode.add_argument(
            "--delay",
            type=int,
            default=DEFAULT_DELAY,
            help=f"input delay in ticks, 0 to {p.MAX_DELAY} (default {DEFAULT_DELAY}): more "
            "delay, fewer rollbacks",
        )
        mode.add_argument(
            "--headless", action="store_true", help="no window: --input plays, JSON at the end"
        )
        mode.add_argument(
            "--input", default="cpu", help=f"who plays this side with --headless: {SIDE_VALUES}"
        )
        mode.add_argument(
            "--ticks", type=int, help="stop after N ticks (the host's count wins; scripted runs)"
        )
        mode.add_argument("--record", help="write a replay of the match to FILE")
        mode.set_defaults(func=cmd_netplay)
    proxy = modes.add_parser(
        "proxy", help="forward UDP to a host with a damaged network's latency, jitter and loss"
    )
    proxy.add_argument("--listen", type=int, default=DEFAULT_PORT + 100, help="the port to join")
    proxy.add_argument("--to", default=f"127.0.0.1:{DEFAULT_PORT}", help="the host's HOST:PORT")
    proxy.add_argument("--preset", default="poor", choices=sorted(PRESETS))
    proxy.add_argument("--seed", type=int, default=0)
    proxy.add_argument("--seconds", type=float, help="stop after this long (default: Ctrl+C)")
    proxy.set_defaults(func=cmd_proxy)
    sync = modes.add_parser("synctest", help="roll back D ticks every tick and compare checksums")
    sync.add_argument("--ticks", type=int, default=DEFAULT_SYNCTEST_TICKS)
    sync.add_argument("--distance", type=int, default=8, help="ticks rolled back, 1 to 8")
    sync.add_argument("--seed", type=int, default=0)
    sync.add_argument("--fighters", default="bonbon,tetsu", help="p1,p2 fighter ids")
    sync.add_argument("--p1", default="cpu:6", help=f"who plays p1: {SIDE_VALUES}")
    sync.add_argument("--p2", default="cpu:4", help=f"who plays p2: {SIDE_VALUES}")
    sync.set_defaults(func=cmd_synctest)


def cmd_proxy(args: argparse.Namespace) -> int:
    from game.cli import CliError
    from game.net.proxy import DamageProxy

    try:
        proxy = DamageProxy.open(args.listen, resolve(args.to), args.preset, args.seed)
    except NetError as exc:
        raise CliError(str(exc)) from None
    print(
        f"chibi-shock: proxy on UDP port {proxy.port} -> {args.to} ({args.preset}: "
        f"{_describe(PRESETS[args.preset])})",
        file=sys.stderr,
        flush=True,
    )
    try:
        proxy.run(args.seconds)
    except KeyboardInterrupt:
        pass
    finally:
        proxy.close()
    return 0


def _describe(d: Damage) -> str:
    text = f"{d.latency_ms:g} ms +- {d.jitter_ms:g}, {d.loss:.0%} loss"
    if d.burst > 1:
        text += f" in bursts of {d.burst:g}"
    if d.duplicate:
        text += f", {d.duplicate:.0%} duplicated"
    return text


def cmd_synctest(args: argparse.Namespace) -> int:
    from game.cli import CliError, _controller, _fighter_pair, _load_roster, _positive, _seed
    from game.net.synctest import MAX_DISTANCE, MIN_DISTANCE, sync_test
    from game.sim.state import MAX_MATCH_TICKS

    if not MIN_DISTANCE <= args.distance <= MAX_DISTANCE:
        raise CliError(f"--distance: {MIN_DISTANCE} to {MAX_DISTANCE} ticks, got {args.distance}")
    roster = _load_roster()
    result = sync_test(
        roster,
        _fighter_pair(args.fighters, roster),
        [_controller(args.p1, "--p1"), _controller(args.p2, "--p2")],
        ticks=_positive(args.ticks, "--ticks", MAX_MATCH_TICKS),
        distance=args.distance,
        seed=_seed(args.seed),
    )
    print(json.dumps(result.to_json()))
    if result.mismatch_tick is not None:
        print(
            f"chibi-shock: DESYNC at tick {result.mismatch_tick}: re-simulating it gave "
            "another state",
            file=sys.stderr,
        )
        return 1
    if result.effects_replayed:
        print(
            f"chibi-shock: {result.effects_replayed} effects fired again by re-simulation",
            file=sys.stderr,
        )
        return 1
    return 0


def cmd_netplay(args: argparse.Namespace) -> int:
    from game.app.replays import replays_dir
    from game.cli import (
        CliError,
        _controller,
        _load_roster,
        _output,
        _positive,
        _rule,
        _seed,
        output_folder,
    )
    from game.sim.state import MAX_MATCH_TICKS

    record = None if args.record is None else _output(Path(args.record), "--record")
    if args.headless:
        output_folder(replays_dir().parent / "desyncs", "desync dumps")
    roster = _load_roster()
    if args.fighter not in roster:
        known = ", ".join(roster)
        raise CliError(f"--fighter: no fighter {args.fighter[:40]!r} (known: {known})")
    if not 0 <= args.delay <= p.MAX_DELAY:
        raise CliError(f"--delay: 0 to {p.MAX_DELAY} ticks, got {args.delay}")
    ticks = None if args.ticks is None else _positive(args.ticks, "--ticks", MAX_MATCH_TICKS)
    wait = getattr(args, "wait", None)
    if wait is not None and not (math.isfinite(wait) and 0 < wait <= MAX_WAIT_S):
        raise CliError(f"--wait: a number of seconds above 0, at most {MAX_WAIT_S}, got {wait}")
    hosting = args.mode == "host"
    seed, config = 0, MatchConfig()
    if hosting:
        seed = _seed(args.seed)
        config = MatchConfig(
            round_seconds=_rule(args.round_seconds, "--round-seconds", "round_seconds"),
            rounds_to_win=_rule(args.rounds_to_win, "--rounds-to-win", "rounds_to_win"),
        )
    if not args.headless:
        from game.cli import _window

        for flag in ("ticks", "record"):
            if getattr(args, flag) is not None:
                raise CliError(f"--{flag} is for scripted runs: it needs --headless")
        return _window(args, "online")
    controller = _controller(args.input, "--input")
    try:
        transport = _open(args, hosting)
    except NetError as exc:
        raise CliError(str(exc)) from None
    try:
        return _run_headless(
            args, roster, controller, transport, hosting, seed, config, ticks, record
        )
    except NetError as exc:
        raise CliError(str(exc)) from None
    finally:
        transport.close()


def net_hooks(roster: Mapping[str, FighterDef], local_port: int = 0) -> NetHooks:
    """How the window's flow reaches the network: real UDP sockets (a host's serving
    its spectators too; a guest's or a spectator's from `local_port`, 0: any free one),
    the monotonic clock, desync dumps in the data folder."""
    from game.app.online import NetHooks
    from game.app.replays import replays_dir
    from game.net.online import monotonic_ms

    def close(transport: object) -> None:
        if isinstance(transport, UdpTransport):
            transport.close()

    from game.net.spectate import SpectatorHub

    def forget(transport: object) -> None:
        if isinstance(transport, UdpTransport):
            transport.forget()

    def spectators(transport: object) -> SpectatorHub | None:
        if not isinstance(transport, UdpTransport):
            return None
        hub = SpectatorHub(transport.send_to, monotonic_ms, roster)
        transport.others = hub.take
        return hub

    return NetHooks(
        spectators=spectators,
        host=lambda port: UdpTransport(open_socket(port), door=GuestDoor(monotonic_ms)),
        join=lambda address: _joining(resolve(address), local_port),
        clock=monotonic_ms,
        desync_folder=replays_dir().parent / "desyncs",
        close=close,
        forget=forget,
    )


def _joining(peer: Address, local_port: int) -> UdpTransport:
    """A socket to `peer` (resolved first: a bad address leaves no socket open)."""
    return UdpTransport(open_socket(local_port), peer=peer)


def _open(args: argparse.Namespace, hosting: bool) -> UdpTransport:
    if hosting:
        from game.net.online import monotonic_ms

        return UdpTransport(open_socket(args.port), door=GuestDoor(monotonic_ms))
    peer = resolve(args.address)
    return UdpTransport(open_socket(args.port), peer=peer)


def _run_headless(
    args: argparse.Namespace,
    roster: Any,
    controller: Controller,
    transport: UdpTransport,
    hosting: bool,
    seed: int,
    config: MatchConfig,
    ticks: int | None,
    record: Path | None,
) -> int:
    from game.app.replays import replays_dir
    from game.net.handshake import Handshake
    from game.net.online import (
        HandshakeFailed,
        Pacer,
        monotonic_ms,
        play_out,
        shake_hands,
        summary,
        write_desync_dumps,
    )
    from game.net.spectate import SpectatorHub
    from game.replay import save_replay

    shake = Handshake(
        transport,
        monotonic_ms,
        roster,
        role=p.HOST if hosting else p.GUEST,
        fighter=args.fighter,
        label=controller.label,
        delay=args.delay,
        seed=seed,
        config=config,
        limit=ticks,
        forget_peer=transport.forget if hosting else None,
    )
    if hosting:
        port = transport.sock.getsockname()[1]
        print(
            f"chibi-shock: hosting on UDP port {port}, waiting for an opponent",
            file=sys.stderr,
            flush=True,
        )
    hub = SpectatorHub(transport.send_to, monotonic_ms, roster) if hosting else None
    if hub is not None:
        transport.others = hub.take
    wait_ms = None if args.wait is None else max(0.0, args.wait) * 1000.0
    try:
        shake_hands(shake, wait_ms=wait_ms, peer=lambda: transport.peer)
    except HandshakeFailed as exc:
        turned = shake.turned_away or (transport.door.turned_away if transport.door else "")
        if hosting and turned:  # (why no one joined: the last guest it turned away)
            raise NetError(f"{exc} (turned away: {turned})") from None
        raise NetError(str(exc)) from None
    setup = shake.setup()
    peer: RollbackPeer = online_peer(
        setup, roster, controller, transport, monotonic_ms, views=False
    )
    if hub is not None:
        hub.start(peer.session, setup)
    pacer = Pacer(peer, after_frame=hub.serve if hub is not None else lambda: None)
    try:
        play_out(peer, pacer, served=lambda: hub is None or hub.caught_up)
    except BaseException:
        peer.leave()  # Ctrl+C, a kill: the other side hears at once
        raise
    result = summary(peer, transport.peer)
    peer.leave()  # (done here: a window on the other side shows its results, not a timeout)
    if hub is not None:
        hub.close()
    result["dropped"] = int(str(result["dropped"])) + transport.foreign + transport.oversized
    if peer.status == DESYNC and peer.desync is not None:
        try:
            dumps = write_desync_dumps(peer, replays_dir().parent / "desyncs", roster)
        except OSError as exc:  # (the folder was checked at the start; it changed since)
            dumps, where = [], f"no dump written ({exc.filename}: {exc.strerror})"
        else:
            where = "dump in " + ", ".join(str(d) for d in dumps)
        result["dumps"] = [str(d) for d in dumps]
        print(json.dumps(result))
        print(f"chibi-shock: DESYNC at tick {peer.desync.tick}; {where}", file=sys.stderr)
        return 1
    if peer.status == DISCONNECTED:
        print(json.dumps(result))
        why = "left" if peer.peer_left else "disconnected"
        print(f"chibi-shock: the opponent {why} ({show(transport.peer)})", file=sys.stderr)
        return 1
    if record is not None:
        try:
            save_replay(record, peer.session.to_replay())
        except OSError as exc:
            raise NetError(f"{record}: cannot write: {exc.strerror}") from None
    print(json.dumps(result))
    return 0


def cmd_watch(args: argparse.Namespace) -> int:
    """`netplay watch HOST:PORT`: the match as the host's confirmed inputs arrive."""
    from game.cli import CliError, _load_roster, _output

    record = None if args.record is None else _output(Path(args.record), "--record")
    if not args.headless:
        if record is not None:
            raise CliError("--record is for scripted runs: it needs --headless")
        from game.cli import _window

        return _window(args, "watch")
    roster = _load_roster()
    try:
        transport = UdpTransport(open_socket(args.port), peer=resolve(args.address))
    except NetError as exc:
        raise CliError(str(exc)) from None
    try:
        return _watch_headless(transport, roster, record)
    except NetError as exc:
        raise CliError(str(exc)) from None
    finally:
        transport.close()


def _watch_headless(transport: UdpTransport, roster: Any, record: Path | None) -> int:
    import time

    from game.net.online import monotonic_ms
    from game.net.peer import TICK_MS
    from game.net.spectate import DONE, GONE, Spectator
    from game.replay import save_replay
    from game.sim.state import checksum, result_rows

    spectator = Spectator(transport, monotonic_ms, roster, views=False)
    due = monotonic_ms()
    while spectator.status not in ("done", "gone", "refused"):
        spectator.frame()
        due += TICK_MS
        time.sleep(max(0.0, (due - monotonic_ms()) / 1000.0))
    session = spectator.session
    if session is None or spectator.status not in (DONE, GONE):
        raise NetError(f"watching {show(transport.peer)}: {spectator.failure}")  # (2)
    for _ in range(3):  # the host may stop serving: tell it we are through
        transport.send(p.encode(p.Bye(), spectator.token))
    if record is not None and spectator.status == DONE:  # (as a player's: a whole match)
        try:
            save_replay(record, session.to_replay())
        except OSError as exc:
            raise NetError(f"{record}: cannot write: {exc.strerror}") from None
    print(
        json.dumps(
            {
                "status": spectator.status,
                "ticks": session.tick,
                "checksum": checksum(session.state),
                "winner": session.state.match.winner,
                "rounds": result_rows(session.state),
                "host": show(transport.peer),
                "waits": spectator.waits,
                "dropped": spectator.dropped + transport.foreign,
            }
        )
    )
    if spectator.status == GONE:  # cut short, as a player's lost link is: status 1
        print(f"chibi-shock: {spectator.failure} ({show(transport.peer)})", file=sys.stderr)
        return 1
    return 0
