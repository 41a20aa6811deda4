"""The sampling lab's endpoints (renderer.warptest; the page is web/warptest.html), with the
page's limits and the JSON it reads.

``GET /api/warptest/routines``  the routines, their wrong pdfs, the scenes and the limits
    (and the samplers and the dimension pairs of the point sets)
``GET /api/warptest?routine=R&n=N&seed=S&mistake=0|1[&alpha=A&theta_o=T&cone=C][&scene=NAME&policy=power|uniform]``
    draws N samples of routine R (seed S; its parameters, renderer.warptest.PARAMETERS, each
    in its range), bins them, and tests them against the routine's pdf (or its wrong pdf if
    mistake=1) with the χ² test of the suite; the JSON has the points seen from above and,
    for directions, on the sphere; the light selection takes a scene of the listing and a
    selection policy.
``GET /api/warptest/samplers?n=N&seed=S&pixel=P&dim=D``
    the first N passes of pixel P in dimension pair D under each sampler: the points, their
    star discrepancy and the empty cells of the grid of about N cells.
A bad parameter is a 400 with a sentence saying why. The computation runs in a worker thread, a few at a time.
"""
from __future__ import annotations

import asyncio

import numpy as np
from fastapi import APIRouter, Request
from fastapi.responses import JSONResponse

from renderer import SceneError, warptest as W

POLICIES = ("power", "uniform")
#: the point sets of the samplers: their default and largest size (the star discrepancy is
#: O(n²), about a second for 4096 points)
SAMPLER_DEFAULT_N, SAMPLER_MAX_N = 256, 4096
#: lab computations running at once (the rest wait their turn)
MAX_RUNNING = 2
#: the most samples a query may ask for
MAX_N = 1_000_000
#: scatter points sent to the page
MAX_POINTS = 2000


class BadQuery(ValueError):
    """A query parameter the lab cannot use (the message says why)."""


def integer(params, name: str, default: int, lo: int, hi: int) -> int:
    raw = params.get(name)
    if raw is None or raw == "":
        return default
    try:
        value = int(raw)
    except ValueError:
        raise BadQuery(f"{name} must be an integer, not {raw!r}") from None
    if not lo <= value <= hi:
        raise BadQuery(f"{name} must be between {lo} and {hi}, not {value}")
    return value


def flag(params, name: str) -> bool:
    raw = (params.get(name) or "0").lower()
    if raw not in ("0", "1", "true", "false"):
        raise BadQuery(f"{name} must be 0 or 1, not {raw!r}")
    return raw in ("1", "true")


def router(catalog) -> APIRouter:
    """The lab's routes; catalog: the server's SceneCatalog (for the light selection)."""
    api = APIRouter()
    running = asyncio.Semaphore(MAX_RUNNING)

    @api.get("/api/warptest/routines")
    async def routines():
        listing = [{"name": r.name, "title": r.title, "mistake": r.mistake,
                    "parameters": [vars(p) for p in W.PARAMETERS.get(r.name, ())]}
                   for r in W.build_routines().values()]
        listing.append({"name": W.LIGHT_SELECTION, "title": "Light selection of a scene",
                        "mistake": "the other policy's pmf (power judged as uniform, or the reverse)"})
        return {"routines": listing, "scenes": catalog.names(), "policies": list(POLICIES),
                "default_n": W.DEFAULT_N, "max_n": MAX_N, "alpha": W.LAB_ALPHA,
                "samplers": list(W.SAMPLERS), "sampler_dims": {k: v[0] for k, v in W.SAMPLER_DIMS.items()},
                "sampler_default_n": SAMPLER_DEFAULT_N, "sampler_max_n": SAMPLER_MAX_N}

    @api.get("/api/warptest/samplers")
    async def samplers(request: Request):
        params = request.query_params
        try:
            n = integer(params, "n", SAMPLER_DEFAULT_N, 1, SAMPLER_MAX_N)
            seed = integer(params, "seed", 0, 0, 2**31 - 1)
            pixel = integer(params, "pixel", 0, 0, 2**24)
            dim = params.get("dim") or "pixel"
            if dim not in W.SAMPLER_DIMS:
                raise BadQuery(f"unknown dim {dim!r}; one of: {', '.join(W.SAMPLER_DIMS)}")
        except BadQuery as e:
            return JSONResponse({"detail": str(e)}, status_code=400)
        async with running:
            sets = await asyncio.to_thread(W.sampler_point_sets, n, seed, pixel, dim)
        return {"n": n, "seed": seed, "pixel": pixel, "dim": dim, "title": W.SAMPLER_DIMS[dim][0],
                "sets": [{"sampler": p.sampler, "points": np.round(p.points.T, 5).tolist(),
                          "discrepancy": p.discrepancy, "grid": list(p.grid), "empty_cells": p.empty_cells}
                         for p in sets]}

    @api.get("/api/warptest")
    async def warptest(request: Request):
        params = request.query_params
        try:
            job = parse(params, catalog)
        except BadQuery as e:
            return JSONResponse({"detail": str(e)}, status_code=400)
        async with running:
            try:
                result = await asyncio.to_thread(job)
            except ValueError as e:           # e.g. a scene without lights, a scene error
                return JSONResponse({"detail": str(e)}, status_code=422)
        return lab_json(result)

    return api


def lab_json(lab: W.LabResult) -> dict:
    """A lab run as the page reads it: the verdict, the counts on the bins, the points."""
    r = lab.result
    return {"routine": lab.routine, "title": lab.title, "n": lab.n, "seed": lab.seed,
            "mistake": lab.mistake, "pdf": lab.pdf_label,
            "statistic": r.statistic, "dof": r.dof, "p_value": r.p_value,
            "alpha": r.alpha, "passed": r.passed,
            "pooled_cells": r.pooled_cells, "remainder": list(r.remainder),
            "labels": list(r.labels), "bounds": [list(b) for b in r.bounds] if r.bounds else None,
            "observed": r.observed.tolist(), "expected": r.expected.tolist(),
            "points": np.round(lab.points, 4).tolist(), "notes": lab.notes,
            "directions": None if lab.directions is None else np.round(lab.directions, 4).tolist(),
            "parameters": lab.parameters}


def parse(params, catalog):
    """The computation a query asks for, as a function of no arguments (BadQuery if the
    query is wrong)."""
    name = params.get("routine")
    if not name:
        raise BadQuery(f"routine is required, one of: {', '.join(W.ROUTINE_NAMES)}")
    if name not in W.ROUTINE_NAMES:
        raise BadQuery(f"unknown routine {name!r}; one of: {', '.join(W.ROUTINE_NAMES)}")
    n = integer(params, "n", W.DEFAULT_N, 1, MAX_N)
    seed = integer(params, "seed", 1, 0, 2**31 - 1)
    mistake = flag(params, "mistake")
    if name != W.LIGHT_SELECTION:
        values = {}
        for p in W.PARAMETERS.get(name, ()):
            raw = params.get(p.name)
            if raw is None or raw == "":
                continue
            try:
                values[p.name] = p.check(float(raw))
            except ValueError as e:
                raise BadQuery(str(e) if "between" in str(e) else f"{p.name} must be a number, not {raw[:20]!r}") from None
        return lambda: W.run_routine(name, n, seed, mistake, points=MAX_POINTS, **values)
    scene = params.get("scene") or ""
    entry = catalog.get(scene)
    if entry is None:
        raise BadQuery(f"unknown scene {scene!r}; one of: {', '.join(catalog.names())}")
    policy = params.get("policy") or "power"
    if policy not in POLICIES:
        raise BadQuery(f"policy must be one of {', '.join(POLICIES)}, not {policy!r}")

    def job():
        try:
            lights = entry.scene().lights
        except SceneError as e:
            raise ValueError(f"scene {scene!r} does not load: {e}") from None
        return W.run_light_selection(lights, n, seed, mistake, policy, scene)
    return job
