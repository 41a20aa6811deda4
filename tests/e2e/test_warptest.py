"""The sampling lab page in Chromium: the main page links to it; a routine passes with its
pdf and is rejected with the wrong one; the light selection of a scene; a bad sample count
shows the server's message."""
from __future__ import annotations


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
