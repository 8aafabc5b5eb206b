"""Reports opened in a real headless Chromium: no console error, no network request, the verdict on
the page, the animation plays, the slider moves the plots' cursors; for the winch baseline, the rod
baseline, an overturning case and a built-in study (its case reports too).

Skipped, with the reason, only where no browser is installed (.ci/run installs Debian's chromium
and chromium-driver).
"""

from __future__ import annotations

import json
import time
from pathlib import Path

import pytest

import report_browser
from cli_helpers import invoke

pytestmark = [
    pytest.mark.slow,
    pytest.mark.skipif(report_browser.missing_reason() is not None, reason=str(report_browser.missing_reason())),
]


@pytest.fixture(scope="module")
def browser():
    drv = report_browser.start()
    yield drv
    drv.quit()


def _run(root: Path, name: str, args: list[str]) -> Path:
    mp = pytest.MonkeyPatch()
    try:
        res = invoke(["run", *args, "--out", name, "--report", "-q"], root, mp)
    finally:
        mp.undo()
    assert res.exit_code in (0, 3), res.output
    return root / name


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    root = tmp_path_factory.mktemp("reports")
    return {
        "winch": _run(root, "winch", ["three-winch"]),
        "rod": _run(root, "rod", ["rod-traction"]),
        "overturn": _run(root, "overturn", ["rod-traction-ss4", "--set", 'tractors.tractor.drive.speed="1.5 m/s"']),
    }


def open_report(drv, path: Path) -> None:
    drv.get_log("browser")
    drv.get_log("performance")  # only this page's entries from here on
    drv.get(path.resolve().as_uri())


def check_offline(drv, path: Path) -> None:
    """Nothing but the report file itself (and its inline data: images) was requested."""
    urls = report_browser.requested_urls(drv)
    own = path.resolve().as_uri()
    # chrome:// pages are the browser's own (its start page), never the network
    assert [u for u in urls if u != own and not u.startswith(("data:", "chrome://"))] == []
    assert own in urls
    assert report_browser.console_errors(drv) == []


def cursor(drv) -> float:
    return float(drv.find_element("id", "plot0").get_attribute("data-cursor-x"))


def check_animation(drv, final_time: float) -> None:
    from selenium.webdriver.common.keys import Keys

    clock = drv.find_element("id", "clock")
    assert clock.text == "t = 0.00 s"
    x0 = cursor(drv)
    drv.find_element("id", "play").click()
    time.sleep(0.8)
    t1 = clock.text
    time.sleep(0.8)
    t2 = clock.text
    assert t1 != t2 and t2 != "t = 0.00 s", (t1, t2)  # the animation advances when played
    drv.find_element("id", "play").click()  # pause
    slider = drv.find_element("id", "slider")
    slider.send_keys(Keys.END)  # the keyboard, as a person would: fires the input event
    assert clock.text == f"t = {final_time:.2f} s"  # the last frame is the last sample (the stop)
    x_end = cursor(drv)
    slider.send_keys(Keys.HOME)
    assert cursor(drv) == pytest.approx(x0)
    assert x_end > x0 + 100  # the slider moved the cursor across the plot
    for k in range(len(drv.find_elements("css selector", "canvas.ts"))):
        assert drv.find_element("id", f"plot{k}").get_attribute("data-cursor-x") is not None


@pytest.mark.parametrize("case", ["winch", "rod", "overturn"])
def test_run_report_in_browser(browser, runs, case):
    out = runs[case]
    path = out / "report.html"
    summary = json.loads((out / "summary.json").read_text())
    assert path.stat().st_size < 5e6  # mailable: the 45 s baseline is about 1.5 MB
    open_report(browser, path)
    verdict = browser.find_element("id", "verdict-text").text
    assert verdict.startswith("SAFE" if summary["verdict"]["safe"] else "NOT SAFE")
    body = browser.find_element("tag name", "body").text
    for v in summary["verdict"]["violations"]:
        assert v["criterion"] in body
    check_animation(browser, summary["final_time_s"])
    check_offline(browser, path)


def test_overturn_report_shows_the_stop(browser, runs):
    out = runs["overturn"]
    summary = json.loads((out / "summary.json").read_text())
    assert summary["status"] == "overturned"
    open_report(browser, out / "report.html")
    assert "overturned" in browser.find_element("id", "run-status").text
    assert "run_incomplete" in browser.find_element("id", "verdict-text").find_element("xpath", "..").text
    slider = browser.find_element("id", "slider")
    frames = int(slider.get_attribute("max")) + 1
    data = json.loads(browser.find_element("id", "anim-data").get_attribute("textContent"))
    assert len(data["t"]) == frames and data["t"][-1] == pytest.approx(summary["final_time_s"])
    assert data["final_time"] < 60.0 and not data["complete"]


def test_study_report_in_browser(browser, tmp_path, monkeypatch):
    res = invoke(
        ["study", "rear-winch-position", "--out", "st", "--set", 'duration="14 s"', "-j", "1", "--report", "-q"],
        tmp_path,
        monkeypatch,
    )
    assert res.exit_code == 0, res.output
    out = tmp_path / "st"
    path = out / "report.html"
    open_report(browser, path)
    assert "cases SAFE" in browser.find_element("id", "verdict-text").text
    rows = browser.find_elements("css selector", "#cases tbody tr")
    assert len(rows) == 3
    links = browser.find_elements("css selector", "#cases a")
    assert [a.text for a in links] == ["report"] * 3
    assert len(browser.find_elements("css selector", "#figures img")) >= 1
    check_offline(browser, path)
    case = out / "reports" / f"{json.loads((out / 'study.json').read_text())['cases'].popitem()[0]}.html"
    assert case.is_file()
    open_report(browser, case)
    assert browser.find_element("id", "verdict-text").text
    assert browser.find_elements("css selector", "#deck")
    check_offline(browser, case)


def test_deck_outline_drawn(browser, runs, tmp_path):
    """A scenario with ship.deck_outline: the canvas draws its polygon (and nothing fails)."""
    from decktow.report.run import load_run, run_report_html

    out = runs["winch"]
    ds, summary, sc = load_run(out)
    outline = [[-30.0, -20.0], [100.0, -20.0], [100.0, 20.0], [-30.0, 20.0]]
    sc = sc.model_copy(update={"ship": sc.ship.model_copy(update={"deck_outline": outline})})
    path = tmp_path / "outline.html"
    path.write_text(run_report_html(ds, summary, sc, out / "figures"), encoding="utf-8")
    open_report(browser, path)
    deck = browser.find_element("id", "deck")
    assert deck.get_attribute("data-outline-points") == "4"
    assert browser.find_element("id", "outline-legend").text == "deck edge"
    check_offline(browser, path)
    open_report(browser, out / "report.html")  # the preset has none: nothing drawn
    assert browser.find_element("id", "deck").get_attribute("data-outline-points") is None
