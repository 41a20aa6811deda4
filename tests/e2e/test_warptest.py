"""The sampling lab page in Chromium: the main page links to it; a routine passes with its
pdf and is rejected with the wrong one; the light selection of a scene; a bad sample count
shows the server's message."""
from __future__ import annotations

from .test_screens import screen, shot_path  # noqa: F401  (a fixture)


def open_lab(page, live_server, query=""):
    page.goto(live_server.url + "static/warptest.html" + query)
    page.wait_for_selector("body[data-ready='1']")


def run(page):
    page.click("#run")
    page.wait_for_selector("#verdict[data-passed]")
    return page.get_attribute("#verdict", "data-passed") == "true", float(page.get_attribute("#verdict", "data-p"))


def canvas_ink(page, ident):
    """How many pixels of a canvas are drawn (not transparent)."""
    return page.evaluate("""(id) => { const c = document.getElementById(id);
        const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
        let k = 0; for (let i = 3; i < d.length; i += 4) if (d[i]) k++; return k; }""", ident)


def test_main_page_links_to_the_lab(page, live_server):
    page.goto(live_server.url)
    assert page.get_attribute("#lab-link", "href") == "/static/warptest.html"


def test_cosine_hemisphere_passes_and_the_mistake_is_rejected(page, live_server):
    open_lab(page, live_server, "?routine=cosine_hemisphere")
    assert page.input_value("#routine") == "cosine_hemisphere"
    assert page.input_value("#count") == "100000"
    passed, p = run(page)
    assert passed and p > 1e-3
    assert "PASS" in page.text_content("#verdict")
    assert canvas_ink(page, "points") > 500
    assert canvas_ink(page, "observed") == canvas_ink(page, "expected") > 0
    page.check("#mistake")
    assert "uniform pdf" in page.text_content("#mistake-text")
    passed, p = run(page)
    assert not passed and p < 1e-3
    assert "REJECT" in page.text_content("#verdict")
    assert not page.errors, page.errors


def test_light_selection_of_a_scene(page, live_server):
    open_lab(page, live_server)
    page.select_option("#routine", "light_selection")
    assert page.is_visible("#scene") and page.is_visible("#policy")
    page.select_option("#scene", "veach_mis")
    page.fill("#count", "50000")
    passed, _ = run(page)
    assert passed
    assert page.is_hidden("#points-figure")
    page.check("#mistake")
    passed, _ = run(page)
    assert not passed
    assert not page.errors, page.errors


def test_bad_sample_count_shows_the_message(page, live_server):
    open_lab(page, live_server)
    page.evaluate("document.getElementById('count').removeAttribute('max')")
    page.fill("#count", "5000000")
    page.click("#run")
    page.wait_for_selector("#error:not([hidden])")
    assert "n must be between 1 and 1000000" in page.text_content("#error")


def slide(page, name, value):
    page.evaluate("([id, v]) => { const el = document.getElementById(id); el.value = v; el.dispatchEvent(new Event('input', { bubbles: true })); }",
                  [f"param-{name}", value])


def test_the_lab_s_sliders_and_its_sphere_at_1280_by_800(screen, live_server, tmp_path):
    page = screen(1280, 800)
    open_lab(page, live_server, "?routine=roughdielectric")
    labels = page.locator("#lab-params label").all_inner_texts()
    assert labels == ["roughness α", "view angle θo (°)"]
    page.fill("#count", "50000")
    passed, _ = run(page)
    assert passed and "Rough glass" in page.text_content("#verdict")
    assert page.is_visible("#sphere-buttons") and canvas_ink(page, "points") > 500
    # a slider runs the test again by itself, at its value
    page.evaluate("document.getElementById('verdict').removeAttribute('data-passed')")
    slide(page, "alpha", 0.1)
    slide(page, "theta_o", 70)
    page.wait_for_selector("#verdict[data-passed]")
    assert "α = 0.1, θo = 70°" in page.text_content("#verdict")
    assert page.get_attribute("#verdict", "data-passed") == "true"
    # drag turns the sphere; "from above" looks down the normal
    before = page.evaluate("window.pathlab_lab.sphere().yaw")
    box = page.locator("#points").bounding_box()
    page.mouse.move(box["x"] + 100, box["y"] + 100)
    page.mouse.down()
    page.mouse.move(box["x"] + 180, box["y"] + 130, steps=5)
    page.mouse.up()
    assert abs(page.evaluate("window.pathlab_lab.sphere().yaw") - before - 0.8) < 0.05
    page.screenshot(path=str(shot_path(tmp_path, "lab-sphere")))
    page.click("#from-above")
    assert page.evaluate("window.pathlab_lab.sphere()")["pitch"] == 0
    # the cone's angle, and the mistake still rejected
    page.select_option("#routine", "uniform_cone")
    assert page.locator("#lab-params label").all_inner_texts() == ["cone angle θmax (°)"]
    page.evaluate("document.getElementById('verdict').removeAttribute('data-passed')")
    slide(page, "cone", 120)
    page.wait_for_selector("#verdict[data-passed]")
    assert "θmax = 120°" in page.text_content("#verdict")
    page.check("#mistake")
    passed, _ = run(page)
    assert not passed
    # the plastic's sampling, and a routine without parameters shows none
    page.select_option("#routine", "roughplastic")
    page.uncheck("#mistake")
    assert run(page)[0]
    page.select_option("#routine", "uniform_triangle")
    assert page.locator("#lab-params label").count() == 0
    run(page)
    assert page.is_hidden("#sphere-buttons")
    assert not page.errors, page.errors


def test_the_lab_s_sliders_on_a_phone(screen, live_server):
    page = screen(390, 844, touch=True)
    open_lab(page, live_server, "?routine=ggx_visible")
    page.fill("#count", "20000")
    assert run(page)[0]
    page.evaluate("document.getElementById('verdict').removeAttribute('data-passed')")
    slide(page, "alpha", 0.8)
    page.wait_for_selector("#verdict[data-passed]")
    assert "α = 0.8" in page.text_content("#verdict")
    assert page.evaluate("document.documentElement.scrollWidth <= window.innerWidth")
    slider = page.locator("#param-alpha").bounding_box()
    assert slider["x"] >= 0 and slider["x"] + slider["width"] <= 390
    assert not page.errors, page.errors
