"""python -m decktow.cli: the command line, as ``decktow`` and ``python -m decktow``."""

from . import main

main()
