"""Each realisation's sea seed, derived from the master seed, the condition and the realisation index.

``sea.seed`` of realisation ``i`` of a condition is the first 63 bits of the state of
``numpy.random.SeedSequence(master, spawn_key=(h, i))``, where ``h`` is the first 8 bytes (as an
integer) of the SHA-256 of the condition's canonical key (:func:`decktow.operability.spec.condition_key`:
the condition keys and their SI values). It depends on nothing else, so adding conditions or
realisations to a study, or running them in another order or on other workers, never changes the
seed, and so the numbers, of an existing realisation.

References
----------
NumPy, ``numpy.random.SeedSequence`` (O'Neill's seed_seq hashing): independent, reproducible streams
from a master entropy and a spawn key.
"""

from __future__ import annotations

import hashlib

import numpy as np

__all__ = ["condition_hash", "realisation_seed"]


def condition_hash(key: str) -> int:
    """A stable 64-bit integer of a condition's canonical key (SHA-256, first 8 bytes, big-endian)."""
    return int.from_bytes(hashlib.sha256(key.encode("utf-8")).digest()[:8], "big")


def realisation_seed(master: int, key: str, index: int) -> int:
    """``sea.seed`` (0 <= seed < 2**63) of realisation ``index`` of the condition with canonical ``key``."""
    ss = np.random.SeedSequence(int(master), spawn_key=(condition_hash(key), int(index)))
    return int(ss.generate_state(1, np.uint64)[0] >> np.uint64(1))
