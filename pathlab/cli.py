"""`pathlab`: render scenes from the command line, and serve the web viewer.

Every user error (bad scene, bad option, unwritable output) is one line on stderr and a
non-zero exit; Ctrl-C stops a render cleanly and still writes what was rendered so far.
"""
from __future__ import annotations

import hashlib
import os
import sys
import time
from pathlib import Path

import click

import renderer
from renderer import ESTIMATORS, HEMISPHERES, HEURISTICS, LIGHT_SELECTIONS, PathLabError
from renderer.imageio import FORMATS, save_image, save_json

SCENES_DIR = Path(__file__).resolve().parent.parent / "scenes"


def resolve_scene(name: str) -> Path:
    """A path, or the name of a built-in scene ('cbox', 'veach_mis', ...)."""
    p = Path(name)
    if p.exists():
        return p
    builtin = SCENES_DIR / (name if name.endswith(".xml") else name + ".xml")
    if builtin.exists():
        return builtin
    raise click.UsageError(f"no scene file {name!r} (and no built-in scene of that name)")


def parse_resolution(value):
    if value is None:
        return None, None
    try:
        w, h = (int(x) for x in value.lower().split("x"))
    except ValueError:
        raise click.BadParameter(f"{value!r} is not WxH, e.g. 256x256", param_hint="--resolution")
    if not (1 <= w <= 16384 and 1 <= h <= 16384):
        raise click.BadParameter("width and height must be in 1..16384", param_hint="--resolution")
    return w, h


def check_output(out: Path):
    if out.suffix.lower() not in FORMATS:
        raise click.BadParameter(f"{out.name}: the output must end in {', '.join(FORMATS)}",
                                 param_hint="--out")
    parent = out.parent if str(out.parent) else Path(".")
    if not parent.is_dir():
        raise click.BadParameter(f"folder {str(parent)!r} does not exist", param_hint="--out")
    if not os.access(parent, os.W_OK):
        raise click.BadParameter(f"folder {str(parent)!r} is not writable", param_hint="--out")


def file_sha256(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


estimator_options = [
    click.option("--estimator", type=click.Choice(ESTIMATORS), default="mis", show_default=True,
                 help="bsdf: plain path tracing; nee: light sampling for direct light; mis: both, weighted"),
    click.option("--heuristic", type=click.Choice(HEURISTICS), default="balance", show_default=True),
    click.option("--light-selection", type=click.Choice(LIGHT_SELECTIONS), default="power", show_default=True),
    click.option("--hemisphere", type=click.Choice(HEMISPHERES), default="cosine", show_default=True,
                 help="how plain path tracing samples diffuse surfaces"),
    click.option("--max-depth", type=int, default=None, help="longest path in segments (-1: unlimited); default: the scene's"),
    click.option("--rr-depth", type=int, default=None, help="depth where Russian roulette starts; default: the scene's"),
    click.option("--no-rr", is_flag=True, help="disable Russian roulette"),
    click.option("--seed", type=click.IntRange(min=0), default=0, show_default=True),
    click.option("--threads", type=click.IntRange(1, 64), default=None, help="worker threads (default: all cores)"),
]


def with_options(options):
    def deco(f):
        for opt in reversed(options):
            f = opt(f)
        return f
    return deco


def make_settings(estimator, heuristic, light_selection, hemisphere, max_depth, rr_depth, no_rr,
                  seed, threads, width=None, height=None, buffers=()):
    return renderer.Settings(estimator=estimator, heuristic=heuristic,
                             light_selection=light_selection, hemisphere=hemisphere,
                             max_depth=max_depth, rr_depth=rr_depth, russian_roulette=not no_rr,
                             seed=seed, threads=threads, width=width, height=height,
                             buffers=tuple(buffers))


@click.group(context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(renderer.__version__, prog_name="pathlab")
def cli():
    """PathLab: an educational Monte Carlo path tracer."""


@cli.command()
@click.argument("scene")
@click.option("--spp", type=click.IntRange(min=1), default=None, help="samples per pixel (default: the scene's)")
@click.option("--time", "time_budget", type=click.FloatRange(min=0, min_open=True), default=None,
              help="render for this many seconds instead of a fixed spp")
@click.option("--out", "out", type=click.Path(dir_okay=False, path_type=Path), required=True,
              help="output image: .npy, .exr (with variance / stderr / buffers) or .png")
@click.option("--resolution", default=None, help="override the film size, WxH")
@click.option("--exposure", type=float, default=0.0, show_default=True, help="PNG exposure in stops")
@click.option("--buffers", default="", help="extra EXR layers: emitted,direct,indirect,bounces,strategies")
@click.option("-D", "defines", multiple=True, help="scene parameter NAME=VALUE (for $NAME)")
@click.option("--quiet", "-q", is_flag=True, help="no progress bar")
@with_options(estimator_options)
def render(scene, spp, time_budget, out, resolution, exposure, buffers, defines, quiet, **opts):
    """Render SCENE (an XML file or a built-in scene name) to OUT and OUT.json."""
    path = resolve_scene(scene)
    check_output(out)
    width, height = parse_resolution(resolution)
    if spp is not None and time_budget is not None:
        raise click.UsageError("give --spp or --time, not both")
    defaults = dict(_define(d) for d in defines)
    buffer_list = tuple(b for b in buffers.split(",") if b)
    sc = renderer.load_scene(path, defaults)
    settings = make_settings(**opts, width=width, height=height, buffers=buffer_list)
    target = spp if spp is not None else (None if time_budget else sc.sensor.spp)
    r = renderer.Render(sc, settings)
    interrupted = False
    t0 = time.perf_counter()
    bar = None
    if not quiet and sys.stderr.isatty():
        from tqdm import tqdm
        bar = tqdm(total=target, unit="spp", desc=path.stem, file=sys.stderr)
    try:
        while True:
            elapsed = time.perf_counter() - t0
            if target is not None and r.spp >= target:
                break
            if time_budget is not None and elapsed >= time_budget:
                break
            r.step(1)
            if bar is not None:
                bar.update(1)
                bar.set_postfix_str(f"{r.stats['samples_per_second'] / 1e6:.2f} M samples/s")
    except KeyboardInterrupt:
        interrupted = True
        r.cancel()
    finally:
        if bar is not None:
            bar.close()
        r.close()
    if r.spp == 0:
        raise click.ClickException("interrupted before the first pass finished; nothing written")
    layers = {"variance": r.variance(), "stderr": r.stderr()}
    for name in r.film.buffers:
        layers[name] = r.buffer(name)
    save_image(out, r.mean(), layers, exposure=exposure)
    meta = {
        "scene": str(path), "scene_sha256": file_sha256(path), "version": renderer.__version__,
        "settings": settings.to_dict(), "spp": r.spp, "seconds": time.perf_counter() - t0,
        "width": r.width, "height": r.height, "interrupted": interrupted,
        "counters": r.stats,
    }
    save_json(out.with_suffix(".json"), meta)
    click.echo(f"{out}: {r.width}x{r.height}, {r.spp} spp, {meta['seconds']:.2f} s"
               + (" (interrupted)" if interrupted else ""), err=True)
    if interrupted:
        sys.exit(130)


def _define(text):
    if "=" not in text:
        raise click.BadParameter(f"{text!r} is not NAME=VALUE", param_hint="-D")
    k, v = text.split("=", 1)
    return k, v


@cli.command()
@click.option("--host", default="127.0.0.1", show_default=True)
@click.option("--port", type=click.IntRange(1, 65535), default=8000, show_default=True)
@click.option("--scene", default="cbox", show_default=True, help="the scene shown first")
def serve(host, port, scene):
    """Start the web viewer (open http://HOST:PORT in a browser)."""
    from server.run import serve as run_server
    run_server(host=host, port=port, scene=scene)


def main(argv=None):
    try:
        cli.main(args=argv, prog_name="pathlab", standalone_mode=False)
    except click.exceptions.Abort:
        click.echo("pathlab: aborted", err=True)
        sys.exit(130)
    except click.ClickException as e:
        click.echo(f"pathlab: error: {e.format_message()}", err=True)
        sys.exit(e.exit_code or 2)
    except PathLabError as e:
        click.echo(f"pathlab: error: {e}", err=True)
        sys.exit(2)
    except (OSError, ValueError) as e:
        click.echo(f"pathlab: error: {e}", err=True)
        sys.exit(2)
    except SystemExit:
        raise


if __name__ == "__main__":
    main()
