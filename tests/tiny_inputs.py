"""Small study and operability files shared by tests: a two-case study of 2 s runs, a one-condition
operability study of one 5 s realisation, and a 2 s irregular-sea base scenario whose ship RAO is a file
(``ship.nc`` beside it) with a two-case study of it (``base.toml``)."""

SHORT_STUDY = """
name = "short"
base = "three-winch"
set = { duration = "2 s", traction_start = "1 s", steady_start = "1.5 s" }

[[cases]]
name = "a"

[[cases]]
name = "b"
set = { "wind.speed" = "7 m/s" }
"""

TINY_OPERABILITY = """
name = "tiny"
base = "three-winch-irregular"
set = { traction_start = "4 s", "sea.ramp" = "4 s", duration = "5 s" }
realisations = 1
seed = 1
acceptance = 0.05
[conditions]
"sea.hs" = ["3 m"]
"""

RAO_FILE_BASE = """
extends = "three-winch-irregular"
duration = "2 s"
traction_start = "1 s"
steady_start = "1.5 s"

[ship]
rao = "ship.nc"
"""

TWO_CASES_OF_BASE = """
name = "two"
base = "base.toml"

[[cases]]
name = "a"

[[cases]]
name = "b"
set = { "wind.speed" = "7 m/s" }
"""
