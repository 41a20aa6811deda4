"""One home for every setting: renderer.Settings' options (defaults, choices, ranges, what
None means), the mistakes' prerequisites and Settings.resolved; the command line's options
and the server's schema made from them, with the server's own bounds and nothing else."""
from __future__ import annotations

import dataclasses

import click
import pytest
from pydantic import ValidationError

from renderer import MAX_BOUNCE_BUFFERS, MISTAKE_NEEDS, MISTAKES, Settings, SettingsError

from common import builtin_scene

OPTIONS = Settings.options()


def test_every_field_is_an_option_with_the_fields_default():
    # but the camera a viewer moves (nine numbers, checked by check_look_at; not an option)
    assert list(OPTIONS) == [f.name for f in dataclasses.fields(Settings) if f.name != "look_at"]
    assert Settings().look_at is None
    default = Settings()
    for name, o in OPTIONS.items():
        assert getattr(default, name) == o.default, name
        assert o.help and o.kind in ("choice", "int", "bool", "names"), name
        o.check(o.default)


@pytest.mark.parametrize("name, good, bad", [
    ("max_depth", [-1, 1, 64, 10**6, None], [0, -2, 1.5, True, "3"]),
    ("rr_depth", [1, 5, None], [0, -1, 2.0]),
    ("seed", [0, 2**40], [-1, None, False]),
    ("width", [1, 16384, None], [0, 16385]),
    ("threads", [1, 64, None], [0, 65]),
    ("wave_size", [256, 1 << 22], [255, (1 << 22) + 1, None]),
    ("russian_roulette", [True, False], [1, None, "yes"]),
    ("hide_emitters", [True, False, None], [0]),
    ("estimator", ["bsdf", "nee", "mis"], ["BSDF", None]),
    ("mistake", [None, *MISTAKES], ["bug", ""]),
    ("buffers", [(), ("direct", "bounces")], [("nope",), "direct"]),
])
def test_each_setting_takes_its_range_and_refuses_the_rest_with_a_sentence(name, good, bad):
    for v in good:
        kw = {name: v, "mistake": None} if name != "mistake" else {name: v}
        Settings(**kw)
    for v in bad:
        with pytest.raises(SettingsError, match=name.removesuffix("s")):
            Settings(**{name: v})


def test_a_list_of_buffers_is_kept_as_a_tuple():
    st = Settings(buffers=["direct", "emitted"])
    assert st.buffers == ("direct", "emitted") and hash(st) == hash(Settings(buffers=("direct", "emitted")))


def test_each_mistake_means_something_exactly_where_its_needs_say():
    """Every estimator × hemisphere × Russian roulette: Settings accepts a mistake exactly
    where MISTAKE_NEEDS allows it (the table the page greys its choices out by)."""
    assert set(MISTAKE_NEEDS) <= set(MISTAKES)
    for mistake in MISTAKES:
        needs = MISTAKE_NEEDS.get(mistake, {})
        for est in OPTIONS["estimator"].choices:
            for hemi in OPTIONS["hemisphere"].choices:
                for rr in (True, False):
                    kw = {"estimator": est, "hemisphere": hemi, "russian_roulette": rr}
                    allowed = all(kw[k] in v for k, v in needs.items())
                    if allowed:
                        Settings(mistake=mistake, **kw)
                    else:
                        with pytest.raises(SettingsError, match="means nothing"):
                            Settings(mistake=mistake, **kw)


def test_resolved_takes_the_scenes_values_where_a_setting_says_none():
    sc = builtin_scene("cbox")
    integ, sensor = sc.integrator, sc.sensor
    eff = Settings().resolved(sc)
    assert (eff.max_depth, eff.rr_depth, eff.hide_emitters) == (integ.max_depth, integ.rr_depth,
                                                                 integ.hide_emitters)
    assert (eff.width, eff.height) == (sensor.width, sensor.height)
    mine = Settings(max_depth=3, rr_depth=2, hide_emitters=not integ.hide_emitters, width=20,
                    mistake="no-cosine").resolved(sc)
    assert (mine.max_depth, mine.rr_depth, mine.hide_emitters, mine.width, mine.height) == (
        3, 2, not integ.hide_emitters, 20, sensor.height)
    assert mine.mistake == "no-cosine" and mine.resolved(sc) == mine


def test_the_command_lines_options_are_the_settings_options():
    from pathlab.cli import COMMON_SETTINGS, NONE_WORDS, cli
    for command in ("render", "compare", "bench"):
        params = {p.name: p for p in cli.commands[command].params}
        for name in COMMON_SETTINGS + (("estimator",) if command == "render" else ()):
            p, o = params[name], OPTIONS[name]
            assert p.default == o.default, (command, name)
            if o.kind == "choice":
                # a choice whose default is not None takes a word of its own for None
                none_word = (NONE_WORDS.get(name, "none"),) if o.none and o.default is not None else ()
                assert tuple(p.type.choices) == o.choices + none_word, (command, name)
                if none_word:
                    assert p.process_value(click.Context(cli.commands[command]), none_word[0]) is None
            if isinstance(p.type, click.IntRange):
                assert (p.type.min, p.type.max) == (o.minimum, o.maximum)
    assert {"--mistake", "--bug"} <= set(params["mistake"].opts)


def test_the_servers_schema_is_the_settings_options_within_the_servers_bounds():
    from server import protocol as P
    fields = P.RenderSettings.model_fields
    options = P.page_options()
    assert list(fields) == list(options)
    for name, o in options.items():
        assert fields[name].default == OPTIONS[name].default == o.default
        assert o.maximum == P.PAGE_BOUNDS.get(name, {}).get("maximum", OPTIONS[name].maximum)
        if o.kind == "int":          # the bounds are the validator's: one past each is refused
            low = min([o.minimum, *o.special])
            P.RenderSettings(**{name: low})
            for v in ([low - 1] + ([o.maximum + 1] if o.maximum is not None else [])):
                with pytest.raises(ValidationError):
                    P.RenderSettings(**{name: v})
    schema = P.settings_schema()
    assert schema["max_bounces"] == MAX_BOUNCE_BUFFERS
    assert set(schema["mistakes"]) == set(MISTAKES)
    assert schema["mistakes"]["no-mis-weights"] == {"rule": MISTAKES["no-mis-weights"],
                                                    "needs": {"estimator": ["mis"]}}
    st = Settings(**P.renderer_values(P.RenderSettings(seed=7, max_depth=3)))
    assert (st.seed, st.max_depth) == (7, 3)
    assert P.RenderSettings(**P.page_values(st)) == P.RenderSettings(seed=7, max_depth=3)
