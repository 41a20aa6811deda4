"""bench/heavy.py's jobs, as its start-up and first-frame measurements run them (memory not
sampled): each must finish and return the figures the heavy section reads, on a small scene."""
from __future__ import annotations

from bench import heavy

from common import SCENES


def test_render_job_without_memory_sampling_reports_its_points():
    out = heavy.render_job({"scene": str(SCENES / "cbox.xml"), "threads": 1, "schedule": [1, 2],
                            "memory": False})
    assert [p["spp"] for p in out["points"]] == [1, 2]
    assert 0 < out["points"][0]["seconds"] < out["points"][1]["seconds"]
    assert out["load_seconds"] > 0 and min(out["mean_rgb"]) > 0
    assert "peak_pss_mb" not in out                  # nothing sampled, nothing reported


def test_first_frame_job_reports_the_first_frame():
    out = heavy.first_frame_job({"scene": str(SCENES / "cbox.xml"), "target_spp": 2})
    assert out["frames"] and out["frames"][-1]["spp"] >= 2
    assert out["first_frame_seconds"] == out["frames"][0]["seconds"] > 0
