import pytest

# short runs: traction and the sea's ramp at 4 s; the rope limit above the start surge (docs/operability.md)
COMMON = 'traction_start = "4 s", "sea.ramp" = "4 s", "limits.rope_safe_working_load" = "45 kN"'

SHORT = """
name = "{name}"
base = "three-winch-irregular"
set = {{ {common}, duration = "{duration}" }}
realisations = {realisations}
seed = {seed}
acceptance = 0.05
{extra}
[conditions]
"sea.hs" = {hs}
"""


@pytest.fixture
def study_file(tmp_path):
    def make(name="t", duration="6 s", realisations=3, seed=1, hs='["3 m", "6 m"]', extra="", file="study.toml"):
        path = tmp_path / file
        text = SHORT.format(
            common=COMMON, name=name, duration=duration, realisations=realisations, seed=seed, hs=hs, extra=extra
        )
        path.write_text(text)
        return path

    return make
