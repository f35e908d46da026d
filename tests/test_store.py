"""HDF5 runs: provenance attributes, bit-identical replicas, no partial files."""
import h5py
import numpy as np
import pytest

from granular1d.engine import store
from granular1d.engine.runner import replica_seed, run_case

PARAMS = {"N": 50, "t_end": 20.0, "sample_dt": 0.5, "thermostat": "stochastic"}
OBS = ["temperature", "com", "speed_hist"]


def run_rigid(replica, out, scene="s", case="c"):
    return run_case(engine="rigid", run_params=PARAMS, observables=OBS, base_seed=7,
                    scene_name=scene, case=case, replica=replica, out=out)


def datasets(path):
    with h5py.File(path, "r") as f:
        return {name: f["series"][name][()] for name in f["series"]}


def test_same_seed_gives_identical_datasets(tmp_path):
    a = run_rigid(3, tmp_path / "a.h5")
    run_rigid(3, tmp_path / "b.h5")
    da, db = datasets(tmp_path / "a.h5"), datasets(tmp_path / "b.h5")
    assert set(da) == {"t", "T", "com", "speed_hist", "speed_hist_edges"}
    for name in da:
        assert np.array_equal(da[name], db[name])
    assert a["counts"]["collisions"] > 0


def test_replicas_and_cases_are_independent_streams(tmp_path):
    run_rigid(0, tmp_path / "0.h5")
    run_rigid(1, tmp_path / "1.h5")
    assert not np.array_equal(datasets(tmp_path / "0.h5")["T"], datasets(tmp_path / "1.h5")["T"])
    assert replica_seed(7, "s", "c", 0).entropy == replica_seed(7, "s", "d", 0).entropy
    assert replica_seed(7, "s", "c", 0).spawn_key != replica_seed(7, "s", "d", 0).spawn_key


def test_provenance_attributes(tmp_path):
    run_rigid(2, tmp_path / "r.h5", scene="scene", case="case")
    series, attrs, params = store.read_run(tmp_path / "r.h5")
    for key in ("package_version", "git_commit", "wall_s", "base_seed", "spawn_key",
                "count_collisions", "param_N", "params_json", "observables"):
        assert key in attrs
    assert params["N"] == 50 and attrs["replica"] == 2 and attrs["scene"] == "scene"


def test_interrupted_write_leaves_no_file(tmp_path):
    class Boom(dict):
        def items(self):
            raise KeyboardInterrupt

    result = {"series": Boom(), "counts": {}, "attrs": {}, "params": {}}
    with pytest.raises(KeyboardInterrupt):
        store.write_run(tmp_path / "x.h5", result, {})
    assert list(tmp_path.iterdir()) == []


def test_atomic_write_keeps_the_old_file_until_the_new_one_is_whole(tmp_path):
    """The one atomic write of run files, checkpoints, tables and figures: a failure, a
    Ctrl-C included, leaves the previous content and no temporary; success replaces it."""
    path = tmp_path / "out" / "t.csv"
    with store.atomic_write(path) as tmp:
        assert tmp.parent == path.parent and tmp.suffix == ".csv" and tmp != path
        tmp.write_text("old")
    for error in (KeyboardInterrupt, OSError):
        with pytest.raises(error), store.atomic_write(path) as tmp:
            tmp.write_text("half")
            raise error
        assert path.read_text() == "old" and list(path.parent.iterdir()) == [path]
    with store.atomic_write(path) as tmp:
        tmp.write_text("new")
    assert path.read_text() == "new" and list(path.parent.iterdir()) == [path]
