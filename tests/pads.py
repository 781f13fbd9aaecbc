"""The menu flow tests' controls: one device's pad holding one thing (or nothing)."""

from game.app.devices import Pad

NONE = Pad()
PUNCH = Pad(punch=True)
KICK = Pad(kick=True)
START = Pad(start=True)
DOWN = Pad(down=True)
RIGHT = Pad(right=True)
