"""Measure the server figures of docs/RELIABILITY.md on this machine (loopback only).

    python tests/load/run.py [--viewers 16] [--seconds 60] [--classes 30 60] [--class-256 12] [--json figures.json]

Starts `python -m server` on a free 127.0.0.1 port (its default limits, but for the
connections per address: every viewer here comes from 127.0.0.1), warms it up, then runs the
scenarios of tests/load/harness.py in turn and prints a Markdown summary (and the raw
figures as JSON).
"""
from __future__ import annotations

import argparse
import asyncio
import datetime
import json
import os
import platform
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from load import harness as H  # noqa: E402


def machine() -> dict:
    cpu = "?"
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    mem = "?"
    try:
        kb = int(Path("/proc/meminfo").read_text().split()[1])
        mem = f"{kb / 2**20:.0f} GiB"
    except (OSError, ValueError, IndexError):
        pass
    return {"date": datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC"),
            "cpu": cpu, "cores": os.cpu_count(), "memory": mem, "python": platform.python_version(),
            "kernel": platform.release()}


def main(argv=None):
    ap = argparse.ArgumentParser()
    ap.add_argument("--viewers", type=int, default=16)
    ap.add_argument("--seconds", type=float, default=60.0)
    ap.add_argument("--classes", type=int, nargs="*", default=[30, 60],
                    help="sizes of the class scenarios (viewers, each with its own settings)")
    ap.add_argument("--class-256", type=int, default=12,
                    help="viewers of the class at the Cornell box's full 256x256 (0: none)")
    ap.add_argument("--json", type=Path, default=None)
    a = ap.parse_args(argv)
    fig = {"machine": machine(), "load_before": os.getloadavg(),
           "command": "python tests/load/run.py " + " ".join(argv if argv is not None else sys.argv[1:])}
    with H.Server("--max-resolution", "256", "--max-spp", "65536", "--max-connections-per-client", "128",
                  host=None) as s:
        fig["listening"] = s.listening()
        fig["baseline"] = H.warm_up(s)
        fig["viewers"] = H.run_async(H.viewers_scenario(s, n=a.viewers, seconds=a.seconds))
        fig["after_viewers"] = {"rss_mib": s.rss_mib(), "os_threads": s.os_threads(), **s.status()}
        fig["classes"] = [H.run_async(H.class_scenario(s, n=n, target_spp=16)) for n in a.classes]
        if a.class_256:
            H.SMALL = {"width": 256, "height": 256}
            fig["classes"].append(H.run_async(H.class_scenario(s, n=a.class_256, target_spp=16)))
            H.SMALL = {"width": 32, "height": 32}
        fig["churn"] = H.run_async(H.churn_scenario(s, cycles=100))
        fig["burst"] = H.run_async(H.burst_scenario(s, rate=100, seconds=3))
        H.SMALL = {"width": 256, "height": 256}
        fig["burst_256"] = H.run_async(H.burst_scenario(s, rate=100, seconds=3))
        H.SMALL = {"width": 32, "height": 32}
        fig["hostile"] = H.run_async(H.hostile_scenario(s))
        H.wait_idle(s)
        fig["after_all"] = {"rss_mib": s.rss_mib(), "os_threads": s.os_threads(), **s.status()}
        fig["server_log_tracebacks"] = s.log().count("Traceback")
    fig["load_after"] = os.getloadavg()
    if a.json:
        a.json.write_text(json.dumps(fig, indent=1, default=str))
    print(markdown(fig))


def markdown(f) -> str:
    v, b, c = f["viewers"], f["burst"], f["churn"]
    b2, h = f["burst_256"], f["hostile"]
    wrong = [k for k, x in h["messages"].items() if x[0] != x[1] or not x[2]]
    refused = sum(1 for x in h["scene_names"].values() if x in ("invalid_message", "unknown_scene"))
    m = f["machine"]
    lines = [
        f"- date {m['date']}; {m['cpu']}, {m['cores']} cores, {m['memory']}; Python {m['python']}; "
        f"load average before {f['load_before'][0]:.2f}, after {f['load_after'][0]:.2f}",
        f"- command: `{f['command']}`; server listening on {', '.join(f['listening'])}",
        "",
        "| scenario | figure |",
        "| --- | --- |",
        f"| {v['viewers']} viewers, {v['seconds']:.0f} s, 32x32, 4 shared renders | ping median "
        f"{v['ping']['median_ms']:.1f} ms, p95 {v['ping']['p95_ms']:.1f} ms, max {v['ping']['max_ms']:.0f} ms "
        f"({v['ping']['n']} pings); set_pane ack median {v['set_pane_ack']['median_ms']:.1f} ms, p95 "
        f"{v['set_pane_ack']['p95_ms']:.1f} ms; {v['frames_per_viewer_per_s']:.1f} frames/s per viewer; "
        f"errors {len(v['errors'])}, failures {len(v['failures'])}; renders ≤ {v['max_renders']}, render "
        f"threads ≤ {v['max_render_threads']}; server CPU {v['server_cpu_cores']:.2f} cores |",
        *[class_row(k) for k in f["classes"]],
        f"| memory (RSS) | baseline {f['baseline']['rss_mib']:.0f} MiB, peak {v['max_rss_mib']:.0f} MiB, "
        f"after the viewers left {f['after_viewers']['rss_mib']:.0f} MiB, after all scenarios "
        f"{f['after_all']['rss_mib']:.0f} MiB |",
        f"| after everyone left | renders {f['after_all']['renders']}, render threads "
        f"{f['after_all']['render_threads']}, OS threads {f['after_all']['os_threads']} (baseline "
        f"{f['baseline']['os_threads']}); idle {v['drain_seconds']:.2f} s after the last viewer left |",
        f"| {c['cycles']} connect/disconnect cycles | {c['completed']} completed in {c['seconds']:.1f} s, "
        f"{len(c['failures'])} failures; idle after {c['drain_seconds']:.2f} s; a ping after: "
        f"{c['ping_after_ms']:.1f} ms |",
        f"| burst, 100 set_pane/s for 3 s, 32x32 | {b['sent']} sent, {b['acked']} acked, errors "
        f"{b['error_codes']}; ping median {b['ping']['median_ms']:.0f} ms, p95 {b['ping']['p95_ms']:.0f} ms; "
        f"last ping {b['final_ping_ms'][0]:.0f} ms; renders ≤ {b['max_renders']}, render threads ≤ "
        f"{b['max_render_threads']} |",
        f"| burst, 100 set_pane/s for 3 s, 256x256 | {b2['sent']} sent, {b2['acked']} acked, errors "
        f"{b2['error_codes']}; ping median {b2['ping']['median_ms']:.0f} ms, p95 {b2['ping']['p95_ms']:.0f} ms; "
        f"last ping {b2['final_ping_ms'][0]:.0f} ms; renders ≤ {b2['max_renders']}, render threads ≤ "
        f"{b2['max_render_threads']}; peak RSS {b2['max_rss_mib']:.0f} MiB |",
        f"| {len(h['messages'])} hostile messages | {len(h['messages']) - len(wrong)} answered with the "
        f"expected error and the page kept; oversized frame: close {h['oversized_close_code']}, other "
        f"page alive: {h['bystander_alive']} |",
        f"| {len(h['scene_names'])} traversal scene names, {len(h['http_codes'])} HTTP paths | "
        f"{refused} refused; HTTP codes {sorted(set(h['http_codes'].values()))}, leaks {len(h['http_leaks'])} |",
        f"| server log | {f['server_log_tracebacks']} tracebacks |",
    ]
    return "\n".join(lines)


def class_row(k) -> str:
    ff, tt, p = k["first_frame"], k["to_target"], k["ping"]
    size = f"{k['width']}x{k['height']}"
    return (f"| class: {k['viewers']} viewers, {k['distinct_settings']} distinct settings, {size} to "
            f"{k['target_spp']} spp | {k['got_a_frame']} got frames, {k['reached_target']} reached "
            f"{k['target_spp']} spp, {k['refused']} refused, {len(k['errors'])} errors; first frame median "
            f"{ff['median_ms'] / 1000:.2f} s, max {ff['max_ms'] / 1000:.2f} s; {k['target_spp']} spp median "
            f"{tt['median_ms'] / 1000:.2f} s, max {tt['max_ms'] / 1000:.2f} s; ping median {p['median_ms']:.0f} ms, "
            f"p95 {p['p95_ms']:.0f} ms ({p['n']} pings); {k['told_a_place']} told a place (at most "
            f"{k['most_ahead']} ahead); renders held ≤ {k['max_renders']}, worker threads ≤ "
            f"{k['max_render_threads']} of {k['workers']}; RSS {k['rss_before_mib']:.0f} → peak "
            f"{k['max_rss_mib']:.0f} → {k['rss_after_mib']:.0f} MiB after, films ≤ {k['max_render_mib']:.1f} MiB |")


if __name__ == "__main__":
    main()
