"""``decktow presets``, ``studies`` and ``show``: what is built in, and a scenario as decktow resolves it."""

from __future__ import annotations

import sys
from typing import Annotated

import typer
from rich.table import Table

from .common import _load, console


def _print_listing(kind: str, descriptions: dict[str, str]) -> None:
    """A two-column table: built-in name and its description."""
    table = Table(show_header=True)
    table.add_column(kind, no_wrap=True)
    table.add_column("description")  # prose: wraps between words
    for name, desc in descriptions.items():
        table.add_row(name, desc)
    console.print(table)


def presets():
    """List the built-in scenarios."""
    from ..catalogue import preset_descriptions

    _print_listing("preset", preset_descriptions())


def show(
    scenario: Annotated[str, typer.Argument(metavar="SCENARIO", help="preset name or TOML file")] = "three-winch",
    set_: Annotated[list[str] | None, typer.Option("--set", metavar="KEY=VALUE", help="override, as for run")] = None,
):
    """Print the fully resolved scenario as TOML, with units and the source/assumption notes."""
    from ..scenario.totoml import to_toml

    sc = _load(scenario, set_)
    sys.stdout.write(to_toml(sc))


def studies():
    """List the built-in studies."""
    from ..catalogue import study_descriptions

    _print_listing("study", study_descriptions())
