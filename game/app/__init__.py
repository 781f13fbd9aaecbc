"""The game people play: window, loop, devices, bindings and the screens around the fight."""
