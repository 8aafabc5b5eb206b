"""Running both engines on one scenario and comparing them: rows, the csv, the figures, the markdown.

:func:`run_mujoco` integrates the scenario in MuJoCo (RK4, the forces of :mod:`.plant` in every stage)
from decktow's own initial state; :func:`compare` runs decktow and MuJoCo and gives one row per compared
quantity and element; :func:`validate` writes ``validation.csv`` and the overlay figures into an output
folder; :func:`markdown` is the section of docs/validation.md.
"""

from __future__ import annotations

import json
import math
import time as _time
from pathlib import Path

import numpy as np
import xarray as xr

from ...io import atomic_path, atomic_write_text
from .events import TimedEvents
from .mjcf import aux_states, build_mjcf, require_modelled
from .plant import ELEMENT_TWINS, Plant

EXTREME_TARGET = 0.01  # relative difference on every compared extreme
NRMS_TARGET = 0.02  # RMS(difference) / range(decktow) on every compared time history
FINE_FACTOR = 4  # the second MuJoCo run uses time_step / FINE_FACTOR
CG_DISPLACEMENT_FLOOR = 1e-3  # [m] scale of a CG displacement axis that hardly moves


def _initial_mujoco_state(mujoco, m, d, sc, model):
    """Copy decktow's y0 into qpos / qvel / act by decktow's state names.

    decktow's body state is (r, q, v, omega): r and v in frame components, q (w, x, y, z) body -> frame,
    omega in body axes (physics/body.BODY_STATES; system.rhs integrates ``dq = 1/2 q (0, omega)`` and
    ``dv/dt = R a_b``). MuJoCo's free joint has qpos = (position, quaternion w x y z body -> world) and
    qvel = (linear velocity in the world frame, angular velocity in the body frame), checked by
    :func:`mujoco_self_check`: the same numbers. Gear: strut compression / rate -> slide qpos / qvel; tire
    deflections, spin, winch, drive and path states -> act.
    """
    y0 = np.asarray(model.y0)
    idx = {name: i for i, name in enumerate(model.state_names)}
    OJ = mujoco.mjtObj.mjOBJ_JOINT
    for b in sc.bodies:
        j = mujoco.mj_name2id(m, OJ, b.name)
        qa, va = m.jnt_qposadr[j], m.jnt_dofadr[j]
        s = idx[f"{b.name}.x"]
        d.qpos[qa : qa + 7] = y0[s : s + 7]
        d.qvel[va : va + 6] = y0[s + 7 : s + 13]
        for g in b.gears:
            jg = mujoco.mj_name2id(m, OJ, f"strut:{g.name}")
            d.qpos[m.jnt_qposadr[jg]] = y0[idx[f"{g.name}.strut_compression"]]
            d.qvel[m.jnt_dofadr[jg]] = y0[idx[f"{g.name}.strut_rate"]]
    for i, name in enumerate(aux_states(sc)):
        d.act[m.actuator_actadr[i]] = y0[idx[name]]
    d.time = 0.0


def _with_duration(sc, duration):
    """The scenario with another duration, validated again by the schema (its rules hold: a whole
    number of output steps, traction_start before the end...). A ``steady_start`` at or after the new
    end is dropped to its default (the midpoint): the comparison does not use it."""
    if duration is None:
        return sc
    data = sc.model_dump()
    data["duration"] = float(duration)
    if data.get("steady_start") is not None and data["steady_start"] >= data["duration"]:
        data["steady_start"] = None
    return type(sc).model_validate(data)


def run_mujoco(scenario, duration: float | None = None, time_step: float | None = None) -> xr.Dataset:
    """Integrate the scenario in MuJoCo (RK4); outputs on decktow's output time grid.

    Parameters
    ----------
    scenario : Scenario or str
        A Scenario or a preset name / TOML path.
    duration : float, optional
        [s]; default the scenario's.
    time_step : float, optional
        MuJoCo's ``opt.timestep`` [s]; default the scenario's ``time_step``. It must divide the output
        step: the output samples are the states at t = i * output_step.

    Returns
    -------
    xarray.Dataset
        ``rope_tension(time, winch)``, ``tire_force(time, tire, direction)``, ``gear_force(time, gear)``,
        ``cg_position(time, axis)`` (aircraft CG in deck axes from the deck origin),
        ``towbar_force(time, component)`` (one tow bar) and each element twin's outputs
        (``ElementTwin.dataset``: ``tie_down_tension(time, tie_down)``, ``tie_down_length``,
        ``tie_down_slack``), with decktow's names and meanings; attributes ``wall_time_s`` and ``events``
        (the timed events as applied, JSON ``[{name, element, action, trigger, time_s}]`` as decktow's).
    """
    import mujoco

    from ...model.compile import compile_model
    from ...scenario.load import load_scenario

    sc = _with_duration(load_scenario(scenario), duration)
    model = compile_model(sc)  # decktow's y0 and its time grid (the model arrays are not used)
    dt = sc.time_step if time_step is None else float(time_step)
    out_dt = model.stride * model.dt
    stride = int(round(out_dt / dt))
    if abs(stride * dt - out_dt) > 1e-9 * out_dt:
        raise ValueError(f"time_step {dt} s does not divide the output step {out_dt} s")
    nsteps = int(round(sc.duration / dt))
    m = mujoco.MjModel.from_xml_string(build_mjcf(sc, dt))
    m.opt.integrator = mujoco.mjtIntegrator.mjINT_RK4
    m.opt.timestep = dt
    d = mujoco.MjData(m)
    _initial_mujoco_state(mujoco, m, d, sc, model)
    plant = Plant(mujoco, m, sc, model, dt)
    events = TimedEvents(mujoco, m, plant, sc, dt)
    deck_mocap = m.body_mocapid[mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, "deck")]
    quat = np.zeros(4)
    t0 = _time.perf_counter()
    complete = True
    try:
        mujoco.set_mjcb_passive(plant.passive)
        mujoco.set_mjcb_act_dyn(plant.act_dyn)
        for step in range(nsteps + 1):
            d.time = step * dt  # the same time grid as decktow's rk4 (t0 + step dt), no accumulated sum
            events.apply_due(step, d)  # before the step's first stage, as decktow between its spans
            Rs, O, _, _ = plant.ship_at(d.time)  # deck display only
            mujoco.mju_mat2Quat(quat, np.asarray(Rs))
            d.mocap_pos[deck_mocap] = O
            d.mocap_quat[deck_mocap] = quat
            plant.record = step % stride == 0
            if step == nsteps:
                mujoco.mj_forward(m, d)
                break
            mujoco.mj_step(m, d)
            if not (np.all(np.isfinite(d.qpos)) and np.all(np.isfinite(d.act))) or d.time < step * dt:
                complete = False
                break
    finally:
        mujoco.set_mjcb_passive(None)
        mujoco.set_mjcb_act_dyn(None)
    wall = _time.perf_counter() - t0
    ds = _dataset(sc, model, plant, complete, wall, dt)
    ds.attrs["events"] = json.dumps(events.applied)  # as decktow's results.nc attribute
    return ds


def _tire_name(gear_name: str) -> str:
    return gear_name.replace("gear", "tire", 1) if "gear" in gear_name else f"tire_{gear_name}"


def _dataset(sc, model, plant, complete, wall, dt) -> xr.Dataset:
    rec = plant.rec
    time = np.round(np.array([r["t"] for r in rec]), 9)
    dv = {}
    coords = {
        "time": ("time", time, {"units": "s"}),
        "gear": plant.gear_names,
        "tire": [_tire_name(g) for g in plant.gear_names],
        "direction": ["longitudinal", "lateral", "vertical"],
        "axis": ["x", "y", "z"],
    }
    if plant.winches:
        coords["winch"] = [w.name for w in sc.winches]
        dv["rope_tension"] = (("time", "winch"), np.array([r["tension"] for r in rec]), {"units": "N"})
    dv["tire_force"] = (("time", "tire", "direction"), np.array([r["tire"] for r in rec]), {"units": "N"})
    dv["gear_force"] = (("time", "gear"), np.array([r["gear"] for r in rec]), {"units": "N"})
    dv["cg_position"] = (("time", "axis"), np.array([r["cg"][0] for r in rec]), {"units": "m"})
    if plant.bars:
        coords["component"] = ["longitudinal", "lateral", "axial"]
        dv["towbar_force"] = (("time", "component"), np.array([r["towbar"][0] for r in rec]), {"units": "N"})
    for twin in ELEMENT_TWINS:
        if plant.elements[twin.TABLE]:
            more_coords, more = twin.dataset(sc, [r["elements"][twin.TABLE] for r in rec])
            coords.update(more_coords)
            dv.update(more)
    if plant.drives:
        dv["drive_force"] = (("time",), np.array([r["drive"][0] for r in rec]), {"units": "N"})
    return xr.Dataset(
        dv,
        coords=coords,
        attrs={
            "wall_time_s": wall,
            "complete": int(complete),
            "time_step_s": dt,
            "tendon_check_N": plant.tendon_check,
            "scenario_name": sc.name,
        },
    )


def _quantities(sc):
    """(quantity, variable, selection dims, elements, kind) of the compared quantities."""
    q = []
    speed = [w.name for w in sc.winches if w.control.mode == "speed"]
    if speed:
        q.append(("max_rope_tension", "rope_tension", "winch", speed, "max"))
    if sc.tow_bars:
        q.append(("max_abs_towbar_axial_force", "towbar_force", "component", ["axial"], "maxabs"))
    tires = [_tire_name(g.name) for b in sc.bodies for g in b.gears]
    gears = [g.name for b in sc.bodies for g in b.gears]
    q.append(("lateral_tire_force_range", "tire_force", "tire", tires, "range"))
    braked = _braked_tires(sc)
    if braked:
        q.append(("longitudinal_tire_force_range", "tire_force_longitudinal", "tire", braked, "range"))
    q.append(("gear_force_range", "gear_force", "gear", gears, "range"))
    q += [row for twin in ELEMENT_TWINS if getattr(sc, twin.TABLE) for row in twin.compared(sc)]
    q.append(("cg_displacement", "cg_position", "axis", ["x", "y", "z"], "displacement"))
    return q


def _compared_elements(ds, sc):
    """decktow's Dataset narrowed to the elements the MuJoCo model records one of: its first tow bar
    (decktow's ``towbar_force`` is (time, tow_bar, component), MuJoCo's record (time, component))."""
    if sc.tow_bars:
        ds = ds.sel(tow_bar=sc.tow_bars[0].name, drop=True)
    return ds


def _braked_tires(sc):
    """The tires of the braked gears: their longitudinal force carries the brake (a free wheel's hardly any)."""
    return [_tire_name(g.name) for b in sc.bodies for g in b.gears if g.brake]


def _series(ds, var, dim, el):
    if var == "tire_force_longitudinal":
        return np.asarray(ds["tire_force"].sel({dim: el, "direction": "longitudinal"}).values, float)
    da = ds[var].sel({dim: el})
    if var == "tire_force":
        da = da.sel(direction="lateral")
    return np.asarray(da.values, float)


def _history_names(sc):
    h = []
    if sc.winches:
        h.append(("rope_tension_history", "rope_tension", "winch", [w.name for w in sc.winches]))
    if sc.tow_bars:
        h.append(("towbar_force_history", "towbar_force", "component", ["longitudinal", "lateral", "axial"]))
    h.append(
        ("lateral_tire_force_history", "tire_force", "tire", [_tire_name(g.name) for b in sc.bodies for g in b.gears])
    )
    if _braked_tires(sc):
        h.append(("longitudinal_tire_force_history", "tire_force_longitudinal", "tire", _braked_tires(sc)))
    h.append(("gear_force_history", "gear_force", "gear", [g.name for b in sc.bodies for g in b.gears]))
    h += [row for twin in ELEMENT_TWINS if getattr(sc, twin.TABLE) for row in twin.histories(sc)]
    h.append(("cg_position_history", "cg_position", "axis", ["x", "y", "z"]))
    return h


def _extreme(x, kind):
    if kind == "max":
        return float(np.max(x))
    if kind == "maxabs":
        return float(np.max(np.abs(x)))
    if kind == "range":
        return float(np.max(x) - np.min(x))
    return float(x[-1] - x[0])


def _nrms(a, ref):
    """RMS(a - ref) / range(ref); 0 if both are identical constants."""
    rng = float(np.max(ref) - np.min(ref))
    rms = float(np.sqrt(np.mean((a - ref) ** 2)))
    if rng == 0.0:
        return 0.0 if rms == 0.0 else math.inf
    return rms / rng


def _run_both(sc, fine, _runs):
    """decktow's run (narrowed to the compared elements), MuJoCo's at dt and (if ``fine``) at dt / 4, on
    their common output samples, and whether each run reached the end."""
    from ...simulate import simulate

    res = simulate(sc)
    dt_ds = _compared_elements(res.data, sc)
    mj = run_mujoco(sc)
    mjf = run_mujoco(sc, time_step=sc.time_step / FINE_FACTOR) if fine else None
    if _runs is not None:
        _runs.update(
            decktow=dt_ds,
            mujoco=mj,
            mujoco_fine=mjf,
            wall={
                "decktow": res.wall_time_s,
                "mujoco": mj.attrs["wall_time_s"],
                "mujoco_fine": mjf.attrs["wall_time_s"] if fine else None,
            },
        )
    complete = {"decktow": bool(res.complete), "mujoco": bool(mj.attrs["complete"])}
    if fine:
        complete["mujoco_fine"] = bool(mjf.attrs["complete"])
    n = min(dt_ds.sizes["time"], mj.sizes["time"])
    if not np.allclose(dt_ds.time.values[:n], mj.time.values[:n], atol=1e-9):
        raise RuntimeError("decktow and MuJoCo output grids differ")
    dt_ds, mj = dt_ds.isel(time=slice(0, n)), mj.isel(time=slice(0, n))
    if mjf is not None:
        mjf = mjf.isel(time=slice(0, n))
    return dt_ds, mj, mjf, complete


def _row(scenario, quantity, element, a, b, rel, target, fine_val, fine_diff, unit, passed=None) -> dict:
    return dict(
        scenario=scenario,
        quantity=quantity,
        element=element,
        decktow=a,
        mujoco=b,
        relative_difference=rel,
        target=target,
        **{"pass": bool(rel <= target) if passed is None else passed},
        mujoco_fine=fine_val,
        fine_difference=fine_diff,
        unit=unit,
    )


def _extreme_rows(sc, dt_ds, mj, mjf) -> list[dict]:
    """The rows of the compared extremes (and the per-axis CG displacement)."""
    rows, fine = [], mjf is not None
    for quantity, var, dim, elements, kind in _quantities(sc):
        unit = "m" if var == "cg_position" else "N"
        if kind == "displacement":
            ref = np.array([_extreme(_series(dt_ds, var, dim, e), kind) for e in elements])
            got = np.array([_extreme(_series(mj, var, dim, e), kind) for e in elements])
            fin = np.array([_extreme(_series(mjf, var, dim, e), kind) for e in elements]) if fine else None
            for i, e in enumerate(elements):
                norm = max(abs(ref[i]), CG_DISPLACEMENT_FLOOR)  # per axis; a ~zero axis on a 1 mm scale
                rows.append(
                    _row(
                        sc.name,
                        quantity,
                        e,
                        ref[i],
                        got[i],
                        abs(got[i] - ref[i]) / norm,
                        EXTREME_TARGET,
                        None if fin is None else fin[i],
                        None if fin is None else abs(got[i] - fin[i]) / norm,
                        unit,
                    )
                )
            continue
        for e in elements:
            a = _extreme(_series(dt_ds, var, dim, e), kind)
            b = _extreme(_series(mj, var, dim, e), kind)
            f = _extreme(_series(mjf, var, dim, e), kind) if fine else None
            scale = abs(a) if a != 0.0 else 1.0
            rows.append(
                _row(
                    sc.name,
                    quantity,
                    e,
                    a,
                    b,
                    abs(b - a) / scale,
                    EXTREME_TARGET,
                    f,
                    None if f is None else abs(b - f) / scale,
                    unit,
                )
            )
    return rows


def _history_rows(sc, dt_ds, mj, mjf) -> list[dict]:
    """The rows of the compared time histories (normalised RMS difference)."""
    rows = []
    for quantity, var, dim, elements in _history_names(sc):
        unit = "m" if var == "cg_position" else "N"
        for e in elements:
            a, b = _series(dt_ds, var, dim, e), _series(mj, var, dim, e)
            f = _series(mjf, var, dim, e) if mjf is not None else None
            rng = float(np.max(a) - np.min(a))
            fdiff = None
            if f is not None:
                fdiff = float(np.sqrt(np.mean((b - f) ** 2))) / rng if rng > 0 else 0.0
            rows.append(
                _row(
                    sc.name,
                    quantity,
                    e,
                    rng,
                    float(np.max(b) - np.min(b)),
                    _nrms(b, a),
                    NRMS_TARGET,
                    None if f is None else float(np.max(f) - np.min(f)),
                    fdiff,
                    unit,
                )
            )
    return rows


def compare(scenario, duration: float | None = None, fine: bool = True, _runs: dict | None = None) -> list[dict]:
    """Run decktow and MuJoCo (at the scenario's time step, and at time_step / 4 if ``fine``) and compare.

    Rows: ``scenario, quantity, element, decktow, mujoco, relative_difference, target, pass`` and, for
    information, ``mujoco_fine`` (the dt/4 MuJoCo value) and ``fine_difference`` (MuJoCo dt against
    dt/4, on the same measure: MuJoCo's own discretisation error), ``unit``.

    - extremes (``max_rope_tension`` of the speed-controlled winch, ``max_abs_towbar_axial_force``,
      ``max_tie_down_tension`` per chain, ``lateral_tire_force_range``, ``longitudinal_tire_force_range``
      of the braked tires and ``gear_force_range`` = max - min over the run, per element):
      relative difference ``|mujoco - decktow| / |decktow|``, target 1 %;
    - ``cg_displacement`` (last minus first aircraft CG position in deck axes, per axis): relative
      difference per axis ``|d_mj - d_dt|_i / max(|d_dt,i|, 1 mm)`` (an axis that hardly moves is
      judged on a 1 mm scale, ``CG_DISPLACEMENT_FLOOR``), target 1 %;
    - ``run_complete`` per side (decktow, MuJoCo, MuJoCo dt/4): a run that stopped early fails.
    - ``*_history``: the time histories, normalised RMS difference ``RMS(mujoco - decktow) /
      (max - min of decktow)``; the decktow and mujoco columns hold each side's range; target 2 %.
    """
    from ...scenario.load import load_scenario

    sc = _with_duration(load_scenario(scenario), duration)
    require_modelled(sc)  # before either side runs
    dt_ds, mj, mjf, complete = _run_both(sc, fine, _runs)
    # a run that stopped early is a failed comparison, whatever its shorter common part shows
    rows = [
        _row(
            sc.name,
            "run_complete",
            side,
            float(complete["decktow"]),
            float(ok),
            0.0 if ok else 1.0,
            0.0,
            None,
            None,
            "-",
            ok,
        )
        for side, ok in complete.items()
    ]
    return rows + _extreme_rows(sc, dt_ds, mj, mjf) + _history_rows(sc, dt_ds, mj, mjf)


COLUMNS = [
    "scenario",
    "quantity",
    "element",
    "decktow",
    "mujoco",
    "relative_difference",
    "target",
    "pass",
    "mujoco_fine",
    "fine_difference",
    "unit",
]


def _csv(rows) -> str:
    import csv
    import io

    buf = io.StringIO()
    w = csv.DictWriter(buf, fieldnames=COLUMNS, lineterminator="\n")
    w.writeheader()
    for r in rows:
        w.writerow(
            {k: ("" if r.get(k) is None else (f"{r[k]:.10g}" if isinstance(r[k], float) else r[k])) for k in COLUMNS}
        )
    return buf.getvalue()


def _figures(sc, runs, rows, fig_dir: Path) -> list[Path]:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from ...plots.figures import mark_events

    fig_dir.mkdir(parents=True, exist_ok=True)
    written = []
    dt_ds, mj, mjf = runs["decktow"], runs["mujoco"], runs["mujoco_fine"]
    n = min(dt_ds.sizes["time"], mj.sizes["time"])
    t = dt_ds.time.values[:n]
    nrms = {(r["quantity"], r["element"]): r["relative_difference"] for r in rows}
    for quantity, var, dim, elements in _history_names(sc):
        fig, axes = plt.subplots(len(elements), 1, figsize=(9, 1.9 * len(elements) + 0.8), sharex=True, squeeze=False)
        for ax, e in zip(axes[:, 0], elements, strict=True):
            mark_events(ax, dt_ds)  # decktow's events, a dash-dotted line each
            ax.plot(t, _series(dt_ds, var, dim, e)[:n], "-", lw=1.6, color="tab:blue", label="decktow")
            ax.plot(t, _series(mj, var, dim, e)[:n], "--", lw=1.1, color="tab:red", label="MuJoCo")
            if mjf is not None:
                ax.plot(t, _series(mjf, var, dim, e)[:n], ":", lw=1.0, color="k", label=f"MuJoCo dt/{FINE_FACTOR}")
            unit = "m" if var == "cg_position" else "N"
            diff = ax.twinx()  # the differences, on their own scale (they are far below the line widths)
            diff.plot(
                t,
                _series(mj, var, dim, e)[:n] - _series(dt_ds, var, dim, e)[:n],
                lw=0.7,
                color="tab:green",
                label="MuJoCo - decktow (right)",
            )
            if mjf is not None:
                diff.plot(
                    t,
                    _series(mjf, var, dim, e)[:n] - _series(mj, var, dim, e)[:n],
                    lw=0.6,
                    color="0.5",
                    label=f"MuJoCo dt/{FINE_FACTOR} - MuJoCo dt (right)",
                )
            diff.set_ylabel(f"difference [{unit}]", fontsize=7)
            diff.tick_params(labelsize=7)
            if ax is axes[0, 0]:  # one legend for both scales, outside the axes (never over the data)
                h1, l1 = ax.get_legend_handles_labels()
                h2, l2 = diff.get_legend_handles_labels()
                ax.legend(h1 + h2, l1 + l2, fontsize=7, loc="upper left", bbox_to_anchor=(1.12, 1.0), borderaxespad=0)
            ax.set_ylabel(f"{e} [{unit}]", fontsize=8)
            ax.set_title(f"{e}: NRMS {100 * nrms[(quantity, e)]:.3g} % of range", fontsize=8)
            ax.grid(alpha=0.3)
        axes[-1, 0].set_xlabel("time [s]")
        fig.suptitle(f"{sc.name}: {quantity.replace('_', ' ')}, decktow vs MuJoCo", fontsize=10)
        fig.tight_layout()
        path = fig_dir / f"{sc.name}_{quantity}.png"
        try:
            with atomic_path(path) as tmp:
                fig.savefig(tmp, dpi=90, format="png", bbox_inches="tight")  # the legend outside
        finally:
            plt.close(fig)
        written.append(path)
    return written


def validate(
    scenarios=("three-winch", "rod-traction"),
    out_dir="decktow-validation",
    duration: float | None = None,
    fine: bool = True,
    overrides: list[str] | None = None,
    figures: bool = True,
    overwrite: bool = False,
) -> list[dict]:
    """Compare each scenario; write ``out_dir/validation.csv`` (atomically) and ``out_dir/figures/*.png``.

    ``out_dir``: a folder path or an :class:`decktow.io.OutFolder`; decktow's folder rule applies
    (:mod:`decktow.io`; ``overwrite`` as for ``decktow validate mujoco --overwrite``).

    A scenario with an element the check does not model is refused (ScenarioError) before any run.
    """
    from ...io import writing
    from ...scenario.load import load_scenario

    rows = []
    loaded = [load_scenario(s, list(overrides or [])) for s in scenarios]
    for sc in loaded:  # refuse before anything runs or is written
        require_modelled(sc)
    with writing(out_dir, command="validate mujoco", overwrite=overwrite, expect=["validation.csv"]) as folder:
        out = Path(folder.path)
        for sc in loaded:
            runs = {}
            r = compare(sc, duration=duration, fine=fine, _runs=runs)
            rows += r
            if figures:
                _figures(_with_duration(sc, duration), runs, r, out / "figures")
        atomic_write_text(out / "validation.csv", _csv(rows))
    return rows


def markdown(rows, figure_dir_relative: str = "figures") -> str:
    """A markdown section for docs/validation.md: the table and links to the overlay figures."""
    lines = [
        "## decktow against MuJoCo",
        "",
        "Same scenario, same laws, same initial state, both by fixed-step RK4 at the scenario's time step. "
        r"Extremes: $\lvert x_{mujoco} - x_{decktow}\rvert / \lvert x_{decktow}\rvert$ (CG displacement: per axis, "
        r"over $\max(\lvert x_{decktow}\rvert, 1\text{ mm})$), "
        "target 1 %. `run_complete`: each run reached the end (1) or stopped early (0, a failure). "
        r"Histories: $\operatorname{RMS}(x_{mujoco} - x_{decktow}) / \operatorname{range}(x_{decktow})$, "
        "target 2 % (the decktow and "
        "mujoco columns hold the ranges). `MuJoCo dt/4`: MuJoCo's own discretisation difference.",
        "",
        "| scenario | quantity | element | decktow | MuJoCo | difference | target | pass | MuJoCo dt/4 diff. |",
        "|---|---|---|---:|---:|---:|---:|---|---:|",
    ]
    for r in rows:
        fd = "" if r.get("fine_difference") is None else f"{100 * r['fine_difference']:.3g} %"
        lines.append(
            f"| {r['scenario']} | {r['quantity']} | {r['element']} | {r['decktow']:.6g} | {r['mujoco']:.6g} | "
            f"{100 * r['relative_difference']:.3g} % | {100 * r['target']:g} % | "
            f"{'yes' if r['pass'] else '**no**'} | {fd} |"
        )
    lines.append("")
    seen = []
    for r in rows:
        key = (r["scenario"], r["quantity"])
        if r["quantity"].endswith("_history") and key not in seen:
            seen.append(key)
            lines.append(
                f"![{r['scenario']} {r['quantity']}]({figure_dir_relative}/{r['scenario']}_{r['quantity']}.png)"
            )
    return "\n".join(lines) + "\n"
