"""Realisation seeds: stable, independent of the other conditions and of the number of realisations."""

import numpy as np

from decktow.operability.seeds import condition_hash, realisation_seed
from decktow.operability.spec import load_operability

STUDY = """
name = "seeds"
base = "three-winch-irregular"
realisations = 3
seed = 11
[conditions]
"sea.hs" = {hs}
"""


def test_seed_is_pinned_and_distinct():
    key = '[["sea.hs",3.0]]'
    assert condition_hash(key) == condition_hash(key)
    s = [realisation_seed(1, key, i) for i in range(50)]
    assert len(set(s)) == 50 and all(0 <= v < 2**63 for v in s)
    assert realisation_seed(2, key, 0) != s[0]
    assert realisation_seed(1, '[["sea.hs",4.0]]', 0) != s[0]
    # pinned: a change of the derivation would silently change every study's numbers
    ss = np.random.SeedSequence(1, spawn_key=(condition_hash(key), 0))
    assert s[0] == int(ss.generate_state(1, np.uint64)[0] >> np.uint64(1))
    assert s[0] == 4701543379249147411


def test_adding_conditions_keeps_seeds(tmp_path):
    a = tmp_path / "a.toml"
    a.write_text(STUDY.format(hs='["2 m", "3 m"]'))
    b = tmp_path / "b.toml"
    b.write_text(STUDY.format(hs='["300 cm", "1 m", "2.0 m", "5 m"]'))  # same conditions written otherwise
    sa = load_operability(a, compile_check=False)
    sb = load_operability(b, compile_check=False)
    keys_a = {c.si["sea.hs"]: c.key for c in sa.conditions}
    keys_b = {c.si["sea.hs"]: c.key for c in sb.conditions}
    assert keys_a[2.0] == keys_b[2.0] and keys_a[3.0] == keys_b[3.0]
    assert keys_a[3.0] == '[["sea.hs",3.0]]'
