"""Checks of the pipeline config that its JSON schema cannot make, before any job.

`prepare` runs before the schema (workflow/schemas/config.schema.yaml): the config files
read again with granular1d.pipeline.yamlfile (a key given twice is refused: Snakemake's loader
keeps the last one), numbers written 5e1 read as numbers (YAML 1.1 reads them as
strings), integral floats of integer keys made ints (1e9, 2.0: the schema's "integer"
admits 2.0, range() does not), NaN and infinities refused (scenes.normalise, which the
CLI's --scene shares), and the fidelity and the
blocks the rules read required. `check` runs after it: ranges given as [start, end]
ordered, what every scene records, and every run of both fidelities (scenes and the onset
sweep) through granular1d.engine.params and the CLI's memory and work bound
(granular1d.engine.cost). Each error names the key and the allowed range. The Snakefile calls both;
so do the tests, in-process.
"""

import itertools

from ..engine import cost
from . import scenes, yamlfile
from .scenes import normalise
from ..errors import ConfigError
from ..stats.fit import check_window
from ..engine.params import check_seed
from ..engine.runner import check_params, check_segments

FIDELITIES = ("quick", "paper")
# blocks of config/config.yaml the rules read at parse time, and who reads them
REQUIRED_BLOCKS = {
    "scenes": "every rule",
    "onset": "rule onset and its sweep (workflow/rules/onset_space.smk)",
    "stability": "rule stability and the report",
}
# [start, end] keys of the fit blocks: (key, is a list of such pairs); window_gamma_t is
# checked against every run as well (check_fit_windows)
ORDERED_PAIRS = {"window_grid_gamma_t": True, "fig6_x_range": False}
NEEDED_OBSERVABLE = "temperature"  # every scene's aggregation reads T(t) and its times


def fidelity_missing():
    return ConfigError(
        "fidelity: not set; allowed: quick, paper. config/config.yaml sets paper and each "
        "profile its own (profiles/*/fidelity.yaml); a --configfile on the command line "
        "replaces the profile's: set fidelity in it, or add --config fidelity=quick")


def prepare(config, files=()):
    """Make `config` (Snakemake's, changed in place) ready for the schema; ConfigError
    naming the file or key. `files`: the config files Snakemake read (workflow.configfiles).
    """
    for path in files:
        yamlfile.load(path)  # refuses a key given twice, naming the file and the lines
    for key, reader in REQUIRED_BLOCKS.items():
        if not isinstance(config.get(key), dict):
            raise ConfigError(f"{key}: block missing or not a mapping; {reader} needs it "
                              "(see the shipped config/config.yaml)")
    for key, value in list(config.items()):
        config[key] = normalise(value, key)
    if "fidelity" not in config:
        raise fidelity_missing()
    if "seed" in config:
        check_seed(config["seed"])
    return config


def check(config):
    """After the schema: every [start, end] of the fit blocks ordered, every scene
    recording what its aggregation reads, every run checked; ConfigError naming the key."""
    check_blocks(config)
    check_runs(config)
    check_fit_windows(config)
    check_onset(config)


def check_blocks(config):
    """Fit ranges ordered, observables, `expect` cases; ConfigError naming the key."""
    for name, block in config["scenes"].items():
        where = f"scenes.{name}"
        if NEEDED_OBSERVABLE not in block.get("observables", [NEEDED_OBSERVABLE]):
            raise ConfigError(f"{where}.observables = {block['observables']}: must include "
                              f"{NEEDED_OBSERVABLE!r} (every scene's tables and figures read "
                              "T(t) and its sample times)")
        fit = block.get("fit", {})
        for sub, settings in [("", fit)] + [(f".{f}", fit[f]) for f in FIDELITIES if f in fit]:
            for key, is_list in ORDERED_PAIRS.items():
                if key not in settings:
                    continue
                pairs = settings[key] if is_list else [settings[key]]
                for i, pair in enumerate(pairs):
                    label = f"{where}.fit{sub}.{key}" + (f"[{i}]" if is_list else "")
                    check_ordered(label, pair)
        for fidelity, cases in block.get("expect", {}).items():
            for case in cases:
                if case not in block["cases"]:
                    raise ConfigError(f"{where}.expect.{fidelity}.{case}: no such case; "
                                      f"allowed: {', '.join(block['cases'])}")


def check_ordered(label, pair):
    """ConfigError unless pair = [start, end] with start < end."""
    start, end = pair
    if not start < end:
        raise ConfigError(f"{label} = {list(pair)}: must be [start, end] with start < end")


def check_runs(config):
    """Every run of every scene, both fidelities (a broken quick block cannot hide behind a
    paper run): parameters, segments, the CLI's memory and work bound."""
    for name, block in config["scenes"].items():
        for fidelity in block["lengths"]:
            for case in block["cases"]:
                observables = block.get("observables", [])
                try:
                    params = scenes.run_params(config, name, case, fidelity)
                    check_segments(block["engine"], params,
                                   scenes.run_segments(config, name, case, fidelity),
                                   observables)
                    cost.check_cost(block["engine"],
                                    check_params(block["engine"], params, observables))
                except ConfigError as err:
                    raise ConfigError(f"scenes.{name}.cases.{case} ({fidelity}): {err}") from None


def onset_run(block, point, fidelity):
    """Run parameters of one point of the onset sweep (workflow/rules/onset_space.smk)."""
    t_end = block["lengths"][fidelity]["t_end"]
    return {**block["params"], **point, "t_end": t_end, "sample_dt": t_end}


def check_onset(config):
    """Every point of both fidelities' onset spaces, as check_runs: parameters, then the
    CLI's memory and work bound per run."""
    block = config["onset"]
    for fidelity, space in block["space"].items():
        for values in itertools.product(*space.values()):
            point = dict(zip(space, values))
            try:
                cost.check_cost("rigid", check_params("rigid", onset_run(block, point, fidelity)))
            except ConfigError as err:
                raise ConfigError(f"onset ({fidelity}, {point}): {err}") from None


def fit_settings(config, name, fidelity):
    """A scene's fit block for a fidelity: its `quick`/`paper` entry, or the shared block."""
    fit = config["scenes"][name].get("fit", {})
    per_fidelity = set(FIDELITIES) & set(fit)
    if not per_fidelity:
        return fit
    if fidelity not in fit:
        raise ConfigError(f"scenes.{name}.fit: has {', '.join(sorted(per_fidelity))} but no "
                          f"{fidelity} block")
    return fit[fidelity]


def check_fit_windows(config):
    """Fixed fit windows ordered and inside every case's run (in gamma t)."""
    for name, block in config["scenes"].items():
        if "fit" not in block:
            continue
        for fidelity in block["lengths"]:
            window = fit_settings(config, name, fidelity).get("window_gamma_t")
            if window is None:
                continue
            for case in block["cases"]:
                p = scenes.run_params(config, name, case, fidelity)
                end = p["gamma"] * p["t_end"] if p.get("gamma", 0) > 0 and "t_end" in p else None
                try:
                    check_window("window_gamma_t", window, end)
                except ConfigError as err:
                    raise ConfigError(f"scenes.{name}.fit.{fidelity} (case {case}): "
                                      f"{err}") from None
