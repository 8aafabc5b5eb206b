"""The data of a report's top-view animation: body geometry, decimated poses, forces and flags.

Everything the page's script draws comes from here as one JSON object (inlined in the page). Body
geometry is in body axes relative to the CG (z from the CG, so a gear's wheel centre is at
``-cg_height`` plus its radius); the script turns it into deck axes with each frame's pose (CG
position and Cardan x-y-z angles relative to the deck, ``euler_angles``), the same rotation as
:func:`decktow.physics.frames.cardan_matrix`. The deck's edges are drawn when the scenario gives
``ship.deck_outline``. Without a scenario (a folder without scenario.toml)
the animation shows what the results alone give: the CG tracks and the deck.
"""

from __future__ import annotations

import json
import math

import numpy as np
import xarray as xr

__all__ = ["animation_data", "MAX_FRAMES", "MAX_PLOT_POINTS"]

MAX_FRAMES = 600  # frames of the animation: 45 s at 0.1 s; decimated from the output samples
MAX_PLOT_POINTS = 600
DECK_MARGIN_M = 3.0


def _r(values, digits: int = 3) -> list:
    """A float array as a rounded list (NaN -> None), for compact JSON."""
    a = np.round(np.asarray(values, dtype=float), digits)
    return [None if not math.isfinite(v) else float(v) for v in a.ravel()]


def _frames(n: int, max_frames: int = MAX_FRAMES) -> np.ndarray:
    """Sample indices of the frames: every k-th sample and always the last one (the stop of a run)."""
    if n == 0:
        return np.zeros(0, dtype=int)
    step = max(1, math.ceil(n / max_frames))
    idx = np.arange(0, n, step)
    if idx[-1] != n - 1:
        idx = np.append(idx, n - 1)
    return idx


def _flags(values: np.ndarray, idx: np.ndarray) -> str:
    """A 0/1 flag per frame as a string of '0'/'1': a frame is flagged when any sample since the
    previous frame was (a short sideslip between two frames is not lost)."""
    v = np.nan_to_num(np.asarray(values, dtype=float)) > 0.5
    starts = np.concatenate([[0], idx[:-1] + 1]) if len(idx) else idx
    out = [bool(v[s : e + 1].any()) for s, e in zip(starts, idx, strict=True)]
    return "".join("1" if f else "0" for f in out)


def _peaks(values, idx: np.ndarray) -> np.ndarray:
    """One value per frame: the sample of largest magnitude since the previous frame, so that a short
    peak (a rope's snatch at the start) is not lost by the decimation."""
    v = np.asarray(values, dtype=float)
    starts = np.concatenate([[0], idx[:-1] + 1]) if len(idx) else idx
    out = np.empty(len(idx))
    for k, (s, e) in enumerate(zip(starts, idx, strict=True)):
        w = v[s : e + 1]
        finite = np.isfinite(w)
        out[k] = w[finite][np.argmax(np.abs(w[finite]))] if finite.any() else np.nan
    return out


def _hull(points: list[tuple[float, float]]) -> list[tuple[float, float]]:
    """Convex hull (Andrew's monotone chain), counter-clockwise."""
    pts = sorted(set(points))
    if len(pts) <= 2:
        return pts

    def cross(o, a, b):
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])

    lower, upper = [], []
    for p in pts:
        while len(lower) >= 2 and cross(lower[-2], lower[-1], p) <= 0:
            lower.pop()
        lower.append(p)
    for p in reversed(pts):
        while len(upper) >= 2 and cross(upper[-2], upper[-1], p) <= 0:
            upper.pop()
        upper.append(p)
    return lower[:-1] + upper[:-1]


def _deck_plan(ds, scenario) -> list | None:
    """The deck's edges to draw: the scenario's ``ship.deck_outline``, else the plan the run was checked
    against (the ``deck_plan`` attribute: the hull between perpendiculars, from the RAO's particulars);
    None when neither is known (the papers' ships)."""
    if scenario is not None and scenario.ship.deck_outline:
        return [list(q) for q in scenario.ship.deck_outline]
    if ds.attrs.get("deck_plan"):
        return [list(q) for q in json.loads(ds.attrs["deck_plan"])]
    return None


def _outline(body) -> list[list[float]]:
    """The body's footprint in body axes [m]: the hull of its wheels (with their radius fore and aft)
    and its hard points. The scenarios give no fuselage shape; this is the outline they imply."""
    pts = []
    for g in body.gears:
        x, y = g.position
        r = g.tire.radius
        pts += [(x - r, y), (x + r, y)]
    for h in body.resolved_hard_points():
        pts.append((h.position[0], h.position[1]))
    hull = _hull(pts)
    return [[round(x, 3), round(y, 3), round(-body.cg_height, 3)] for x, y in hull]


def _pose(ds: xr.Dataset, b: int, name: str, idx: np.ndarray):
    """Per frame [x, y, z, roll, pitch, yaw] (m, rad) of body ``b`` (0: the aircraft)."""
    if b == 0:
        pos, ang = ds.get("cg_position"), ds.get("euler_angles")
    else:
        pos = ds["tractor_position"].sel(tractor=name) if "tractor_position" in ds else None
        ang = ds["tractor_euler_angles"].sel(tractor=name) if "tractor_euler_angles" in ds else None
    if pos is None:
        return None
    p = np.asarray(pos.transpose("time", "axis").values, dtype=float)[idx]
    a = np.zeros_like(p) if ang is None else np.radians(np.asarray(ang.transpose("time", "axis").values))[idx]
    return np.column_stack([p, a])


def _bezier(points: list[list[float]], n: int = 120) -> list[list[float]]:
    """Points on the Bezier curve of ``points`` (any degree, de Casteljau)."""
    p = np.asarray(points, dtype=float)
    out = []
    for s in np.linspace(0.0, 1.0, n):
        q = p.copy()
        while len(q) > 1:
            q = (1 - s) * q[:-1] + s * q[1:]
        out.append([round(float(q[0, 0]), 3), round(float(q[0, 1]), 3)])
    return out


def _series(ds: xr.Dataset, idx: np.ndarray) -> list[dict]:
    """The small time-series plots beside the animation (each with a cursor): the traction force, the
    aircraft tires' lateral force, the stability margin and the deck's roll and pitch."""
    plots = []

    def add(title, unit, lines, limit=None):
        lines = [(lab, v) for lab, v in lines if v is not None]
        if lines:
            plots.append(
                {
                    "title": title,
                    "unit": unit,
                    "lines": [{"label": lab, "y": _r(_peaks(v, idx), 2)} for lab, v in lines],
                    "limit": limit,
                }
            )

    limits = _limits(ds)
    k = 1e-3
    if "rope_tension" in ds:
        rt = ds["rope_tension"]
        lim = limits.get("rope_safe_working_load")
        add(
            "rope tension",
            "kN",
            [(str(w), k * rt.sel(winch=w).values) for w in rt["winch"].values],
            None if lim is None else k * lim,
        )
    if "towbar_force" in ds:
        tb = ds["towbar_force"]
        lim = limits.get("towbar_tension")
        add(
            "tow-bar axial force (tension +)",
            "kN",
            [(str(b), k * tb.sel(tow_bar=b, component="axial").values) for b in tb["tow_bar"].values],
            None if lim is None else k * lim,
        )
    if "tie_down_tension" in ds:
        td = ds["tie_down_tension"]
        add("tie-down tension", "kN", [(str(c), k * td.sel(tie_down=c).values) for c in td["tie_down"].values])
    if "tire_force" in ds:
        tf = ds["tire_force"].sel(direction="lateral")
        bodies = [str(b) for b in ds["tire_body"].values] if "tire_body" in ds.coords else None
        tires = [str(t) for t in tf["tire"].values]
        if bodies:
            tires = [t for t, b in zip(tires, bodies, strict=True) if b == bodies[0]]
        add("aircraft tire lateral force", "kN", [(t, k * tf.sel(tire=t).values) for t in tires])
    if "stability_margin" in ds:
        sm = ds["stability_margin"]
        b0 = sm["body"].values[0]
        add(
            "stability margin (0: tip-over onset)",
            "kN m",
            [(str(b), k * sm.sel(body=b).values) for b in sm["body"].values if b == b0 or len(sm["body"]) < 3],
            None if limits.get("min_stability_margin") is None else k * limits["min_stability_margin"],
        )
    if "deck_rotation" in ds:
        dm = ds["deck_rotation"]
        add("deck roll and pitch", "deg", [(d, dm.sel(rotation=d).values) for d in ("roll", "pitch")])
    return plots


def _limits(ds: xr.Dataset) -> dict:
    """The run's resolved limits (attribute ``limits``), {} when it has none or they cannot be read."""
    try:
        return json.loads(ds.attrs.get("limits", "{}"))
    except (TypeError, ValueError):
        return {}


def _element(ds: xr.Dataset, output: str | None, dim: str, name: str, select: tuple = ()):
    """The samples of element ``name`` of ``output`` at ``select``'s components; None when the run lacks it."""
    if output is None or output not in ds or name not in ds[output].coords.get(dim, xr.DataArray([])).values:
        return None
    return np.asarray(ds[output].sel({dim: name, **dict(select)}).values, dtype=float)


def _primitives(ds: xr.Dataset, scenario, idx: np.ndarray, data: dict, xs: list, ys: list) -> None:
    """What the element blocks draw (their ``DRAW``): links coloured by their force, points by their
    flags, paths, areas (deck surface zones); bodies by their index in ``data["bodies"]`` (the scenario's order)."""
    from ..elements import BLOCKS

    n, index = ds.sizes.get("time", 0), {nm: i for i, nm in enumerate(b.name for b in scenario.bodies)}
    keys, force_max = [], 0.0
    for blk in BLOCKS:
        dim = {o.name: o.dim for o in blk.OUTPUTS}  # each output's element dimension
        for d in getattr(blk, "DRAW", ()):
            keys += [d.limit] if d.limit else []
            for item in d.geometry(scenario):
                entry = {"group": d.group, **item}
                if d.kind == "area":  # a deck-fixed polygon (a deck surface zone): drawn, and the view holds it
                    data["areas"].append({**entry, "polygon": [_r(q) for q in item["polygon"]]})
                    xs += [q[0] for q in item["polygon"]]
                    ys += [q[1] for q in item["polygon"]]
                    continue
                if d.kind == "path":
                    data["paths"].append({"body": item["body"], "points": _bezier(item["points"])})
                    continue
                entry["body"] = index[item["body"]]
                if d.kind == "point":
                    entry["at"] = [round(float(v), 3) for v in item["at"]]
                    flags = {role: _element(ds, out, dim[out], item["name"]) for out, role in d.flags}
                    entry["flags"] = {role: _flags(v, idx) for role, v in flags.items() if v is not None}
                    data["points"].append(entry)
                    continue
                f = _element(ds, d.force, dim.get(d.force), item["name"], d.select)
                f = np.zeros(n) if f is None else f
                force_max = max(force_max, float(np.nanmax(np.abs(f))) if n else 0.0)
                entry.update(att=_r(item["att"]), f=_r(_peaks(f, idx) if d.peaks else f[idx], 0))
                if d.kind == "deck_link":
                    entry["deck"] = _r(item["deck"])
                    xs.append(item["deck"][0])
                    ys.append(item["deck"][1])
                else:
                    entry.update({"from": index[item["from"]], "from_att": _r(item["from_att"])})
                data["links"].append({"kind": "deck" if d.kind == "deck_link" else "body", **entry})
    limits = _limits(ds)
    data["force_max"] = force_max
    data["force_limit"] = next((limits[k] for k in keys if limits.get(k)), None)


#: the actions after which a link element is gone (a rope or tow bar that parts, a chain let go) or there
_GONE = {"break": None, "release": "tie_downs"}  # action -> the one table it applies to (None: every table)


def _events(ds: xr.Dataset, data: dict) -> None:
    """The run's events (:func:`decktow.analysis.arrays.run_events`) into ``data["events"]``, each with the
    first frame at or after it; a link that parts (a rope's or tow bar's ``break``, a chain's ``release``)
    gets ``until`` (not drawn from that frame on), one hooked on by ``attach`` gets ``since`` (drawn from
    that frame on); a tractor that stops gets ``stop`` (its frame) and ``stop_label``. The ship's manoeuvres
    (:func:`decktow.analysis.arrays.run_manoeuvres`) join them at their start, with ``kind`` "manoeuvre" and
    their own ``color``."""
    from ..analysis.arrays import run_events

    t = np.asarray(data["t"], dtype=float)
    links = {f"{ln['group']}.{ln['name']}": ln for ln in data["links"]}
    bodies = {b["name"]: b for b in data["bodies"]}
    for e in run_events(ds):
        frame = int(np.searchsorted(t, e["time_s"] - 1e-9)) if t.size else 0
        entry = {k: e.get(k) for k in ("name", "element", "action", "time_s", "label")} | {"frame": frame}
        data["events"].append(entry)
        element, action = str(e.get("element", "")), e.get("action")
        table, _, label = element.partition(".")
        link = links.get(element)
        if link is not None and action in _GONE and _GONE[action] in (None, table):
            link["until"] = min(link.get("until", frame), frame)
        elif link is not None and action == "attach":
            link["since"] = frame
        elif table == "tractors" and action == "stop" and label in bodies:
            bodies[label].setdefault("stop", frame)
            bodies[label].setdefault("stop_label", f"emergency stop at {e['time_s']:.2f} s")
    from ..analysis.arrays import run_manoeuvres

    for m in run_manoeuvres(ds):  # the ship's turn, marked apart from the events (purple, not red)
        frame = int(np.searchsorted(t, m["start_s"] - 1e-9)) if t.size else 0
        entry = {"name": m["name"], "element": "ship", "action": "manoeuvre", "time_s": m["start_s"]}
        data["events"].append(entry | {"label": m["label"], "frame": frame, "kind": "manoeuvre", "color": "#7048e8"})
    data["events"].sort(key=lambda e: e["time_s"])


def animation_data(ds: xr.Dataset, scenario=None, summary: dict | None = None) -> dict:
    """The JSON-able data of the top-view animation of one run.

    Parameters
    ----------
    ds : xarray.Dataset
        The run's results (``results.nc``).
    scenario : decktow.scenario.schema.Scenario, optional
        The resolved scenario (``scenario.toml``): body geometry and what each element block draws
        (its ``DRAW``: ropes, chains, tow bars, tires, paths). Without it only the CG tracks are drawn.
    summary : dict, optional
        ``summary.json``: the status and final time of a run that stopped.
    """
    n = ds.sizes.get("time", 0)
    idx = _frames(n)
    t = np.asarray(ds["time"].values, dtype=float)
    summary = summary or {}
    status = str(summary.get("status", ds.attrs.get("run_status", ds.attrs.get("status", "complete"))))
    complete = bool(summary.get("complete", int(ds.attrs.get("complete", 1))))
    data: dict = {
        "t": _r(t[idx], 3),
        "final_time": float(t[-1]) if n else 0.0,
        "complete": complete,
        "status": status if not complete else "complete",
        "message": "" if complete else str(ds.attrs.get("status", status)),
        "bodies": [],
        "links": [],  # deck-to-body ("deck") and body-to-body ("body") links
        "points": [],
        "paths": [],
        "areas": [],  # deck-fixed polygons (deck surface zones): {group, name, polygon, label}
        "deck_outline": None,  # [[x, y], ...] in deck axes [m]: ship.deck_outline, or the hull's plan
        "plots": _series(ds, idx),
        "output_step": float(t[1] - t[0]) if n > 1 else 0.0,
        "frame_step": float(t[idx[1]] - t[idx[0]]) if len(idx) > 1 else 0.0,
        "force_max": 0.0,
        "force_limit": None,
        # [{name, element, action, time_s, label, frame}, a manoeuvre also kind and color]: the plots' marks,
        # the clock's list
        "events": [],
    }
    bodies = scenario.bodies if scenario is not None else None
    tractors = [str(x) for x in ds["tractor"].values] if "tractor" in ds.coords else []
    names = [b.name for b in bodies] if bodies else ["aircraft", *tractors]
    xs, ys = [], []
    for b, name in enumerate(names):
        pose = _pose(ds, b, name, idx)
        if pose is None:
            continue
        entry = {"name": name, "kind": "aircraft" if b == 0 else "tractor", "pose": [_r(p, 4) for p in pose.T]}
        radius = 1.0
        if bodies is not None:
            entry["outline"] = _outline(bodies[b])
            radius = max(math.hypot(p[0], p[1]) for p in entry["outline"])
        xs += [float(np.nanmin(pose[:, 0])) - radius, float(np.nanmax(pose[:, 0])) + radius]
        ys += [float(np.nanmin(pose[:, 1])) - radius, float(np.nanmax(pose[:, 1])) + radius]
        data["bodies"].append(entry)
    if scenario is not None:
        _primitives(ds, scenario, idx, data, xs, ys)
    _events(ds, data)
    plan = _deck_plan(ds, scenario)
    if plan:  # the deck's edges (ship.deck_outline, else the hull's plan): drawn, and the view holds them
        data["deck_outline"] = [_r(q) for q in plan]
        data["deck_outline_source"] = str(ds.attrs.get("deck_plan_source", "ship.deck_outline"))
        xs += [q[0] for q in plan]
        ys += [q[1] for q in plan]
    if not xs:
        xs, ys = [-10.0, 10.0], [-10.0, 10.0]
    m = DECK_MARGIN_M
    data["deck"] = {
        "xmin": math.floor(min(xs) - m),
        "xmax": math.ceil(max(xs) + m),
        "ymin": math.floor(min(ys) - m),
        "ymax": math.ceil(max(ys) + m),
    }
    return data
