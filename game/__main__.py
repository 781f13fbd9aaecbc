"""`python -m game`: the command-line entry."""

from game.cli import main

raise SystemExit(main())
