"""`pathlab`: render, compare, bench and sweep scenes from the command line; serve the viewer.

Every user error (bad scene, bad option, unwritable output) is one line on stderr,
`pathlab: error: ...`, and a non-zero exit; Ctrl-C stops a render cleanly and still writes
what was rendered so far. The commands are thin wrappers of `pathlab.batch`, which offers
the same operations to Python.
"""
from __future__ import annotations

import os
import sys
from pathlib import Path

try:
    # numpy and Embree take a moment to load: a Ctrl-C meanwhile is one line, not a traceback
    import click

    import renderer
    import server
    from renderer import BUFFERS, PathLabError
    from pathlab import batch
    from pathlab.common import column_label, estimator_list, positive_list
    from renderer.imageio import FORMATS
except KeyboardInterrupt:
    sys.stderr.write("pathlab: interrupted\n")
    sys.exit(130)


def resolve_scene(name: str) -> Path:
    """A path, or the name of a built-in scene ('cbox', 'veach_mis', ...)."""
    try:
        return batch.resolve_scene(name)
    except batch.BatchError as e:
        raise click.UsageError(str(e)) from None


def parse_resolution(value):
    try:
        return batch.parse_resolution(value)
    except batch.BatchError as e:
        raise click.BadParameter(str(e).removeprefix("resolution "), param_hint="--resolution") from None


def check_output(out: Path, formats=FORMATS):
    try:
        batch.check_output(out, formats)
    except batch.BatchError as e:
        raise click.BadParameter(str(e), param_hint="--out") from None


def _define(text):
    if "=" not in text:
        raise click.BadParameter(f"{text!r} is not NAME=VALUE", param_hint="-D")
    k, v = text.split("=", 1)
    return k, v


def _defines(values):
    return dict(_define(d) for d in values)


def _buffers(ctx, param, value):
    names = tuple(b.strip() for b in (value or "").split(",") if b.strip())
    for b in names:
        if b not in BUFFERS:
            raise click.BadParameter(f"unknown buffer {b!r}; choose from {', '.join(BUFFERS)}")
    return names


def _list_of(kind, what):
    def callback(ctx, param, value):
        if value is None:
            return None
        try:
            return positive_list(value, what, kind)
        except batch.BatchError as e:
            raise click.BadParameter(str(e).split(": ", 1)[-1]) from None
    return callback


def _estimators(ctx, param, value):
    try:
        return estimator_list(value)
    except batch.BatchError as e:
        raise click.BadParameter(str(e)) from None


#: how the command line spells a setting where it is not --NAME (flags: --on/--off)
FLAGS = {"russian_roulette": ("--rr/--no-rr",), "hide_emitters": ("--hide-emitters/--show-emitters",),
         "mistake": ("--mistake", "--bug")}
#: the settings every command takes (the film size is --resolution, the buffers are render's)
COMMON_SETTINGS = ("heuristic", "light_selection", "light_samples", "bsdf_samples", "hemisphere",
                   "sampler", "max_depth", "rr_depth",
                   "russian_roulette", "hide_emitters", "seed", "mistake", "threads")


#: the word on the command line for None, where a setting's default is not None
NONE_WORDS = {"sampler": "scene"}


def setting_option(name: str, **overrides):
    """The click option of a renderer setting, from renderer.Settings.options(): its
    choices or range, its default and its help."""
    o = renderer.Settings.options()[name]
    kw = {"default": o.default, "help": o.help}
    meaning = [f"{k}: {v}" for k, v in o.special.items()]
    if o.kind == "choice":
        kw["type"] = click.Choice(o.choices)
        if o.none is not None and o.default is not None:
            # a setting whose default is a choice but may be None: a word of its own for None
            word = NONE_WORDS.get(name, "none")
            kw["type"] = click.Choice([*o.choices, word])
            kw["callback"] = lambda ctx, param, value: None if value == word else value
            meaning.append(f"{word}: {o.none}")
    elif o.kind == "int":
        kw["type"] = int if o.special else click.IntRange(o.minimum, o.maximum)
    if o.none is not None and o.default is None:
        meaning.append(f"default: {o.none}")
    elif o.kind != "bool":
        kw["show_default"] = True
    if o.kind == "bool" and o.default is not None:
        meaning.append("default: " + ("on" if o.default else "off"))
    if meaning:
        kw["help"] += f" ({'; '.join(meaning)})"
    if o.kind == "int" and o.special:
        kw["callback"] = _checked(o)
    kw.update(overrides)
    return click.option(*FLAGS.get(name, ("--" + name.replace("_", "-"),)), name, **kw)


def _checked(option):
    """A callback refusing what the setting refuses, with the setting's own sentence."""
    def callback(ctx, param, value):
        try:
            option.check(value)
        except renderer.SettingsError as e:
            raise click.BadParameter(str(e)) from None
        return value
    return callback


estimator_option = setting_option("estimator")

setting_options = [setting_option(name) for name in COMMON_SETTINGS] + [
    click.option("--resolution", default=None, help="override the film size, WxH"),
    click.option("-D", "defines", multiple=True, help="scene parameter NAME=VALUE (for $NAME)"),
]

def with_options(options):
    def deco(f):
        for opt in reversed(options):
            f = opt(f)
        return f
    return deco


def _settings_from(opts, estimator=None, buffers=()):
    """Settings and the film size from the shared options (consumes them from opts); the
    estimator of render's --estimator (compare and bench take theirs from --estimators)."""
    width, height = parse_resolution(opts.pop("resolution"))
    chosen = {k: opts.pop(k) for k in COMMON_SETTINGS}
    if estimator is not None:
        chosen["estimator"] = estimator
    return renderer.Settings(width=width, height=height, buffers=tuple(buffers), **chosen)


def _progress(quiet):
    return False if quiet else None       # None: a bar when stderr is a terminal


@click.group(context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(renderer.__version__, prog_name="pathlab")
def cli():
    """PathLab: an educational Monte Carlo path tracer."""


@cli.command()
@click.argument("scene")
@click.option("--spp", type=click.IntRange(min=1), default=None, help="samples per pixel (default: the scene's)")
@click.option("--time", "time_budget", type=click.FloatRange(min=0, min_open=True), default=None,
              help="render for this many seconds instead of a fixed spp")
@click.option("--out", "outs", type=click.Path(dir_okay=False, path_type=Path), required=True,
              multiple=True, help="output image: .npy, .exr (with variance / stderr / buffers) or "
                                  ".png; may be given more than once")
@click.option("--exposure", type=float, default=0.0, show_default=True, help="PNG exposure in stops (EV)")
@click.option("--buffers", default="", callback=_buffers,
              help=renderer.Settings.options()["buffers"].help + "; comma-separated")
@click.option("--reference", type=click.Path(path_type=Path), default=None,
              help="a reference image (.npy / .exr), or a built-in scene's name: report the relMSE")
@click.option("--downsample-reference", is_flag=True,
              help="box-filter a larger reference (an integer multiple) down to the render size")
@click.option("--quiet", "-q", is_flag=True, help="no progress bar")
@estimator_option
@with_options(setting_options)
def render(scene, spp, time_budget, outs, exposure, buffers, reference, downsample_reference,
           quiet, estimator, defines, **opts):
    """Render SCENE (an XML file or a built-in scene name) to OUT and OUT.json.

    An .exr holds the mean (RGB), variance, stderr and the --buffers layers: emitted, direct,
    indirect (Le, Ld, Li); bounce0.. (paths of 1, 2, ... segments); strategy_light,
    strategy_bsdf and, under MIS, mis_weight_light / mis_weight_bsdf (the mean MIS weight
    of each strategy per pixel). .png and .npy write those layers beside the image as
    OUT.LAYER.png|npy."""
    path = resolve_scene(scene)
    for out in outs:
        check_output(out)
    if spp is not None and time_budget is not None:
        raise click.UsageError("give --spp or --time, not both")
    settings = _settings_from(opts, estimator, buffers)
    res = batch.render(path, settings, spp=spp, time=time_budget, out=list(outs), exposure=exposure,
                       defaults=_defines(defines), reference=reference,
                       downsample_reference=downsample_reference, progress=_progress(quiet))
    h, w = res.image.shape[:2]
    note = f", relMSE {res.relmse:.4g}" if res.relmse is not None else ""
    for out in outs:
        click.echo(f"{out}: {w}x{h}, {res.spp} spp, {res.seconds:.2f} s{note}"
                   + (" (interrupted)" if res.interrupted else ""), err=True)
    if res.interrupted:
        sys.exit(130)


@cli.command()
@click.argument("scene")
@click.option("--estimators", default="bsdf,nee,mis", show_default=True, callback=_estimators,
              help="the rows, comma-separated")
@click.option("--spp", "spp_list", default="1,4,16", show_default=True, callback=_list_of(int, "--spp"),
              help="the columns: samples per pixel, comma-separated")
@click.option("--equal-time", default=None, callback=_list_of(float, "--equal-time"),
              help="the columns are time budgets instead of --spp: seconds, comma-separated")
@click.option("--reference", type=click.Path(path_type=Path), default=None,
              help="reference image (.npy / .exr), or a built-in scene's name: relMSE and HDR-FLIP "
                   "under each cell")
@click.option("--downsample-reference", is_flag=True,
              help="box-filter a larger reference (an integer multiple) down to the render size")
@click.option("--out", type=click.Path(dir_okay=False, path_type=Path), required=True,
              help="the grid, a .png (and OUT.json with the figures)")
@click.option("--exposure", type=float, default=0.0, show_default=True, help="exposure in stops (EV)")
@click.option("--flip-maps", is_flag=True,
              help="with --reference: each cell's FLIP error map as OUT_flip_<estimator>_<column>.png")
@click.option("--quiet", "-q", is_flag=True, help="no progress bar")
@with_options(setting_options)
def compare(scene, estimators, spp_list, equal_time, reference, downsample_reference, out,
            exposure, flip_maps, quiet, defines, **opts):
    """A labelled grid of SCENE: rows estimators, columns spp (or --equal-time seconds),
    all with the same seed; relMSE and HDR-FLIP under each cell with --reference."""
    if flip_maps and reference is None:
        raise click.UsageError("--flip-maps needs --reference")
    path = resolve_scene(scene)
    check_output(out, (".png",))
    settings = _settings_from(opts)
    res = batch.compare(path, estimators, spp_list, equal_time=equal_time, reference=reference,
                        downsample_reference=downsample_reference, out=out, exposure=exposure,
                        settings=settings, defaults=_defines(defines), progress=_progress(quiet),
                        flip_maps=flip_maps)
    click.echo(f"{'estimator':<16} {'column':>8} {'spp':>6} {'seconds':>8} {'relMSE':>10} {'FLIP':>8}")
    for c in res.cells:
        col = column_label(res.mode, c["column"])
        err = f"{c['relmse']:.4g}" if c["relmse"] is not None else "-"
        fl = f"{c['flip']:.4f}" if c["flip"] is not None else "-"
        click.echo(f"{c['label']:<16} {col:>8} {c['spp']:>6} {c['seconds']:>8.2f} {err:>10} {fl:>8}")
    click.echo(f"{out}: {len(res.rows)}x{len(res.columns)} grid", err=True)


@cli.command()
@click.argument("scene")
@click.option("--reference", type=click.Path(path_type=Path), required=True,
              help="reference image (.npy / .exr) of the same size, or a built-in scene's name")
@click.option("--downsample-reference", is_flag=True,
              help="box-filter a larger reference (an integer multiple) down to the render size")
@click.option("--estimators", default="bsdf,nee,mis", show_default=True, callback=_estimators,
              help="comma-separated")
@click.option("--budget", type=click.FloatRange(min=0, min_open=True), default=10.0, show_default=True,
              help="seconds of rendering per estimator")
@click.option("--max-spp", type=click.IntRange(min=1), default=None, help="stop each series at this spp")
@click.option("--peer", type=click.Choice(batch.PEERS), default=None,
              help="also measure another renderer on the same scene (needs Mitsuba 3 installed)")
@click.option("--peer-variant", default="auto", show_default=True,
              help="Mitsuba variant (auto: llvm_ad_rgb if it works, else scalar_rgb)")
@click.option("--out", type=click.Path(file_okay=False, path_type=Path), required=True,
              help="folder for bench.csv, bench.json and bench.png (created if missing)")
@click.option("--quiet", "-q", is_flag=True, help="no progress bar")
@with_options(setting_options)
def bench(scene, reference, downsample_reference, estimators, budget, max_spp, peer, peer_variant,
          out, quiet, defines, **opts):
    """relMSE against seconds and against spp for each estimator (CSV, JSON and a log-log
    plot with the 1/N guide and the efficiency table 1 / (relMSE × seconds))."""
    path = resolve_scene(scene)
    settings = _settings_from(opts)
    res = batch.bench(path, reference, estimators, budget, out=out, peer=peer,
                      peer_variant=peer_variant, max_spp=max_spp, settings=settings,
                      defaults=_defines(defines), downsample_reference=downsample_reference,
                      progress=_progress(quiet))
    click.echo(f"{'estimator':<26} {'spp':>6} {'seconds':>8} {'relMSE':>10} {'slope':>6} {'efficiency':>11}")
    for s in res.summary:
        slope = "–" if s["slope"] is None else f"{s['slope']:.2f}"
        click.echo(f"{s['label']:<26} {s['spp']:>6} {s['seconds']:>8.2f} {s['relmse']:>10.4g} "
                   f"{slope:>6} {s['efficiency']:>11.4g}")
    click.echo(f"{out}: bench.csv, bench.json, bench.png" + (" (interrupted)" if res.interrupted else ""),
               err=True)
    if res.interrupted:
        sys.exit(130)


@cli.command()
@click.argument("spec", type=click.Path(dir_okay=False, path_type=Path))
@click.option("--out", type=click.Path(file_okay=False, path_type=Path), required=True,
              help="folder for the images and index.json / index.csv (created if missing)")
@click.option("--workers", type=click.IntRange(min=1), default=None,
              help="local worker processes (default: one per core; 1: in this process)")
@click.option("--scheduler", default=None, help="address of a running Dask scheduler, e.g. tcp://host:8786")
@click.option("--quiet", "-q", is_flag=True, help="no progress bar")
def sweep(spec, out, workers, scheduler, quiet):
    """Render every scene x settings x spp of SPEC (.toml or .json) into OUT.

    Each image is rendered in chunks of passes with their own seeds, merged in chunk order:
    the images are bit-identical however many workers ran them. SPEC keys: scenes, spp,
    seed, chunk, resolution, formats, exposure, buffers, defines, references,
    downsample_reference, and [settings] (lists are swept)."""
    if workers is not None and scheduler is not None:
        raise click.UsageError("give --workers or --scheduler, not both")
    res = batch.sweep(spec, out, workers=workers, scheduler=scheduler, progress=_progress(quiet))
    click.echo(f"{res.out}: {len(res.jobs)} of {res.index['jobs_planned']} images, index.json, index.csv"
               + (" (interrupted)" if res.interrupted else ""), err=True)
    if res.interrupted:
        sys.exit(130)


def _server_limits(command):
    """The server's limits as options, with their defaults and help (server.LIMITS, which
    `python -m server` reads too)."""
    for limit in reversed(server.LIMITS):
        kind = (click.IntRange(limit.minimum) if limit.type is int else click.FloatRange(min=limit.minimum))
        command = click.option(limit.flag, limit.name, type=kind, default=limit.default, show_default=True,
                               help=limit.help)(command)
    return command


@cli.command()
@click.option("--host", default=server.HOST, show_default=True,
              help="address to bind; 0.0.0.0 serves the network (a warning says so)")
@click.option("--port", type=click.IntRange(1, 65535), default=server.PORT, show_default=True)
@click.option("--scene", default=server.SCENE, show_default=True,
              help="the scene shown first: a name from the scene folders or an XML path")
@click.option("--scene-dir", "scene_dirs", multiple=True, type=click.Path(file_okay=False),
              help="a folder of scenes to offer (repeatable; default: the built-in scenes)")
@_server_limits
@click.option("--lecture", type=click.Path(dir_okay=False),
              help="a lecture file (JSON: the steps ← and → go through in presentation mode); "
                   "default: the built-in lecture")
@click.option("--scene-uploads", type=click.Choice(server.UPLOAD_MODES), default="loopback", show_default=True,
              help="who may open a scene of their own from the page: pages on this machine, all, none")
def serve(host, port, scene, scene_dirs, lecture, scene_uploads, **limits):
    """Start the web viewer (open http://HOST:PORT in a browser; add ?instructor=1 for the
    panel of connected viewers and renders)."""
    server.serve(host=host, port=port, scene=scene, scene_dirs=list(scene_dirs) or None, lecture=lecture,
                 scene_uploads=scene_uploads, **limits)


def _fail(message, code=2):
    message = " ".join(str(message).split()) or "failed"
    click.echo(f"pathlab: error: {message}", err=True)
    sys.exit(code)


def main(argv=None):
    try:
        cli.main(args=argv, prog_name="pathlab", standalone_mode=False)
    except click.exceptions.Abort as e:
        interrupted = isinstance(e.__cause__, KeyboardInterrupt)
        click.echo("pathlab: interrupted; nothing written" if interrupted else "pathlab: aborted", err=True)
        sys.exit(130)
    except KeyboardInterrupt:
        click.echo("pathlab: interrupted; nothing written", err=True)
        sys.exit(130)
    except click.ClickException as e:
        _fail(e.format_message(), e.exit_code or 2)
    except PathLabError as e:
        _fail(e)
    except (OSError, ValueError) as e:
        _fail(e)
    except SystemExit:
        raise
    except Exception as e:  # noqa: BLE001 - one line, not a traceback; PATHLAB_DEBUG shows it
        if os.environ.get("PATHLAB_DEBUG"):
            raise
        _fail(f"{type(e).__name__}: {e} (set PATHLAB_DEBUG=1 for the traceback)", 1)


if __name__ == "__main__":
    main()
