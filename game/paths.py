"""Where the game's files are, resolved from this package, never from the working directory."""

from __future__ import annotations

from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
ASSETS_DIR = ROOT / "assets"
FIGHTERS_DIR = ASSETS_DIR / "fighters"
MOVESETS_DIR = ASSETS_DIR / "movesets"
POSES_DIR = ASSETS_DIR / "poses"
LOOKS_DIR = ASSETS_DIR / "looks"  # presentation only: descriptions, second colour schemes
SHADERS_DIR = ROOT / "shaders"
