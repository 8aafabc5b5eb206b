"""Result: the run's xarray Dataset (CF units and long names), its summary, and writing files.

Users' scripts rely on these names: the output contract, docs/reference/outputs.md (generated from the
element modules), and docs/guides/outputs.md.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import xarray as xr

from .analysis.criteria import limits_from_scenario
from .analysis.fatigue import OUTPUT as FATIGUE_OUTPUT
from .analysis.metrics import FORMAT_VERSION  # the output contract's version (docs/reference/outputs.md)
from .io import atomic_write_text, write_netcdf

RUN_FILES = ("results.nc", "summary.json", "scenario.toml")  # what every run writes into its folder


def run_files(figures: bool = True) -> list[str]:
    """The files a run may write into its folder (with ``figures``, every figure it may draw): a file of
    one of these names that decktow did not write is refused before the run."""
    if not figures:
        return list(RUN_FILES)
    from .plots.names import figure_names

    return [*RUN_FILES, *(f"figures/{name}" for name in figure_names())]


__all__ = [
    "Result",
    "build_dataset",
    "run_arrays",
    "with_provenance",
    "SAFETY_STOPS",
    "RUN_STATUSES",
    "GLOBAL_ATTRIBUTES",
    "global_attribute",
]

#: results.nc's global attributes (the output contract, docs/reference/outputs.md): name -> what it holds; a
#: name ending in ``*`` is a family (the parameters one element writes under its prefix)
GLOBAL_ATTRIBUTES = {
    "title": "`decktow run of scenario NAME`",
    "scenario_name": "the scenario's name",
    "format_version": "the output format's version (as `summary.json`'s `format_version`)",
    "complete": "1 when the run reached its duration, else 0",
    "status": "`complete`, or when and why the run stopped, naming the element",
    "run_status": "`complete`, `overturned`, `deck_penetration`, `diverged` or `interrupted` (as `summary.json`)",
    "overturned_body": "after an overturn only: the body that overturned",
    "overturned_time_s": "after an overturn only: when it overturned [s]",
    "time_step_s": "the RK4 time step [s]",
    "traction_start_s": "when the traction starts [s]",
    "steady_start_s": "the start of the steady window the summary's steady entries reduce [s]",
    "sea_state": "the scenario's sea state number, -1 without one",
    "limits": "the limits the verdict judges against, JSON, SI units, with the key each came from",
    "events": "with `[[events]]` only: the log of the events that fired (JSON: when, which, what they did)",
    "fatigue_start_s": "with fatigue counting (the default): when the cycle counting starts [s]",
    "fatigue_curves": "with fatigue counting: each fatigue element's S-N curve and section, JSON (docs/fatigue.md)",
    "deck_plan": "with a deck plan only: its polygon in deck axes, JSON `[[x, y], ...]` [m]",
    "deck_plan_source": "with a deck plan only: where the plan came from",
    "geometry_warnings": "when there are some: the deck fittings and CG tracks off the plan (JSON list)",
    "sea_*": "with a sea only: the sea the ship moves in (`sea_kind`, `sea_spectrum`, `sea_hs_m`, `sea_tp_s`, "
    "`sea_seed`, `sea_ramp`, ...), each number in the unit its name ends in",
    "ship_*": "with a sea or `[ship.manoeuvre]` only: the ship and its response (`ship_rao`, `ship_lpp_m`, "
    "`ship_speed_m_s`, `ship_spot_m`, ...), each number in the unit its name ends in",
    "manoeuvre_*": "with `[ship.manoeuvre]` only: the turn (`manoeuvre_yaw_rate_deg_s`, `manoeuvre_heel_deg`, ...)",
    "Conventions": "`CF-1.10`",
    "source": "decktow's version and home page",
    "history": "CF history: the date, the command line, decktow's version and the scenario's hash",
    "date_created": "when the run was made (UTC, ISO 8601)",
    "decktow_version": "the version of decktow that made it",
    "command_line": "the command that made it",
    "scenario_sha256": "SHA-256 of the scenario's values (without its notes and description) and its data files' bytes",
}


def global_attribute(name: str) -> str | None:
    """The :data:`GLOBAL_ATTRIBUTES` entry that declares attribute ``name`` (itself or its family), or None."""
    if name in GLOBAL_ATTRIBUTES:
        return name
    return next((k for k in GLOBAL_ATTRIBUTES if k.endswith("*") and name.startswith(k[:-1])), None)


#: how a run ended (``Result.status``, summary.json ``status``; a study case that raised is ``error``)
RUN_STATUSES = ("complete", "overturned", "deck_penetration", "diverged", "interrupted")
#: the statuses of a run stopped on a safety event: a result (the answer is a capsize), not a failure
SAFETY_STOPS = ("overturned", "deck_penetration")


def with_provenance(summary: dict, attrs) -> dict:
    """``summary`` with a ``provenance`` entry (date_created, decktow_version, command_line,
    scenario_sha256) from the Dataset's attributes, when they have it (decktow.provenance)."""
    from .provenance import PROVENANCE_KEYS

    got = {k: attrs[k] for k in PROVENANCE_KEYS if k in attrs}
    return {**summary, "provenance": got} if got else summary


def build_dataset(
    model, scenario, rec, rec_state, nsamples: int, *, complete: bool, message: str, only=None
) -> xr.Dataset:
    """Assemble the Dataset from the kernel's sample buffers (first ``nsamples`` samples).

    Every element block declares its outputs (``elements``); a kind the scenario lacks (no
    winch, no tow bar) has no variables and no dimension. ``only``: a set of output names, the
    variables to build (an operability realisation needs only those its verdict reads); None: all.
    The Dataset of :func:`run_arrays`' arrays.
    """
    from .provenance import provenance

    arrays = run_arrays(model, scenario, rec, rec_state, nsamples, complete=complete, message=message, only=only)
    ds = arrays.to_dataset()
    ds.attrs.update(provenance(scenario))  # history, source, date, version, command line, scenario hash
    return ds


def run_arrays(model, scenario, rec, rec_state, nsamples: int, *, complete: bool, message: str, only=None):
    """The outputs of :func:`build_dataset` as numpy arrays (:class:`decktow.analysis.arrays.RunArrays`):
    the same variables, coordinates and attributes, without an xarray Dataset (which costs more to
    build than the verdict costs to judge: an operability realisation judges these)."""
    from .analysis.arrays import RunArrays, Var
    from .cf import CONVENTIONS, attribute, cf_unit, flag_attrs, label_long_name, time_attrs
    from .elements import BLOCKS

    time = np.round(np.arange(nsamples) * (model.dt * model.stride), 9)  # [s], exact to 1 ns: clean interval ends
    data_vars, coords = {}, {"time": ("time", time, time_attrs())}
    for blk in BLOCKS:
        if blk.RECORD is None or model.count(blk.KIND) == 0:
            continue
        record = getattr(rec, blk.RECORD)[:nsamples]
        for o in blk.OUTPUTS:
            if only is not None and o.name not in only:
                continue
            got = o.data(model, record) if o.derive is None else o.derive(model, scenario, rec, nsamples)
            if got is not None:
                attrs = {"units": cf_unit(o.units), "long_name": o.long_name, **o.attrs}
                if o.dtype == "int8":  # a 0/1 flag
                    attrs.update(flag_attrs(o.name, o.attrs.get("flag_meanings")))
                data_vars[o.name] = Var(*got, attrs)
        for name, c in blk.coords(model).items():  # label coordinates, each with its long_name
            coords[name] = c if len(c) > 2 else (*c, {"long_name": label_long_name(name)})
    fatigue_attrs = {}
    if only is None or FATIGUE_OUTPUT in only:  # rainflow counts, damage and histograms (analysis.fatigue)
        from .analysis.fatigue import run_variables

        got, got_coords, fatigue_attrs = run_variables(model, scenario, rec, nsamples, time)
        data_vars.update(got)
        coords.update(got_coords)
    return RunArrays(
        time,
        data_vars,
        coords,
        {
            "title": f"decktow run of scenario {scenario.name}",
            "scenario_name": scenario.name,
            "format_version": FORMAT_VERSION,
            "traction_start_s": float(model.traction_start),
            "sea_state": -1 if scenario.sea_state is None else int(scenario.sea_state),
            "steady_start_s": float(
                scenario.steady_start
                if scenario.steady_start is not None
                else 0.5 * (scenario.traction_start + scenario.duration)
            ),
            "complete": int(complete),
            "status": message,
            "time_step_s": float(model.dt),
            "limits": json.dumps(limits_from_scenario(scenario)),  # what the verdict judges against [SI]
            **{k: attribute(v) for k, v in getattr(model, "sea", {}).items()},  # numbers as numbers
            # the deck's plan and the deck points off it (elements.geometry): only when there are some
            **_geometry_attrs(model),
            **fatigue_attrs,  # fatigue_start_s, fatigue_curves (JSON): what the damage was counted with
            "Conventions": CONVENTIONS,
            "source": "decktow (https://github.com/decktow/decktow)",
        },
    )


def _geometry_attrs(model) -> dict:
    """results.nc's ``deck_plan`` (JSON polygon, deck axes [m]), ``deck_plan_source`` and
    ``geometry_warnings`` (JSON list), each only when the model has it (decktow.elements.geometry)."""
    attrs = {}
    plan = getattr(model, "deck_plan", ())
    if plan:
        attrs["deck_plan"] = json.dumps([[round(float(x), 6), round(float(y), 6)] for x, y in plan[0]])
        attrs["deck_plan_source"] = plan[1]
    if getattr(model, "warnings", ()):
        attrs["geometry_warnings"] = json.dumps(list(model.warnings))
    return attrs


@dataclass
class Result:
    """One run: ``data`` (xarray.Dataset), ``summary`` (dict), the scenario and model it came from."""

    data: xr.Dataset
    scenario: object
    model: object
    complete: bool
    message: str
    wall_time_s: float = float("nan")
    kernel_first_call: bool = False  # wall_time_s includes compiling (or loading) the numba kernel
    kernel_compiled: bool = False  # numba compiled the kernel in this call (not loaded from its cache)
    kernel_load_s: float = 0.0  # of wall_time_s: compiling or loading the kernel [s]
    status: str = "complete"  # complete, overturned, deck_penetration, diverged or interrupted (RUN_STATUSES)
    _summary: dict | None = field(default=None, repr=False)

    @property
    def summary(self) -> dict:
        if self._summary is None:
            from .analysis import summary

            self._summary = with_provenance(summary(self.data), self.data.attrs)
        return self._summary

    def to_files(
        self, out, *, figures: bool = True, figure_workers: int = 1, overwrite: bool = False, dpi: float | None = None
    ) -> dict[str, Path]:
        """Write results.nc, scenario.toml, figures/*.png and, last, summary.json into ``out``.

        ``out``: a folder path, or an :class:`decktow.io.OutFolder` opened by the caller. The folder rule
        of :mod:`decktow.io` applies: a folder holding files decktow did not write, or another
        command's results, is refused (:class:`decktow.io.OutFolderError`) unless ``overwrite``, and
        even then none of those files is replaced or deleted; an earlier run's files that this run
        does not write again are removed. summary.json is written last, after the earlier one was
        removed, so a write cut short (a full disk) never leaves a summary beside other results.
        ``figure_workers`` > 1 renders the figures in that many forked processes, drawing while
        results.nc and scenario.toml are written; ``dpi``: the figures' resolution
        (:data:`decktow.plots.figures.DPI` unless given).
        """
        from .io import writing
        from .scenario.totoml import to_toml

        with writing(out, command="run", overwrite=overwrite, expect=run_files(figures)) as folder:
            out = Path(folder.path)
            paths = {"results": out / "results.nc", "summary": out / "summary.json", "scenario": out / "scenario.toml"}
            folder.retract("summary.json")  # the earlier run's: never beside this run's other files
            pending = None
            if figures:
                from .plots.render import start_figures

                paths["figures"] = out / "figures"
                pending = start_figures(self.data, paths["figures"], workers=figure_workers, dpi=dpi)
            try:
                write_netcdf(self.data, paths["results"])
                atomic_write_text(paths["scenario"], to_toml(self.scenario))
                if pending is not None:
                    pending.wait()
            except BaseException:
                if pending is not None:
                    pending.stop()  # no renderer writes a figure once the folder's manifest is closed
                raise
            atomic_write_text(paths["summary"], json.dumps(self.summary, indent=2) + "\n")
        return paths
