"""The MuJoCo check's rows held to the check's own targets and to a tighter agreement (the event and brush-tire
cases, which agree to round-off)."""

from decktow.validation import mujoco as check


def check_rows(rows, agreement: float) -> None:
    """Every row passes its target (1 % on extremes, 2 % normalised RMS on histories), both kinds were compared,
    and the largest relative difference is at most ``agreement``."""
    bad = [r for r in rows if not r["pass"]]
    assert rows and not bad, "\n".join(
        f"{r['quantity']} {r['element']}: {r['decktow']:.6g} vs {r['mujoco']:.6g} "
        f"({100 * r['relative_difference']:.3g} %)"
        for r in bad
    )
    for r in rows:
        if r["quantity"] != "run_complete":
            target = check.NRMS_TARGET if r["quantity"].endswith("_history") else check.EXTREME_TARGET
            assert r["target"] == target and r["relative_difference"] <= target
    compared = [r for r in rows if r["quantity"] != "run_complete"]
    worst = max(compared, key=lambda r: r["relative_difference"])
    assert worst["relative_difference"] <= agreement, (
        f"{worst['quantity']} {worst['element']}: {worst['decktow']!r} vs {worst['mujoco']!r} "
        f"({worst['relative_difference']:.3g} > {agreement:g})"
    )
    assert {r["quantity"].endswith("_history") for r in compared} == {True, False}  # extremes and histories
