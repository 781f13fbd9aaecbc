"""The drawing commands, in-process through `game.cli.main`: `render`, `demo --headless`
and `bench --render`, their files and their one-line errors.

These commands make their own EGL contexts; the whole file is skipped where there is none.
Each command leaves its own context current (and unreleased), so GL calls on the shared
`gl_context` would land in the command's context: the fixtures below build `target` before
any command runs and make `gl_context` current again after each test, so that this file
cannot spoil the GL tests that run after it.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from PIL import Image

from game.cli import main
from game.render.renderer import DrawOptions
from game.render.scenes import SCENES
from game.sim.fighters import FighterDef
from tests.images import GOLDEN_SIZE

SCENE_NAMES = ["idle", "shock-top", "shock-side", "shock-front", "shield", "ko"]


@pytest.fixture(scope="module", autouse=True)
def _egl(target: Any) -> None:
    """Skip the file without EGL (through `gl_context`), and build the shared `target`
    on the shared context before any command here makes a context of its own."""


@pytest.fixture(autouse=True)
def _shared_context(gl_context: Any) -> None:
    """Every test here runs with the shared context current (see conftest's `_gl_test`),
    whatever contexts the commands under test make and release."""


def _run(capsys: pytest.CaptureFixture[str], argv: list[str]) -> tuple[int, str, str]:
    code = main(argv)
    out, err = capsys.readouterr()
    return code, out, err


def _one_error_line(err: str) -> str:
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert lines[0].startswith("chibi-shock: error:"), lines[0]
    assert "Traceback" not in err
    return lines[0]


def _render(
    capsys: pytest.CaptureFixture[str], out: Path, scene: str, size: str, *extra: str
) -> Image.Image:
    code, stdout, err = _run(
        capsys, ["render", "--scene", scene, "--out", str(out), "--size", size, *extra]
    )
    assert code == 0, err
    assert stdout == err == ""
    image = Image.open(out)
    assert image.format == "PNG"
    image.load()
    return image


def test_render_list(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, err = _run(capsys, ["render", "--list"])
    assert code == 0, err
    assert out.split() == SCENE_NAMES
    assert list(SCENES) == SCENE_NAMES


def test_render_writes_a_png_of_the_size_asked(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    out = tmp_path / "f.png"
    image = _render(capsys, out, "idle", "320x180")
    assert image.size == (320, 180)
    colors = image.convert("RGB").getcolors(maxcolors=1 << 20)
    assert colors is not None and len(colors) > 100, "mostly one colour"
    # Written via a temporary file that is gone afterwards.
    assert sorted(p.name for p in tmp_path.iterdir()) == ["f.png"]


def test_debug_volumes_change_the_picture(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    plain = _render(capsys, tmp_path / "plain.png", "idle", "320x180")
    debug = _render(capsys, tmp_path / "debug.png", "idle", "320x180", "--debug-volumes")
    a = np.asarray(plain.convert("RGB"), dtype=np.int16)
    b = np.asarray(debug.convert("RGB"), dtype=np.int16)
    changed = (np.abs(a - b).max(axis=2) > 0).mean()
    assert changed > 0.005, f"only {changed:.2%} of the pixels changed"


def test_render_matches_the_test_path(
    capsys: pytest.CaptureFixture[str],
    tmp_path: Path,
    gl_context: Any,
    target: Any,
    shipped_roster: dict[str, FighterDef],
) -> None:
    """The CLI and the tests' shared `target` draw the very same full frame (HUD and
    effects included: the CLI draws the scene as the game shows it)."""
    width, height = GOLDEN_SIZE
    assert (width, height) == (640, 360)
    image = _render(capsys, tmp_path / "sf.png", "shock-front", f"{width}x{height}")
    director = SCENES["shock-front"](shipped_roster)
    with gl_context:  # the command left its own context current
        expected = target.frame(director.view, director.presentation, DrawOptions())
    assert image.size == expected.size
    assert image.convert("RGB").tobytes() == expected.convert("RGB").tobytes()


def test_render_leaves_the_callers_context_current(
    capsys: pytest.CaptureFixture[str],
    tmp_path: Path,
    gl_context: Any,
    target: Any,
    shipped_roster: dict[str, FighterDef],
) -> None:
    """An in-process `render` must not leave its own context current behind it: a caller's
    renderer would then draw into the command's context, not its own."""
    director = SCENES["idle"](shipped_roster)
    with gl_context:
        before = target.frame(director.view, director.presentation).tobytes()
    _render(capsys, tmp_path / "other.png", "shield", "64x36")
    after = target.frame(director.view, director.presentation).tobytes()
    assert after == before, "the shared context drew something else after `render` ran"


@pytest.mark.parametrize("size", ["big", "0x0", "320x", "320x180x2", "8x8", "99999x100"])
def test_render_bad_size(capsys: pytest.CaptureFixture[str], tmp_path: Path, size: str) -> None:
    out = tmp_path / "f.png"
    code, stdout, err = _run(
        capsys, ["render", "--scene", "idle", "--out", str(out), "--size", size]
    )
    assert code == 2
    assert stdout == ""
    assert "--size" in _one_error_line(err)
    assert not out.exists()


def test_render_unknown_scene(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    out = tmp_path / "f.png"
    code, _, err = _run(capsys, ["render", "--scene", "sunset", "--out", str(out)])
    assert code == 2
    line = _one_error_line(err)
    assert "'sunset'" in line and "shock-front" in line
    assert not out.exists()


def test_render_without_out(capsys: pytest.CaptureFixture[str]) -> None:
    code, _, err = _run(capsys, ["render", "--scene", "idle"])
    assert code == 2
    assert "--out" in _one_error_line(err)


def test_render_into_a_missing_directory(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    out = tmp_path / "nowhere" / "f.png"
    code, _, err = _run(capsys, ["render", "--scene", "idle", "--out", str(out), "--size", "64x36"])
    assert code == 2
    assert str(out) in _one_error_line(err)
    assert not out.parent.exists()
    assert list(tmp_path.iterdir()) == []


def test_demo_headless_writes_an_animated_gif(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    out = tmp_path / "d.gif"
    code, stdout, err = _run(
        capsys, ["demo", "--headless", "--seconds", "1", "--out", str(out), "--size", "160x90"]
    )
    assert code == 0, err
    assert stdout == ""
    gif = Image.open(out)
    assert gif.format == "GIF"
    assert gif.size == (160, 90)
    assert getattr(gif, "n_frames", 1) == 20
    assert gif.info.get("loop") == 0
    frames = []
    for i in range(gif.n_frames):
        gif.seek(i)
        frames.append(gif.convert("RGB").tobytes())
    assert len(set(frames)) > 1, "every frame is the same picture"
    assert "demo:" in err and "%" in err, err
    assert f"wrote {out}" in err and "20 frames" in err
    assert "Traceback" not in err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["d.gif"]


def test_demo_writes_a_video_with_its_soundtrack(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    import subprocess

    import imageio_ffmpeg  # type: ignore[import-untyped]

    out = tmp_path / "clip.mp4"
    code, _, err = _run(capsys, ["demo", "--seconds", "2", "--out", str(out), "--size", "160x90"])
    assert code == 0, err
    assert f"wrote {out}" in err and "60 frames" in err
    probe = subprocess.run(
        [imageio_ffmpeg.get_ffmpeg_exe(), "-hide_banner", "-i", str(out)],
        capture_output=True,
        text=True,
        check=False,
    ).stderr
    assert "Video: h264" in probe and "160x90" in probe and "30 fps" in probe, probe
    assert "Audio: aac" in probe and "48000 Hz, stereo" in probe, probe
    assert "Duration: 00:00:02.0" in probe, probe
    assert sorted(p.name for p in tmp_path.iterdir()) == ["clip.mp4"]  # no temporary left


def test_demo_progress_reaches_100_percent(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    """The progress line ends on the last tick: 100%, not wherever the last frame fell."""
    out = tmp_path / "d.gif"
    code, _, err = _run(
        capsys, ["demo", "--headless", "--seconds", "1", "--out", str(out), "--size", "32x18"]
    )
    assert code == 0, err
    reports = [part.strip() for part in err.split("\r") if part.strip().startswith("demo:")]
    assert reports, err
    assert any("100% (60/60 ticks)" in r for r in reports), reports


def test_demo_without_headless_and_without_a_display(
    capsys: pytest.CaptureFixture[str], tmp_path: Path, no_display: None
) -> None:
    """`demo` without --headless or --out opens the window; with no display it says so in
    one line and points to the headless demo (the same on a machine that has a display)."""
    out = tmp_path / "d.gif"
    code, stdout, err = _run(capsys, ["demo", "--quit-after", "1"])
    assert code == 2
    assert stdout == ""
    line = _one_error_line(err)
    assert "no display" in line and "demo --headless" in line, line
    assert not out.exists()


@pytest.mark.parametrize(
    "argv",
    [
        ["demo", "--headless", "--seconds", "1"],
        ["demo", "--headless", "--seconds", "0", "--out", "{out}"],
        ["demo", "--headless", "--seconds", "1", "--out", "{out}", "--size", "big"],
        ["demo", "--headless", "--seconds", "1", "--out", "{out}", "--fighters", "kiko"],
    ],
    ids=["no-out", "zero-seconds", "bad-size", "one-fighter"],
)
def test_demo_bad_arguments(
    capsys: pytest.CaptureFixture[str], tmp_path: Path, argv: list[str]
) -> None:
    out = tmp_path / "d.gif"
    code, _, err = _run(capsys, [a.replace("{out}", str(out)) for a in argv])
    assert code == 2
    _one_error_line(err)
    assert not out.exists()


def test_bench_render_smoke(capsys: pytest.CaptureFixture[str]) -> None:
    """`bench --render` runs and reports its JSON; 3 frames, since timing it is not a test
    (run `python -m game bench --render` for the numbers)."""
    code, out, err = _run(capsys, ["bench", "--render", "--json", "--frames", "3"])
    assert code == 0, err
    result = json.loads(out)
    assert set(result) == {
        "frame_ms",
        "frame_p99_ms",
        "frame_max_ms",
        "baseline_ms",
        "triangles",
    }
    assert result["frame_ms"] <= result["frame_p99_ms"] <= result["frame_max_ms"]
    for key, value in result.items():
        assert isinstance(value, int | float) and not isinstance(value, bool), (key, value)
        assert value > 0, (key, value)
    assert result["triangles"] == int(result["triangles"])


def test_bench_render_frames_must_be_positive(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, err = _run(capsys, ["bench", "--render", "--json", "--frames", "0"])
    assert code == 2
    assert out == ""
    assert "--frames" in _one_error_line(err)
