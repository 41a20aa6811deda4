"""A lecture without a stumble, in a real Chromium at the screens where each rough edge showed:
the keys after a choice in a select, "spot the mistake" hidden until the instructor reveals it
(the class reveals with the instructor), the panes' titles, a loading sign, the equal-time
budget and the empty plot on the projector, the layout at 1280 × 800, six panes and a touch
button for the reference on a phone, and a class link to no class."""
from __future__ import annotations

import json
import re
import time
import urllib.request

from renderer.settings import MISTAKES

from .test_mistakes import SHOTS, assert_nothing_tells, screenshot
from .test_page import keys_to_page, open_viewer, pane, wait_pane
from .test_screens import no_sideways_scrolling, screen, shot_path  # noqa: F401  (a fixture)

SMALL = "?scale=4"
TITLES = "() => [...document.querySelectorAll('.pane .desc')].map((e) => e.textContent)"
STEP = "(i) => window.pathlab.screens.go(i)"
STATS = """() => [...window.pathlab.rt.values()].filter((r) => r.dom).map((r) => r.stats
    && [r.stats.spp, r.stats.rel_stderr, r.stats.relmse, r.stats.relmse_est, r.stats.seconds, r.history.length])"""


def a_class(screen, server, query, size):
    """An instructor's page of the given size that leads a class, and a phone that follows it."""
    teacher = screen(*size)
    open_viewer(teacher, server, query)
    teacher.locator("#class-link").click()
    teacher.wait_for_function("() => document.querySelector('#class-url').value.includes('?follow=')")
    student = screen(390, 844, touch=True)
    student.goto(teacher.locator("#class-url").input_value())
    student.wait_for_function("() => window.pathlab && window.pathlab.state.welcome && window.pathlab.screens.following()")
    return teacher, student


def lecture_steps(page):
    page.wait_for_function("() => window.pathlab.screens.lecture()")
    return page.evaluate("() => window.pathlab.screens.lecture().steps")


def test_the_keys_work_after_a_choice_in_a_select(screen, live_server):
    page = screen(1280, 800)
    open_viewer(page, live_server, SMALL)
    page.select_option("#preset", "heuristics")          # focus stays on nothing that eats keys
    page.keyboard.press("p")
    assert page.evaluate("document.body.classList.contains('presenting')")
    page.keyboard.press("p")
    page.select_option("#heatmap", "stderr")
    page.keyboard.press("h")                             # H: the heatmap off again
    assert page.evaluate("window.pathlab.state.display.heatmap") == "none"
    page.select_option("#component", "direct")
    page.keyboard.press("e")
    assert page.locator("#exposure-value").inner_text() == "0.5"
    # a text field keeps its keys; a select stepped with the arrow keys keeps the focus
    page.locator("#seed").focus()
    page.keyboard.press("e")
    assert page.locator("#exposure-value").inner_text() == "0.5"
    page.locator("#component").focus()
    page.keyboard.press("ArrowDown")
    assert page.evaluate("document.activeElement.id") == "component"
    assert page.locator("#component").input_value() == "indirect"
    assert not page.errors


def test_spot_the_mistake_is_hidden_until_the_instructor_reveals_it(screen, live_server, tmp_path):
    """The projector (1920 × 1080, presenting) leads a class; a phone follows. On a mistake
    step neither says which pane is wrong or what the mistake is; M on the instructor's page
    reveals it on both."""
    teacher, student = a_class(screen, live_server, SHOTS, (1920, 1080))
    keys_to_page(teacher)
    teacher.keyboard.press("p")
    steps = lecture_steps(teacher)
    spot = [i for i, s in enumerate(steps) if any(p["settings"].get("mistake") for p in s["panes"])]
    assert len(spot) >= 3
    # the wrong pane is not always the same one
    assert len({next(k for k, p in enumerate(steps[i]["panes"]) if p["settings"].get("mistake")) for i in spot}) == 2
    i = spot[0]
    wrong = next(k for k, p in enumerate(steps[i]["panes"]) if p["settings"].get("mistake"))
    bug = steps[i]["panes"][wrong]["settings"]["mistake"]
    teacher.evaluate(STEP, i)
    for pg in (teacher, student):
        pg.wait_for_function(f"() => window.pathlab.screens.step() === {i} && window.pathlab.state.mistakeHidden")
        wait_pane(pg, wrong, "true", timeout=60_000)
        titles = pg.evaluate(TITLES)
        assert len(set(titles)) == 1, titles                      # the panes' titles are alike
        assert_nothing_tells(pg)
    assert teacher.locator("#lecture-reveal").is_visible()
    wait_pane(teacher, 1 - wrong, "r.spp >= 16", timeout=60_000)
    screenshot(teacher, shot_path(tmp_path, "lecture-spot"))
    assert student.locator("#mistake").input_value() == "?" and student.locator("#reveal").is_disabled()
    # M reveals it: on the projector at once, on the phone with the class state
    teacher.keyboard.press("m")
    for pg in (teacher, student):
        pg.wait_for_function("() => !window.pathlab.state.mistakeHidden")
        pg.wait_for_function(f"() => ({TITLES})()[{wrong}].startsWith('WRONG (mistake {bug})')")
        assert "WRONG" not in pg.evaluate(TITLES)[1 - wrong]
    assert f"the mistake: pane {'AB'[wrong]}: {bug}" in teacher.locator("#lecture-step").inner_text()
    assert teacher.locator("#lecture-reveal").is_hidden()
    assert not teacher.errors and not student.errors


#: a pane is never blank without a sign: until its first frame its badge says its render is coming
WATCH_LOADING = """() => {
    const w = window.__watch = { loading: false, blank: [] };
    const look = () => {
        if (document.querySelector('.pane-badge.loading')) w.loading = true;
        for (const r of window.pathlab.rt.values())
            if (r.dom && !r.shown && !(r.dom.badge.classList.contains('loading') && r.dom.badge.offsetParent !== null)
                && w.blank.length < 5) w.blank.push([r.error, r.info && r.info.note]);
    };
    w.timer = setInterval(look, 20);
    w.observer = new MutationObserver(() => { if (document.querySelector('.pane-badge.loading')) w.loading = true; });
    w.observer.observe(document.body, { subtree: true, childList: true, attributes: true, attributeFilter: ['class'] });
}"""


def test_the_projector_shows_loading_budgets_titles_and_an_empty_plot_whole(screen, live_server):
    page = screen(1920, 1080)
    open_viewer(page, live_server, SMALL)
    keys_to_page(page)
    page.keyboard.press("p")
    steps = lecture_steps(page)
    # a pane is never blank without a sign: until its first frame it says its render is coming
    veach = next(i for i, s in enumerate(steps) if s["scene"] == "veach_mis" and len(s["panes"]) == 3)
    # the page watches itself from before the step (every 20 ms and on every change of its
    # elements), so that neither a loaded machine nor a quick first frame hides what it shows
    page.evaluate(WATCH_LOADING)
    page.evaluate(STEP, veach)
    page.wait_for_function(f"() => window.pathlab.screens.step() === {veach}")
    page.wait_for_function("() => window.pathlab.rt.size === 3 && [...window.pathlab.rt.values()].every((r) => r.shown)",
                           timeout=90_000)
    seen = page.evaluate("() => { clearInterval(window.__watch.timer); window.__watch.observer.disconnect(); "
                         "return window.__watch; }")
    assert seen["blank"] == [], seen["blank"]
    assert seen["loading"]
    # the titles name every setting in which panes differ, defaults too, whole
    lights = next(i for i, s in enumerate(steps) if s["scene"] == "many_lights" and len(s["panes"]) == 2)
    page.evaluate(STEP, lights)
    page.wait_for_function(f"() => window.pathlab.screens.step() === {lights}")
    assert page.evaluate(TITLES) == ["DI on: light sampling · uniform lights", "DI on: light sampling · lights by power"]
    heuristics = next(i for i, s in enumerate(steps) if any(p["settings"].get("heuristic") == "power" for p in s["panes"]))
    page.evaluate(STEP, heuristics)
    page.wait_for_function(f"() => window.pathlab.screens.step() === {heuristics}")
    assert page.evaluate(TITLES) == ["MIS (balance)", "MIS (power)"]
    uncut = """() => [...document.querySelectorAll('.pane .desc')].every((e) => e.scrollWidth <= e.clientWidth + 1
        && e.getBoundingClientRect().right <= e.closest('.pane').getBoundingClientRect().right + 1)"""
    assert page.evaluate(uncut)
    # an equal-time pane shows its time against the budget, not a target of 65536 spp
    equal = next(i for i, s in enumerate(steps) if s["sync"] == "time")
    page.evaluate(STEP, equal)
    wait_pane(page, 0, "true", timeout=60_000)
    page.wait_for_function("() => /^[0-9]+ spp · [0-9.]+ \\/ 10 s$/.test(document.querySelector('.pane .spp').textContent)")
    assert "65536" not in page.locator(".viewport").inner_text()
    # the empty plot's sentence stays inside the plot
    box = page.evaluate("""async () => {
        const { drawPlot } = await import('/static/plot.js');
        const c = document.createElement('canvas');
        c.style.cssText = 'width: 300px; height: 200px; position: fixed; left: 0; top: 0';
        document.body.append(c);
        const ctx = c.getContext('2d');
        ctx.textAlign = 'right';                      // what the last plot left behind
        drawPlot(c, [], { xLabel: 'x', yLabel: 'y', font: 24 });
        const d = ctx.getImageData(0, 0, c.width, c.height).data;
        let lo = c.width, hi = -1;
        for (let y = 0; y < c.height; y++) for (let x = 0; x < c.width; x++)
            if (d[4 * (y * c.width + x) + 3] > 0) { lo = Math.min(lo, x); hi = Math.max(hi, x); }
        c.remove();
        return [lo, hi, c.width];
    }""")
    assert 2 <= box[0] < box[1] <= box[2] - 3, box
    assert not page.errors


def fits(page, sel, every_option=True):
    """Whether the select shows its text whole: the text of its choice (or of every choice)
    in its own font, with room for the arrow, inside its box."""
    return page.evaluate("""([sel, every]) => {
        const s = document.querySelector(sel), cs = getComputedStyle(s);
        const ctx = document.createElement('canvas').getContext('2d');
        ctx.font = `${cs.fontWeight} ${cs.fontSize} ${cs.fontFamily}`;
        const room = s.clientWidth - parseFloat(cs.paddingLeft) - parseFloat(cs.paddingRight) - 20;
        const texts = every ? [...s.options].map((o) => o.text) : [s.selectedOptions[0].text];
        return texts.every((t) => ctx.measureText(t).width <= room);
    }""", [sel, every_option])


def test_the_laptop_layout_at_1280(screen, live_server):
    page = screen(1280, 800)
    open_viewer(page, live_server, SMALL)
    assert no_sideways_scrolling(page)
    for sel in ("#scene", "#resolution", "#pane-count", "#sync", "#component", "#heatmap", "#colormap",
                "#compare", "#heuristic", "#light-selection", "#hemisphere", "#mistake"):
        assert fits(page, sel), sel
    assert fits(page, "#preset", every_option=False)
    # Show and Heatmap above the fold
    for sel in ("#component", "#heatmap"):
        box = page.locator(sel).bounding_box()
        assert box["y"] + box["height"] <= 800, sel
    # scenes by their titles
    titles = page.evaluate("() => [...document.querySelectorAll('#scene option')].map((o) => o.text)")
    assert any(t.startswith("Material spheres") for t in titles) and not any("_" in t for t in titles)
    # the reference hint on one line, with a heatmap's scale beside it
    page.select_option("#heatmap", "relstderr")
    page.wait_for_function("() => !document.querySelector('#legend').hidden && !document.querySelector('#ref-hint').hidden")
    hint = page.locator("#ref-hint").bounding_box()
    assert hint["height"] < 24 and hint["width"] > 150
    assert page.locator("#ref-hold").is_hidden()
    # no-offset's hint says what the class sees: the Cornell box all but black
    page.select_option("#heatmap", "none")
    start = wait_pane(page, 0, "true")
    page.select_option("#mistake", "no-offset")
    wait_pane(page, 0, f"r.gen > {start['gen']} && r.spp >= 2")
    assert "black" in page.locator("#mistake-hint").inner_text()
    dark = page.evaluate("""() => { const l = window.pathlab.rt.get(0).display.layers.mean, n = l.width * l.height;
        const f = (h) => (h & 0x7fff) < 0x2000;     // float16 below 2^-7 (0.0078)
        let k = 0; for (let i = 0; i < n; i++) if (f(l.pixels[3 * i]) && f(l.pixels[3 * i + 1]) && f(l.pixels[3 * i + 2])) k++;
        return k / n; }""")
    assert dark > 0.8, dark
    # a class link to no class shows the error alone
    page.goto(live_server.url + "?follow=no-such-class")
    page.wait_for_function("() => /no such class/.test(document.querySelector('#follow-status').textContent)")
    assert page.locator("#follow-toggle").is_hidden()
    # the sampling lab's three charts on one row
    page.goto(live_server.url + "static/warptest.html")
    tops = page.evaluate("() => [...document.querySelectorAll('.plots canvas')].map((c) => c.getBoundingClientRect().top)")
    assert len(tops) == 3 and max(tops) - min(tops) < 1, tops
    assert not page.errors


def test_a_phone_shows_six_titles_and_a_button_for_the_reference(screen, live_server):
    page = screen(390, 844, touch=True)
    open_viewer(page, live_server)
    page.locator(".controls > fieldset > legend").first.tap()
    page.select_option("#preset", "fig16.1")
    page.wait_for_function("() => document.querySelectorAll('.pane').length === 6")
    for i in range(6):
        wait_pane(page, i, "true", timeout=60_000)
    shown = page.evaluate("""() => [...document.querySelectorAll('.pane .desc')].map((e) => {
        const b = e.getBoundingClientRect();
        return [e.textContent, b.width, b.height, e.scrollWidth <= e.clientWidth + 1]; })""")
    for text, width, height, whole in shown:
        assert re.match(r"DI (off|on): ", text) and width > 60 and height > 10 and whole, shown
    assert no_sideways_scrolling(page)
    canvas = page.locator(".pane canvas").nth(5).bounding_box()
    assert canvas["height"] > 60
    # no Shift on a phone: a button shows the reference while it is held
    hold = page.locator("#ref-hold")
    hold.wait_for(state="visible")
    assert page.locator("#ref-hint").is_hidden()
    box = hold.bounding_box()
    page.evaluate("""([x, y]) => {
        const b = document.querySelector('#ref-hold');
        b.dispatchEvent(new PointerEvent('pointerdown', { pointerId: 31, pointerType: 'touch', clientX: x, clientY: y, bubbles: true, isPrimary: true }));
    }""", [box["x"] + 5, box["y"] + 5])
    assert page.evaluate("window.pathlab.state.display.showReference")
    page.wait_for_function("() => [...window.pathlab.rt.values()].some((r) => r.shown && r.shown.a === 'reference')")
    page.evaluate("""() => document.querySelector('#ref-hold').dispatchEvent(new PointerEvent('pointerup',
        { pointerId: 31, pointerType: 'touch', bubbles: true, isPrimary: true }))""")
    assert not page.evaluate("window.pathlab.state.display.showReference")
    assert not page.errors
    assert not any(m in page.locator(".viewport").inner_text() for m in MISTAKES)


def status(server):
    with urllib.request.urlopen(server.url + "api/status", timeout=10) as r:
        return json.loads(r.read())


def test_a_class_shares_every_render_of_the_instructor(screen, live_server):
    """Through every step of the lecture, each of a following phone's panes watches the render
    of the instructor's pane (the server renders once); on the 1/4/16-spp step and the
    equal-time step both pages end on the same frames and numbers."""
    teacher, student = a_class(screen, live_server, SMALL, (1280, 800))
    # a 3 s budget for the equal-time step (its field shows once a step renders for equal time)
    teacher.evaluate("() => { const f = document.querySelector('#time-budget'); f.value = '3';"
                     " f.dispatchEvent(new Event('change', { bubbles: true })); }")
    steps = lecture_steps(teacher)
    live_server.hub.max_renders = 16        # room for a step's renders while the last ones stop
    equal_time = next(i for i, s in enumerate(steps) if s.get("sync") == "time")
    compared = {0, equal_time}
    for i, step in enumerate(steps):
        teacher.evaluate(STEP, i)
        n = len(step["panes"])
        for pg in (teacher, student):
            pg.wait_for_function(f"() => window.pathlab.screens.step() === {i} && window.pathlab.state.panes.length === {n}")
        ids = {}

        def shared():
            viewers = status(live_server)["viewers"]
            panes = [[p["render"] for p in sorted(v["panes"], key=lambda p: p["pane"])] for v in viewers]
            ids["renders"] = panes
            return len(panes) == 2 and panes[0] == panes[1] and len(panes[0]) == n and None not in panes[0]

        deadline = time.monotonic() + 30
        while not shared():
            assert time.monotonic() < deadline, (i, ids)
            time.sleep(0.1)
        # the renders watched are the instructor's (others are kept for the pages to come back to)
        watched = [j for j in status(live_server)["jobs"] if j["viewers"]]
        assert len(watched) == len(set(ids["renders"][0])), (i, watched)
        if i not in compared:
            continue
        for pg in (teacher, student):
            for k in range(n):
                wait_pane(pg, k, "r.state === 'done'", timeout=60_000)
        shown = [[pane(pg, k) for k in range(n)] for pg in (teacher, student)]
        numbers = [pg.evaluate(STATS) for pg in (teacher, student)]
        assert [(s["spp"], s["hash"]) for s in shown[0]] == [(s["spp"], s["hash"]) for s in shown[1]], (i, shown)
        assert numbers[0] == numbers[1], (i, numbers)
        if i == 0:
            assert [s["spp"] for s in shown[0]] == [p["target_spp"] for p in step["panes"]]
        else:
            assert all(s["spp"] > 1 for s in shown[0])
    live_server.hub.max_renders = 4
    assert not teacher.errors and not student.errors


def test_going_back_to_a_setting_continues_where_it_was(screen, live_server):
    """DI off, then on again: the render with DI on was kept and the pane shows it at once at
    the spp it had, with its error curve, and goes on from there."""
    page = screen(1280, 800)
    open_viewer(page, live_server, SMALL)
    page.fill("#target-spp", "4096")
    page.dispatch_event("#target-spp", "change")
    page.locator("#direct").check()
    wait_pane(page, 0, "r.estimator !== 'bsdf' && r.spp >= 24", timeout=60_000)
    before = pane(page, 0)
    page.locator("#direct").uncheck()
    wait_pane(page, 0, "r.estimator === 'bsdf'")
    assert "kept" in [j["state"] for j in status(live_server)["jobs"]]
    page.locator("#direct").check()
    wait_pane(page, 0, f"r.estimator === '{before['estimator']}'")
    back = pane(page, 0)
    assert back["spp"] >= before["spp"], (before, back)
    curve = page.evaluate("() => window.pathlab.rt.get(0).history.map((h) => h[0])")
    assert curve[0] == 1 and curve[-1] >= before["spp"]
    wait_pane(page, 0, f"r.spp > {back['spp']}")           # and on from there
    assert not page.errors
