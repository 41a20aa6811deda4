"""The samplers' point sets in the sampling lab page (Chromium)."""
from __future__ import annotations

from .test_warptest import canvas_ink, open_lab


def test_point_sets_of_the_samplers(page, live_server):
    open_lab(page, live_server)
    assert page.input_value("#sampler-n") == "256"
    assert "passes 0 … 255 of pixel 0" in page.text_content("#sampler-verdict")      # shown at once
    page.select_option("#sampler-dim", "light_point")
    page.fill("#sampler-n", "1024")
    page.click("#sampler-run")
    page.wait_for_selector("#sampler-verdict:has-text('0 … 1023')")
    d = {s: float(page.get_attribute(f"figure[data-sampler='{s}']", "data-discrepancy"))
         for s in ("independent", "stratified", "sobol")}
    assert d["sobol"] < d["stratified"] < d["independent"]
    assert page.get_attribute("figure[data-sampler='sobol']", "data-empty") == "0"
    assert int(page.get_attribute("figure[data-sampler='independent']", "data-empty")) > 200
    assert "D* = " in page.text_content("figure[data-sampler='stratified'] figcaption")
    for s in d:
        assert canvas_ink(page, f"points-{s}") > 1000
    assert not page.errors, page.errors
    page.fill("#sampler-n", "99999")
    page.evaluate("document.getElementById('sampler-n').removeAttribute('max')")
    page.click("#sampler-run")
    page.wait_for_selector("#sampler-error:not([hidden])")
    assert "n must be between 1 and 4096" in page.text_content("#sampler-error")
