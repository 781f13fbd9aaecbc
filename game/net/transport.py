"""The seam between the rollback protocol and whatever carries its packets.

The protocol only ever sends one datagram to its peer and takes every datagram that has
arrived; a plain UDP socket, the in-process fake network, or later an ICE/STUN/TURN
stack can stand behind it without the protocol changing.
"""

from __future__ import annotations

from typing import Protocol


class Transport(Protocol):
    def send(self, data: bytes) -> None:
        """Send one datagram to the peer (it may be lost, late, duplicated, reordered)."""

    def receive(self) -> list[bytes]:
        """Every datagram that has arrived since the last call, in arrival order."""
