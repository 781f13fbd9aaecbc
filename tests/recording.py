"""A stand-in for an OverlayBatch that records what a screen or the HUD lays out, so
layout tests need no GL: every box and text line, with an atlas whose text is a fixed
share of its size wide."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Protocol


class Measures(Protocol):
    def measure(self, text: str, size: float) -> float: ...


class Atlas:
    """Text as wide as 0.6 of its size a character (near enough the real font's)."""

    def measure(self, text: str, size: float) -> float:
        return 0.6 * size * len(text)


Box = tuple[float, float, float, float, tuple[float, ...]]  # x, y, width, height, colour


@dataclass
class Recording:
    """Stands in for an OverlayBatch: keeps every box and text line laid out."""

    atlas: Measures = field(default_factory=Atlas)  # (or a real GlyphAtlas: true widths)
    boxes: list[Box] = field(default_factory=list)
    texts: list[tuple[str, float, float, float]] = field(default_factory=list)

    def box(self, x: float, y: float, w: float, h: float, color: tuple[float, ...]) -> None:
        self.boxes.append((x, y, w, h, color))

    def text(
        self, text: str, x: float, y: float, size: float, *args: object, **kw: object
    ) -> float:
        self.texts.append((text, x, y, size))
        return 0.0

    def boxes_behind(self, x: float, y: float) -> list[Box]:
        """The boxes laid out under the point (x, y)."""
        return [b for b in self.boxes if b[0] <= x <= b[0] + b[2] and b[1] <= y <= b[1] + b[3]]
