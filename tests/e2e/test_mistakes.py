"""Mistakes you can switch on and the light-selection presets, in a real Chromium: the
"Introduce a mistake" select lists every mistake of renderer.MISTAKES with the rule it
breaks, refuses those that mean nothing for the pane's estimator, renders the one chosen (the
pane title and the server's list of renders say WRONG); a biased mistake's relMSE stops
falling while the correct estimator's keeps falling; "Spot the mistake" puts the correct
estimator beside the mistake chosen in the page, hidden until revealed; the uniform / power /
tree presets.

PATHLAB_SCREENSHOT=1 refreshes the lecture's screenshots, docs/screens-lecture-*.png."""
from __future__ import annotations

import io
import json
import os
import urllib.request

from PIL import Image

from renderer import MISTAKES

from .test_page import SMALL, open_viewer, pane, wait_pane
from .test_screens import shot_path

OPTIONS = "() => [...document.querySelectorAll('#mistake option')].map((o) => [o.value, o.title, o.disabled])"
SETTINGS = "(i) => window.pathlab.rt.get(i).info.settings"
# the screenshots for the docs at half the scenes' size and the preset's 256 spp, the tests
# at a quarter and 128 spp
SHOTS, SPOT_SPP = ("?scale=2", 256) if os.environ.get("PATHLAB_SCREENSHOT") else (SMALL, 128)


def disabled(page):
    return {v for v, _, off in page.evaluate(OPTIONS) if off}


def renders(server):
    with urllib.request.urlopen(server.url + "api/status", timeout=10) as r:
        return [j["label"] for j in json.loads(r.read())["jobs"]]


def screenshot(page, path):
    """The page as a PNG of 256 colours (small enough to keep in docs/)."""
    page.mouse.move(0, 0)
    Image.open(io.BytesIO(page.screenshot())).convert("RGB").quantize(256).save(path, optimize=True)


def history(page, i):
    """The pane's error plot points: [spp, seconds, rel. stderr, relMSE estimate, relMSE]."""
    return page.evaluate("(i) => window.pathlab.rt.get(i).history", i)


def relmse_at(points, spp):
    """relMSE against the reference at the last point of at most spp samples per pixel."""
    return [p[4] for p in points if p[0] <= spp and p[4] is not None][-1]


def test_the_select_lists_every_mistake_and_renders_the_one_chosen(page, live_server):
    first = open_viewer(page, live_server)
    assert page.locator("label[for='mistake']").inner_text() == "Introduce a mistake"
    options = page.evaluate(OPTIONS)
    assert options[0][0] == "" and [o[0] for o in options[1:]] == list(MISTAKES)
    assert [o[1] for o in options[1:]] == list(MISTAKES.values())     # each with its sentence
    assert not disabled(page)                                          # MIS, cosine, RR: all mean something
    assert page.locator("#mistake-hint").inner_text() == "the correct estimator"
    page.select_option("#mistake", "no-cosine")
    wrong = wait_pane(page, 0, f"r.gen > {first['gen']}")
    assert page.evaluate(SETTINGS, 0)["mistake"] == "no-cosine"            # the render's own settings
    assert page.locator(".pane .desc").first.inner_text().startswith("WRONG (mistake no-cosine)")
    assert page.locator("#mistake-hint").inner_text() == MISTAKES["no-cosine"]
    assert "cbox/mis WRONG: no-cosine" in renders(live_server)
    # back to the correct estimator: a render without the mistake, titled without WRONG
    page.select_option("#mistake", "")
    wait_pane(page, 0, f"r.gen > {wrong['gen']}")
    assert page.evaluate(SETTINGS, 0)["mistake"] is None
    assert "WRONG" not in page.locator(".pane .desc").first.inner_text()
    assert not page.errors


def test_mistakes_that_mean_nothing_for_the_estimator_are_disabled(page, live_server):
    start = open_viewer(page, live_server)
    page.select_option("#mistake", "no-mis-weights")
    wait_pane(page, 0, f"r.gen > {start['gen']}")
    # MIS off: no MIS weights to leave out, so the mistake goes and the pane renders NEE
    page.locator("#mis").uncheck()
    nee = wait_pane(page, 0, "r.estimator === 'nee'")
    assert page.evaluate(SETTINGS, 0)["mistake"] is None
    assert page.locator("#mistake").input_value() == ""
    assert disabled(page) == {"no-mis-weights"}
    page.locator("#direct").uncheck()                 # plain path tracing: no light samples
    wait_pane(page, 0, f"r.gen > {nee['gen']} && r.estimator === 'bsdf'")
    assert disabled(page) == {"no-mis-weights", "double-count", "no-selection-pdf"}
    page.select_option("#hemisphere", "uniform")      # nothing drawn by cosθ / π
    page.locator("#rr").uncheck()                     # no roulette to compensate
    assert disabled(page) == {"no-mis-weights", "double-count", "no-selection-pdf", "wrong-pdf",
                              "rr-no-compensation"}
    page.select_option("#mistake", "no-offset")           # what is left is allowed
    page.wait_for_function(f"() => ({SETTINGS})(0).mistake === 'no-offset'")
    assert not page.errors


def assert_nothing_tells(page):
    """No title, badge, statistic, legend, hint or lecture bar names the mistake or says WRONG
    (the select lists every mistake there is: that tells nothing)."""
    text = page.evaluate("() => ['.viewport', '.sidebar', '#mistake-hint', '#lecture-bar']"
                         ".map((s) => document.querySelector(s).innerText).join('\\n')")
    assert "WRONG" not in text and not any(m in text for m in MISTAKES), text


def wrong_pane(page):
    """The pane with the mistake (the preset puts it in A or B at random)."""
    bugs = [page.evaluate(SETTINGS, i)["mistake"] for i in (0, 1)]
    assert bugs.count(None) == 1, bugs
    return 1 - bugs.index(None)


def test_spot_the_mistake_shows_the_correct_estimator_beside_the_one_chosen(page, live_server, tmp_path):
    """Choose "no selection pdf", apply the preset: one pane is the correct estimator, the
    other (A or B) the mistake, and nothing on the page says which until it is revealed. The
    wrong pane's relMSE against the reference stops falling (the bias stays), the correct
    one's keeps falling as 1/N. Saved as the lecture's screenshot of the mistakes."""
    open_viewer(page, live_server, SHOTS)
    page.select_option("#mistake", "no-selection-pdf")
    page.select_option("#preset", "mistake")
    assert page.locator(".pane").count() == 2
    for i in (0, 1):
        page.locator(".pane-head").nth(i).click()
        page.fill("#target-spp", str(SPOT_SPP))
        page.dispatch_event("#target-spp", "change")
    a = wait_pane(page, 0, "r.state === 'done'", timeout=90_000)      # a hang guard
    wait_pane(page, 1, "r.state === 'done'", timeout=90_000)
    bad = wrong_pane(page)
    right, wrong = page.evaluate(SETTINGS, 1 - bad), page.evaluate(SETTINGS, bad)
    assert right["mistake"] is None and right["estimator"] == "mis"
    assert wrong["mistake"] == "no-selection-pdf" and wrong["estimator"] == "mis"
    # hidden: both titles alike, no mistake named anywhere, the select says it is hidden
    heads = page.locator(".pane .desc")
    assert heads.nth(0).inner_text() == heads.nth(1).inner_text() == "MIS (balance)"
    assert_nothing_tells(page)
    assert page.locator("#mistake").is_disabled() and page.locator("#mistake").input_value() == "?"
    # the error plot's signature: at 16 times the samples, about 1/16 of the correct
    # estimator's error, and nearly the same error for the mistake
    spp = a["spp"]
    assert spp == SPOT_SPP
    ha, hb = history(page, 1 - bad), history(page, bad)
    fall_a = relmse_at(ha, spp) / relmse_at(ha, spp // 16)
    fall_b = relmse_at(hb, spp) / relmse_at(hb, spp // 16)
    assert fall_a < 0.25, fall_a
    assert fall_b > 0.7, fall_b
    assert relmse_at(hb, spp) > 10 * relmse_at(ha, spp)
    # revealed: the wrong pane says so, and the form shows its mistake
    page.locator("#reveal").click()
    assert "WRONG (mistake no-selection-pdf)" in heads.nth(bad).inner_text()
    assert "WRONG" not in heads.nth(1 - bad).inner_text()
    page.locator(".pane-head").nth(bad).click()
    assert page.locator("#mistake").input_value() == "no-selection-pdf"
    assert page.locator("#reveal").is_hidden()
    screenshot(page, shot_path(tmp_path, "lecture-mistake"))
    # another mistake for the wrong pane after the preset: it renders it, the other keeps its render
    b, kept = pane(page, bad), pane(page, 1 - bad)
    page.select_option("#mistake", "rr-no-compensation")
    wait_pane(page, bad, f"r.gen > {b['gen']}")
    assert page.evaluate(SETTINGS, bad)["mistake"] == "rr-no-compensation"
    assert pane(page, 1 - bad)["gen"] == kept["gen"]
    # double counting is NEE's rule: the preset shows it beside NEE, in panes of light sampling
    page.select_option("#mistake", "double-count")
    page.select_option("#preset", "mistake")
    page.wait_for_function(f"() => [0, 1].every((i) => {{ const s = ({SETTINGS})(i); return s && "
                           f"s.estimator === 'nee'; }}) && [0, 1].some((i) => ({SETTINGS})(i).mistake === 'double-count')")
    assert heads.nth(0).inner_text() == heads.nth(1).inner_text()
    # without a chosen mistake, the preset shows no-cosine
    page.locator("#reveal").click()
    page.locator(".pane-head").nth(0).click()
    page.select_option("#mistake", "")
    page.select_option("#preset", "mistake")
    page.wait_for_function(f"() => [0, 1].some((i) => ({SETTINGS})(i) && ({SETTINGS})(i).mistake === 'no-cosine')")
    assert not page.errors


def light_selection_preset(page, preset, scene, name, tmp_path, spp=4):
    page.select_option("#preset", preset)
    assert page.locator(".pane").count() == 3
    assert page.locator("#sync").input_value() == "time"
    assert page.evaluate("window.pathlab.state.scene") == scene
    for i, selection in enumerate(("uniform", "power", "tree")):
        page.wait_for_function("([i, s]) => { const r = window.pathlab.rt.get(i);"
                               " return r && r.info && r.info.scene === s; }", arg=[i, scene])
        wait_pane(page, i, f"r.spp >= {spp}", timeout=90_000)             # a hang guard
        s = page.evaluate(SETTINGS, i)
        assert (s["light_selection"], s["estimator"]) == (selection, "mis")
    assert "light tree" in page.locator(".pane .desc").nth(2).inner_text()
    page.wait_for_function("() => [...document.querySelectorAll('#stats tbody td.relmse')]"
                           ".every((td) => td.textContent !== '–')")
    screenshot(page, shot_path(tmp_path, name))


def test_uniform_power_and_tree_light_selection_presets(page, live_server, tmp_path):
    """The two presets of the lecture's part 3, at equal time; saved as its screenshots."""
    open_viewer(page, live_server, SHOTS)
    light_selection_preset(page, "veach-tree", "veach_mis", "lecture-veach-tree", tmp_path)
    light_selection_preset(page, "lights-tree", "many_lights", "lecture-many-lights-tree", tmp_path, spp=2)
    assert not page.errors
