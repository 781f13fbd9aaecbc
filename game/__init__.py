"""Chibi Shock: a 3D fighting game whose two-heads-tall fighters feel every blow."""

__version__ = "0.1.0"
