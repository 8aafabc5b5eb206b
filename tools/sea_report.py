"""Regenerate the sea package's tables of docs/sea.md: ``python tools/sea_report.py [--doc docs/sea.md]``.

Each table sits between ``<!-- sea:NAME -->`` and ``<!-- /sea:NAME -->`` in the document and is
replaced in place; the prose around it is not touched. Tables: ``rao-verification`` (long-wave
limits of the packaged VERES data), ``parametric`` (the parametric RAO against VERES for the
S-175), ``synthesis`` (3-hour records against the spectral std and Tz). The ``model`` table, measured
on the kernel, is ``tools/validation_sea_model.py``'s, which also runs these three.
"""

from __future__ import annotations

import argparse
import functools
import math
import re
from pathlib import Path

import numpy as np

from decktow.sea.parametric import parametric_rao
from decktow.sea.rao import load_rao
from decktow.sea.spectra import jonswap
from decktow.sea.synthesis import motion_table, spectral_stats

S175_PARTICULARS = dict(length=175.0, beam=25.4, draught=9.5, block_coefficient=0.572, gm=0.98)


def _long_wave(beta, k):
    b = math.radians(beta)
    return np.array([-1j * math.cos(b), -1j * math.sin(b), 1.0, -1j * k * math.sin(b), 1j * k * math.cos(b), 0.0])


def rao_verification() -> str:
    rows = [
        "| ship | speed [m/s] | heave: max abs(H - 1) | surge, sway: max abs(H - limit) "
        "| pitch: max abs(H - i k cos b) / k | roll at b = 90: H / (-i k) | yaw: max abs(H) / k |",
        "|---|---|---|---|---|---|---|",
    ]
    for name in ("s175", "supply"):
        r = load_rao(name)
        k = r.omega[0] ** 2 / r.particulars["g_m_s2"]
        for si, u in enumerate(r.speed):
            dev = np.zeros(6)
            for hi, b in enumerate(r.heading):
                d = np.abs(r.values[si, hi, 0] - _long_wave(b, k))
                dev = np.maximum(dev, d)
            roll = r.values[si, int(np.flatnonzero(r.heading == 90.0)[0]), 0, 3] / (-1j * k)
            rows.append(
                f"| {name} | {u:.2f} | {dev[2]:.4f} | {max(dev[0], dev[1]):.4f} | {dev[4] / k:.3f} | "
                f"{roll.real:.3f} {roll.imag:+.3f}i | {dev[5] / k:.3f} |"
            )
    return "\n".join(rows)


PEAK_FROM = 0.3  # [rad/s]: below it every RAO is near its long-wave limit (heave 1), not a response peak


def _peak(omega, h):
    a = np.where(omega >= PEAK_FROM, np.abs(h), -1.0)
    i = int(np.argmax(a))
    return float(a[i]), float(omega[i])


def parametric_table() -> str:
    v = load_rao("s175")
    fine = np.linspace(0.05, 3.0, 2951)
    rows = [
        r"| heading | $U$ [m/s] | dof | VERES peak | at $\omega$ [rad/s] | parametric peak | at $\omega$ [rad/s] "
        "| ratio |",
        "|---|---|---|---|---|---|---|---|",
    ]
    units = {2: "m/m", 3: "rad/m", 4: "rad/m"}
    names = {2: "heave", 3: "roll", 4: "pitch"}
    for beta, label in ((180.0, "head (180)"), (90.0, "beam (90)")):
        for u in (0.0, float(v.speed[-1])):
            p = parametric_rao(**S175_PARTICULARS, speed=u, omega=fine)
            for d in (2, 4, 3):
                hv = v.at(beta, u)[:, d]
                hp = p.at(beta, u)[:, d]
                pv, wv = _peak(v.omega, hv)
                pp, wp = _peak(p.omega, hp)
                if pv < 1e-4 and pp < 1e-4:
                    rows.append(f"| {label} | {u:.2f} | {names[d]} | 0 (symmetry) | | 0 | | |")
                    continue
                if pp < 1e-9:
                    rows.append(
                        f"| {label} | {u:.2f} | {names[d]} [{units[d]}] | {pv:.4f} | {wv:.3f} | 0 (not modelled) | | |"
                    )
                    continue
                rows.append(
                    f"| {label} | {u:.2f} | {names[d]} [{units[d]}] | {pv:.4f} | {wv:.3f} | {pp:.4f} | {wp:.3f} | "
                    f"{pp / pv:.2f} |"
                )
    p = parametric_rao(**S175_PARTICULARS)
    note = (
        f"\nParametric inputs: L = 175 m, B = 25.4 m, T = 9.5 m, Cb = 0.572, GM = 0.98 m, roll period "
        f"{p.particulars['roll_period_s']:.2f} s (IMO estimate from GM), roll damping ratio 0.05 (the default, not "
        r"fitted). Peaks over $\omega \ge 0.3$ rad/s (below, every RAO is near its long-wave limit); VERES peaks "
        "at its 36 tabulated frequencies, the parametric ones on a 0.001 rad/s grid."
    )
    return "\n".join(rows) + "\n" + note


SYN_CASES = [
    ("supply", 150.0, 0.0, 0.0),
    ("supply", 90.0, 0.0, 0.0),
    ("supply", 120.0, 0.0, 2.0),
    ("s175", 150.0, 5.14444, 0.0),
    ("s175", 210.0, 7.71667, 4.0),
    ("s175", 240.0, 7.71667, 4.0),
    ("s175", 30.0, 10.28889, 0.0),
]


def _tz(x, dt):
    x = x - x.mean()
    up = np.count_nonzero((x[:-1] < 0) & (x[1:] >= 0))
    return (x.size - 1) * dt / up


def synthesis_table(seeds=(1, 2, 3)) -> str:
    sea = functools.partial(jonswap, hs=3.5, tp=9.0, gamma=3.3)
    rows = [
        "| ship | heading [deg] | U [m/s] | s | heave std | roll std | pitch std | heave Tz | roll Tz | pitch Tz |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    dt = 0.1
    n = int(3 * 3600 / dt) + 1
    for ship, beta, u, s in SYN_CASES:
        r = load_rao(ship)
        st = spectral_stats(sea, r, beta, u, s)
        dstd = {d: [] for d in ("heave", "roll", "pitch")}
        dtz = {d: [] for d in ("heave", "roll", "pitch")}
        for seed in seeds:
            T = motion_table(sea, r, heading=beta, speed=u, spreading=s, seed=seed, dt=dt, n=n)
            for col, d in ((2, "heave"), (3, "roll"), (4, "pitch")):
                dstd[d].append(T[:, col].std() / st[d]["std"] - 1.0)
                dtz[d].append(_tz(T[:, col], dt) / st[d]["tz"] - 1.0)

        def cell(vals, ref):
            worst = max(vals, key=abs)
            return f"{100 * worst:+.1f} %"

        cells = [cell(dstd[d], st[d]["std"]) for d in ("heave", "roll", "pitch")]
        cells += [cell(dtz[d], st[d]["tz"]) for d in ("heave", "roll", "pitch")]
        rows.append(f"| {ship} | {beta:g} | {u:.2f} | {s:g} | " + " | ".join(cells) + " |")
    note = (
        "\nJONSWAP $H_s$ = 3.5 m, $T_p$ = 9 s, $\\gamma$ = 3.3; 300 components; "
        f"3-hour records at $\\Delta t$ = {dt} s; each cell the largest deviation (record / spectral - 1) over seeds "
        f"{', '.join(map(str, seeds))}. Tz of the record by counting zero up-crossings."
    )
    return "\n".join(rows) + "\n" + note


TABLES = {"rao-verification": rao_verification, "parametric": parametric_table, "synthesis": synthesis_table}


def update(doc: Path, names=None) -> None:
    text = doc.read_text(encoding="utf-8")
    for name, fn in TABLES.items():
        if names and name not in names:
            continue
        pat = re.compile(rf"(<!-- sea:{name} -->\n)(?:.*?\n)?(<!-- /sea:{name} -->)", re.S)
        if not pat.search(text):
            raise SystemExit(f"{doc}: no <!-- sea:{name} --> ... <!-- /sea:{name} --> block")
        body = fn()
        text = pat.sub(lambda m, body=body: m.group(1) + body + "\n" + m.group(2), text)
    doc.write_text(text, encoding="utf-8")


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--doc", default="docs/sea.md")
    ap.add_argument("tables", nargs="*", choices=[*TABLES, []], help="only these tables")
    a = ap.parse_args(argv)
    update(Path(a.doc), a.tables or None)


if __name__ == "__main__":
    main()
