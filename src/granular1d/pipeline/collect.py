"""Gathering run files for an aggregation step: replicas grouped by case, each checked.

Every file is read with its checksums verified (store.read_run) and must be the run its
path names, results/{fidelity}/runs/{scene}/{case}/seed{replica}.h5: a file copied over
another replica's path, or made with other parameters than the config gives that
replica, is refused with an error naming the file and the mismatch.
"""

import json
import re
from pathlib import Path

import numpy as np

from . import scenes
from ..errors import ConfigError, RunFileError
from ..engine.params import resolve
from ..engine.store import read_run

RUN_PATH = re.compile(r"(?:^|/)(?P<fidelity>[^/]+)/runs/(?P<scene>[^/]+)/(?P<case>[^/]+)/"
                      r"seed(?P<replica>\d+)\.h5$")


def path_identity(path):
    """{fidelity, scene, case, replica} a run file's path names, or None off the layout."""
    match = RUN_PATH.search(Path(path).as_posix())
    if match is None:
        return None
    ident = match.groupdict()
    ident["replica"] = int(ident["replica"])
    return ident


def expected_run(config, fidelity, scene, case, replica):
    """(attributes, completed parameters) the config gives a pipeline replica."""
    rep = scenes.replica(config, scene, case, replica, fidelity)
    params = resolve(rep["engine"], rep["params"], rep["observables"])
    attrs = {"fidelity": fidelity, "scene": scene, "case": case, "replica": replica,
             "engine": rep["engine"], "base_seed": rep["base_seed"],
             "observables": json.dumps(rep["observables"]),
             # the layout: a run in segments keeps per-segment series the scene's step reads
             "segments": rep["segments"]}
    return attrs, params


def check_run(path, attrs, params, config=None):
    """Refuse a run file whose attributes disagree with its path or, given the pipeline's
    config, whose parameters, seed or observables are not the config's for that replica."""
    ident = path_identity(path)
    if ident is None:
        if config is None:
            return
        raise RunFileError(f"{path}: not a pipeline run path "
                           "(.../{fidelity}/runs/{scene}/{case}/seed{replica}.h5)")
    for key, value in ident.items():
        if attrs.get(key) != value:
            raise RunFileError(f"{path}: attribute {key} = {attrs.get(key)!r} but the path "
                               f"says {value!r}; the file belongs elsewhere: rerun this replica")
    if config is None:
        return
    try:
        want_attrs, want_params = expected_run(config, **ident)
    except ConfigError as err:
        raise RunFileError(f"{path}: not a replica of the config: {err}") from None
    for key, value in want_attrs.items():
        if attrs.get(key) != value:
            raise RunFileError(f"{path}: attribute {key} = {attrs.get(key)!r} but the config "
                               f"gives {value!r}: rerun this replica")
    for key in sorted(set(want_params) | set(params)):
        if params.get(key) != want_params.get(key):
            raise RunFileError(f"{path}: parameter {key} = {params.get(key)!r} but the config "
                               f"gives {want_params.get(key)!r}: rerun this replica")


def runs_by_case(paths, config=None):
    """{case: [(series, attrs, params), ...]} in the order of `paths`, every file checked
    (check_run; pass the pipeline's config, `snakemake.config`, to check parameters)."""
    runs = {}
    seen = {}
    for path in paths:
        series, attrs, params = read_run(path)
        check_run(path, attrs, params, config)
        key = (attrs.get("scene"), attrs.get("case"), attrs.get("replica"))
        if key in seen:
            raise RunFileError(f"{path}: the same replica {key} as {seen[key]}")
        seen[key] = path
        runs.setdefault(attrs["case"], []).append((series, attrs, params))
    return runs


def cooling_curves(reps):
    """[(t, T), ...] of a case's replicas, without t = 0 (log-log fits)."""
    out = []
    for series, _, _ in reps:
        keep = series["t"] > 0
        out.append((series["t"][keep], series["T"][keep]))
    return out


def wall_seconds(reps):
    """Total wall time of a case's replicas (engine call, from the run files)."""
    return float(sum(attrs["wall_s"] for _, attrs, _ in reps))


def velocity_snapshots(series, params):
    """[(t, v)] of the velocities a run stored: its final state (`final_state`), or the
    state at the end of every segment where a run in segments kept them per segment
    (segment_v_final: runs made before granular1d.engine.segments stored the last one as
    v_final)."""
    if "segment_v_final" in series:
        return list(zip(np.asarray(series["segment_t_end"], dtype=float),
                        np.asarray(series["segment_v_final"], dtype=float)))
    return [(float(params["t_end"]), np.asarray(series["v_final"], dtype=float))]
