"""Files you can trust: checksums verified on read, errors naming the file, each run file
checked against its path and the config, group-readable files, units on every dataset."""
import os
import shutil
import stat

import h5py
import numpy as np
import pytest

from granular1d.pipeline import collect
from granular1d.engine import store
from granular1d.errors import RunFileError
from granular1d.engine.runner import run_case
from granular1d.pipeline.scenes import replica

CONFIG = {
    "fidelity": "quick",
    "seed": 11,
    "scenes": {
        "mini": {
            "engine": "rigid",
            "observables": ["temperature", "final_state"],
            "params": {"N": 20, "L": 1.0, "T0": 1.0},
            "cases": {"gauss": {"thermostat": "gaussian"}, "stoch": {"thermostat": "stochastic"}},
            "lengths": {"quick": {"t_end": 5.0, "sample_dt": 0.5, "replicas": 2},
                        "paper": {"t_end": 50.0, "sample_dt": 0.5, "replicas": 2}},
        }
    },
}


def pipeline_file(root, case, k, config=CONFIG, fidelity="quick"):
    """Write replica k of a case where the pipeline would, the way its simulate rule does."""
    rep = replica(config, "mini", case, k, fidelity)
    path = root / fidelity / "runs" / "mini" / case / f"seed{k}.h5"
    run_case(engine=rep["engine"], run_params=rep["params"], observables=rep["observables"],
             base_seed=rep["base_seed"], scene_name="mini", case=case, replica=k, out=path,
             extra_attrs={"fidelity": fidelity})
    return path


@pytest.fixture
def runs(tmp_path):
    return [pipeline_file(tmp_path, case, k) for case in ("gauss", "stoch") for k in (0, 1)]


def test_intact_pipeline_files_pass_every_check(runs):
    got = collect.runs_by_case(runs, CONFIG)
    assert sorted(got) == ["gauss", "stoch"] and all(len(reps) == 2 for reps in got.values())


def test_truncated_file_names_the_file(runs):
    path = runs[0]
    size = path.stat().st_size
    with open(path, "r+b") as f:
        f.truncate(size // 2)
    with pytest.raises(RunFileError, match=f"^{path}: cannot read run file: .*truncated"):
        collect.runs_by_case(runs, CONFIG)


def test_bytes_overwritten_in_place_fail_the_fletcher32_check(runs):
    path = runs[1]
    with h5py.File(path, "r") as f:
        ds = f["series/T"]
        assert ds.fletcher32
        info = ds.id.get_chunk_info(0)
    with open(path, "r+b") as f:  # the T series' bytes on disk, edited behind HDF5's back
        f.seek(info.byte_offset + 8)
        f.write(np.float64(0.586).tobytes() * 4)
    with pytest.raises(RunFileError, match=f"^{path}: series/T: the fletcher32 checksum fails"):
        store.read_run(path)


def test_dataset_rewritten_through_hdf5_fails_the_stored_hash(runs):
    path = runs[2]
    with h5py.File(path, "r+") as f:  # h5py refreshes fletcher32, not our sha256
        f["series/T"][3:6] = 0.586
    with pytest.raises(RunFileError, match=f"^{path}: series/T: checksum mismatch"):
        collect.runs_by_case(runs, CONFIG)


def test_file_copied_over_another_replica_is_refused(runs):
    shutil.copyfile(runs[0], runs[1])  # gauss seed0 over gauss seed1
    with pytest.raises(RunFileError, match=(f"^{runs[1]}: attribute replica = 0 but the path "
                                            "says 1")):
        collect.runs_by_case(runs, CONFIG)
    shutil.copyfile(runs[0], runs[3])  # over stoch seed1: another case
    with pytest.raises(RunFileError, match=f"^{runs[3]}: attribute case = 'gauss'"):
        collect.runs_by_case(runs[2:], CONFIG)


def test_parameters_or_fidelity_other_than_the_configs_are_refused(tmp_path, runs):
    changed = {**CONFIG, "scenes": {"mini": {**CONFIG["scenes"]["mini"],
                                             "params": {"N": 21, "L": 1.0, "T0": 1.0}}}}
    with pytest.raises(RunFileError, match=f"^{runs[0]}: parameter N = 20 but the config "
                                           "gives 21"):
        collect.runs_by_case(runs, changed)
    paper = tmp_path / "paper" / "runs" / "mini" / "gauss" / "seed0.h5"
    paper.parent.mkdir(parents=True)
    shutil.copyfile(runs[0], paper)  # a quick run filed as a paper run
    with pytest.raises(RunFileError, match="attribute fidelity = 'quick' but the path says "
                                           "'paper'"):
        collect.runs_by_case([paper], CONFIG)
    with pytest.raises(RunFileError, match="seed = 11 but the config gives 12"):
        collect.runs_by_case(runs, {**CONFIG, "seed": 12})


def test_run_files_are_group_readable(tmp_path):
    old = os.umask(0o022)
    try:
        path = pipeline_file(tmp_path, "gauss", 0)
    finally:
        os.umask(old)
    assert stat.S_IMODE(path.stat().st_mode) == 0o644


def test_every_dataset_has_unit_description_and_checksum(runs):
    with h5py.File(runs[0], "r") as f:
        assert set(f["series"]) == {"t", "T", "x_final", "v_final"}
        for name, ds in f["series"].items():
            assert ds.attrs["unit"] and ds.attrs["description"] != "undocumented recording"
            assert ds.attrs["sha256"] == store.array_sha256(ds[()]) and ds.fletcher32
        assert f["series/t"].attrs["unit"] == "L sqrt(m / kB T_wall)"
        assert f["series/T"].attrs["unit"] == "T_wall"


def test_every_dataset_an_engine_writes_is_in_the_registry(rng):
    """A new recording needs its entry in the registry (granular1d.engine.observe.DATASETS)."""
    from granular1d.engine import params as tables
    from granular1d.engine import rigid, soft
    from granular1d.engine.observe import DATASETS

    written = set(rigid.simulate({"N": 10, "t_end": 2.0, "sample_dt": 0.5, "thermostat":
                                  "stochastic"}, tables.RIGID_OBSERVABLES, rng)["series"])
    base = {"N": 10, "rho": 0.5, "gamma": 0.1, "T0": 1.0}
    written |= set(soft.simulate({**base, "thermostat": "wall_particle_nh", "n_steps": 200},
                                 tables.SOFT_OBSERVABLES, rng)["series"])
    written |= set(soft.simulate({**base, "thermostat": "reflecting", "h_mode": "adaptive",
                                  "t_end": 0.5, "sample_dt": 0.1}, ["temperature"], rng)["series"])
    assert written - set(DATASETS) == set()
    assert {"h", "wall_speeds", "profile_T", "wall_v_hist"} <= written


@pytest.mark.parametrize(("name", "value"), [
    ("param_T_wall", 2.0), ("param_N", 21), ("count_collisions", 7), ("wall_s", 1e-3),
    ("spawn_key", "[1, 2]"), ("base_seed", 12), ("params_json", '{"N": 20}'),
    ("git_commit", "0" * 40), ("T_final", 1.5), ("format", 1),
])
def test_an_attribute_edited_after_the_run_is_refused_by_name(runs, name, value):
    """Every root attribute is in the checksummed record (store: record_json, record_sha256)."""
    path = runs[0]
    with h5py.File(path, "r+") as f:
        assert name in f.attrs
        f.attrs[name] = value if f.attrs[name] != value else False
    with pytest.raises(RunFileError, match=f"^{path}: attribute {name} = .* but the "
                                           "checksummed record says"):
        store.read_run(path)


def test_an_attribute_added_or_deleted_or_a_consistent_rewrite_is_refused(runs):
    with h5py.File(runs[0], "r+") as f:
        f.attrs["param_extra"] = 1.0
    with pytest.raises(RunFileError, match=f"^{runs[0]}: attribute param_extra: added after"):
        store.read_run(runs[0])
    with h5py.File(runs[1], "r+") as f:
        del f.attrs["count_collisions"]
    with pytest.raises(RunFileError, match=f"^{runs[1]}: attribute count_collisions: deleted"):
        store.read_run(runs[1])
    with h5py.File(runs[2], "r+") as f:  # the record edited too, its checksum not
        f.attrs["record_json"] = f.attrs["record_json"].replace('"param_N": 20', '"param_N": 2')
        f.attrs["param_N"] = 2
    with pytest.raises(RunFileError, match=f"^{runs[2]}: attribute record_json: checksum"):
        store.read_run(runs[2])
    with h5py.File(runs[3], "r+") as f:  # data and its sha256 attribute rewritten together
        f["series/T"][0] = 0.5
        f["series/T"].attrs["sha256"] = store.array_sha256(f["series/T"][()])
    with pytest.raises(RunFileError, match=f"^{runs[3]}: series/T: checksum mismatch"):
        store.read_run(runs[3])


def test_a_file_without_the_attribute_record_is_refused(runs):
    with h5py.File(runs[0], "r+") as f:  # what format 1 wrote
        for name in ("record_json", "record_sha256", "series_sha256", "format"):
            del f.attrs[name]
    with pytest.raises(RunFileError, match=f"^{runs[0]}: no attribute record \\(format 1"):
        store.read_run(runs[0])


def test_the_record_reads_back_what_was_written(runs):
    series, attrs, params = store.read_run(runs[0])
    with h5py.File(runs[0], "r") as f:
        assert attrs["format"] == store.FORMAT == 2
        assert attrs["param_T_wall"] == params["T_wall"] == f.attrs["param_T_wall"]
        assert attrs["count_collisions"] == f.attrs["count_collisions"] > 0
        assert set(attrs) == set(f.attrs) - {"record_json", "record_sha256"}


def test_a_file_of_another_segment_layout_is_refused(tmp_path, runs):
    """A run of one segment filed where the config asks for segments (as the CLI wrote
    fig5 before it ran the scene's segments) is refused before its layout is read."""
    mini = CONFIG["scenes"]["mini"]
    segmented = {**CONFIG, "scenes": {"mini": {**mini, "lengths": {
        **mini["lengths"], "quick": {**mini["lengths"]["quick"], "segments": 2}}}}}
    with pytest.raises(RunFileError, match=f"^{runs[0]}: attribute segments = 1 but the "
                                           "config gives 2"):
        collect.runs_by_case(runs, segmented)


def test_disk_full_is_one_clear_error_and_leaves_nothing(tmp_path):
    """A write that fails (here a file-size limit, EFBIG, as a full disk fails with ENOSPC)
    ends with a message naming the file and the fix, no traceback, no segfault, no file."""
    import subprocess
    import sys

    script = ("import resource, signal, sys, numpy;"
              "from granular1d.engine import rigid; from granular1d.cli import main;"
              "rigid.simulate({'N': 5, 't_end': 1.0, 'sample_dt': 0.5}, ['temperature'],"
              " numpy.random.default_rng(0));"  # kernels loaded (or cached) before the limit
              "signal.signal(signal.SIGXFSZ, signal.SIG_IGN);"
              "resource.setrlimit(resource.RLIMIT_FSIZE, (20000, 20000));"
              "sys.exit(main())")
    out = tmp_path / "full" / "r.h5"
    done = subprocess.run([sys.executable, "-c", script, "run", "rigid", str(out), "--set",
                           "N=20", "t_end=2000", "sample_dt=0.01", "--quiet"],
                          capture_output=True, text=True, timeout=300)
    assert done.returncode == 2, done.stderr
    assert done.stderr.startswith(f"granular1d: {out}: cannot write the run file (File too "
                                  "large); free space or choose another folder"), done.stderr
    assert "Traceback" not in done.stderr
    assert list(out.parent.iterdir()) == []
