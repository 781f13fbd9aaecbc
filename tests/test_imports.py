"""`game.sim` is the deterministic core: no GL, no windowing, no wall clock, no `random`."""

from __future__ import annotations

import ast
import json
import subprocess
import sys
from pathlib import Path

SIM_DIR = Path(__file__).resolve().parent.parent / "game" / "sim"
GRAPHICS = {"moderngl", "glfw", "glm", "pyglm", "OpenGL", "PIL", "trimesh", "numpy"}
# The wall clock and unseeded randomness, in any form.
FORBIDDEN = GRAPHICS | {"time", "random", "datetime", "secrets", "uuid", "os"}


def imported_modules(path: Path) -> set[str]:
    tree = ast.parse(path.read_text(encoding="utf-8"))
    names: set[str] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            names.update(alias.name.split(".")[0] for alias in node.names)
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            names.add(node.module.split(".")[0])
    return names


def test_no_sim_module_imports_gl_windowing_time_or_random() -> None:
    files = sorted(SIM_DIR.rglob("*.py"))
    assert len(files) > 5
    for path in files:
        bad = imported_modules(path) & FORBIDDEN
        assert not bad, f"{path.relative_to(SIM_DIR)} imports {sorted(bad)}"


def test_importing_the_sim_loads_no_gl_or_windowing_module() -> None:
    code = (
        "import sys, json; before = set(sys.modules); import game.sim.step, game.sim.cpu, "
        "game.sim.trace; print(json.dumps(sorted(set(sys.modules) - before)))"
    )
    out = subprocess.run(
        [sys.executable, "-c", code],
        capture_output=True,
        text=True,
        check=True,
        cwd=SIM_DIR.parent.parent,
    ).stdout
    loaded = {name.split(".")[0] for name in json.loads(out)}
    assert "game" in loaded
    # (`time` and `random` are loaded by the interpreter itself, so only the source check
    # above can speak for them; tomllib brings `datetime` for TOML dates.)
    assert not loaded & GRAPHICS, sorted(loaded & GRAPHICS)
