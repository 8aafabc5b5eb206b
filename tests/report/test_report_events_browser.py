"""A run with a rope break, its report opened in a headless Chromium: the plots mark the event, the top
view stops drawing the parted rope from its break on and names the event from then on."""

from __future__ import annotations

import json

import pytest

import report_browser
from cli_helpers import invoke

pytestmark = [
    pytest.mark.slow,
    pytest.mark.skipif(report_browser.missing_reason() is not None, reason=str(report_browser.missing_reason())),
]

BREAK = 'events=[{name="front_parts", element="winches.front", action="break", at="14 s"}]'


def test_the_report_shows_the_rope_break(tmp_path, monkeypatch):
    from selenium.webdriver.common.keys import Keys

    args = ["run", "three-winch", "--set", 'duration="20 s"', "--set", BREAK, "-o", "out", "--report", "-q"]
    res = invoke(args, tmp_path, monkeypatch)
    assert res.exit_code in (0, 3), res.output
    page = tmp_path / "out" / "report.html"
    assert "Events: front_parts: break at 14.00 s" in page.read_text(encoding="utf-8")
    drv = report_browser.start()
    try:
        drv.get(page.resolve().as_uri())
        deck, slider = drv.find_element("id", "deck"), drv.find_element("id", "slider")
        assert deck.get_attribute("data-parted") == "0" and deck.get_attribute("data-events") == "0"
        plots = drv.find_elements("css selector", "canvas.ts")
        assert plots and all(p.get_attribute("data-events") == "1" for p in plots)
        slider.send_keys(Keys.END)
        assert deck.get_attribute("data-parted") == "1" and deck.get_attribute("data-events") == "1"
        labels = [b[0] for b in json.loads(deck.get_attribute("data-labels"))]
        assert "front (parted)" in labels
        assert report_browser.console_errors(drv) == []
    finally:
        drv.quit()


TURN = 'ship.manoeuvre={start="5 s", yaw_rate="2 deg/s", ramp="6 s", heel="3 deg"}'


def test_the_report_shows_the_ships_turn_beside_the_event(tmp_path, monkeypatch):
    """A turn from 5 s and a rope break at 14 s: the plots mark both, the top view names the turn from
    its start on, the page's note says it apart from the events."""
    from selenium.webdriver.common.keys import Keys

    sets = ['duration="20 s"', BREAK, 'ship.speed="8 m/s"', TURN]
    args = ["run", "three-winch", *[x for s in sets for x in ("--set", s)], "-o", "out", "--report", "-q"]
    res = invoke(args, tmp_path, monkeypatch)
    assert res.exit_code in (0, 3), res.output
    page = tmp_path / "out" / "report.html"
    text = page.read_text(encoding="utf-8")
    assert "Ship manoeuvres: steady turn: turn to port at 2 deg/s, heel 3 deg, from 5.00 s, steady at 11.00 s" in text
    assert "Events: front_parts: break at 14.00 s" in text
    drv = report_browser.start()
    try:
        drv.get(page.resolve().as_uri())
        deck, slider = drv.find_element("id", "deck"), drv.find_element("id", "slider")
        assert deck.get_attribute("data-events") == "0"
        plots = drv.find_elements("css selector", "canvas.ts")
        assert plots and all(p.get_attribute("data-events") == "2" for p in plots)
        slider.send_keys(Keys.END)
        assert deck.get_attribute("data-events") == "2"
        assert report_browser.console_errors(drv) == []
    finally:
        drv.quit()
