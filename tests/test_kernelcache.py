"""No stale compiled kernel: numba's cache is keyed on all the code a kernel inlines."""

import json
import os
import shutil
import subprocess
import sys

from granular1d.engine import codehash, kernelcache

from conftest import ROOT

# One short stochastic-wall run in the package found on PYTHONPATH; prints T and the cache key.
RUN = """
import json, numpy as np
from granular1d.engine import kernelcache, rigid
r = rigid.simulate({"N": 100, "t_end": 50, "sample_dt": 0.5, "thermostat": "stochastic"},
                   ["temperature"], np.random.default_rng(1))
T = r["series"]["T"]
key = kernelcache.engine_code("granular1d.engine.rigid")
print(json.dumps({"T": float(T[len(T) // 2:].mean()), "key": key}))
"""
LAW = "return math.sqrt(-2.0 * T_wall"
DOUBLED = "return 2.0 * math.sqrt(-2.0 * T_wall"  # outgoing speed x 2: temperature x 4


def test_edit_run_revert_run_each_runs_its_own_law(tmp_path):
    """The sequence that used to run a stale kernel (an edit of walls.py, which the rigid
    loop inlines, then its revert), on a copy of the package: each run sees the law on disk.
    The copy starts from the checkout's cache when it has one (mtimes kept, so numba's own
    stamps match): then only the edited law compiles."""
    pkg = tmp_path / "src" / "granular1d"
    shutil.copytree(ROOT / "src" / "granular1d", pkg)
    walls = pkg / "engine" / "walls.py"
    original = walls.read_text()
    assert LAW in original
    env = {k: v for k, v in os.environ.items() if k != "NUMBA_CACHE_DIR"}
    env["PYTHONPATH"] = str(tmp_path / "src")

    def run():
        out = subprocess.run([sys.executable, "-c", RUN], cwd=tmp_path, env=env, text=True,
                             capture_output=True, timeout=900)
        assert out.returncode == 0, out.stderr[-3000:]
        return json.loads(out.stdout.splitlines()[-1])

    before = run()
    walls.write_text(original.replace(LAW, DOUBLED, 1))
    edited = run()
    walls.write_text(original)
    reverted = run()
    # Same seed: the reverted law reproduces the first run to the bit; the doubled speeds
    # give 4x the temperature (3.84 against 0.957 here; a stale kernel gives ratio 1).
    assert reverted == before
    assert 3.5 < edited["T"] / before["T"] < 4.5, (before, edited)
    assert edited["key"] != before["key"]


def test_every_cached_kernel_module_installs_the_keyed_locator():
    """A module with cache=True kernels that compiled before importing kernelcache would
    be cached by numba's own per-file locator again."""
    for path in sorted(codehash.PACKAGE.rglob("*.py")):
        text = path.read_text()
        if "@numba.njit(cache=True" in text:
            first_kernel = text.index("@numba.njit(cache=True")
            assert "import kernelcache" in text[:first_kernel], path.name


def test_the_cache_folder_follows_the_code_of_the_module_and_its_imports():
    rigid = "granular1d.engine.rigid"
    key = kernelcache.engine_code(rigid)
    assert key == codehash.code_hash([rigid])
    assert {"granular1d.engine.walls", rigid} <= set(codehash.closure([rigid]))
    assert kernelcache.cache_folder(rigid).name == f"{rigid}-{key[:16]}"


def test_the_run_file_records_the_key_of_the_kernels_that_ran(tmp_path):
    from granular1d.engine.runner import run_case
    from granular1d.engine.store import read_run

    out = tmp_path / "run.h5"
    run_case(engine="rigid", run_params={"N": 4, "t_end": 1.0, "sample_dt": 0.5},
             observables=["temperature"], base_seed=0, scene_name="s", case="c", replica=0,
             out=out, log=lambda *a: None)
    assert read_run(out)[1]["engine_code"] == kernelcache.engine_code("granular1d.engine.rigid")
