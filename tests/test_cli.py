import subprocess
import sys

from granular1d.store import read_run


def test_cli_run_writes_a_run_file(tmp_path):
    out = tmp_path / "r.h5"
    done = subprocess.run([sys.executable, "-m", "granular1d", "run", "rigid", str(out), "--set",
                           "N=20", "t_end=5", "sample_dt=0.5", "--seed", "3"],
                          capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    series, attrs, params = read_run(out)
    assert params["N"] == 20 and attrs["base_seed"] == 3 and series["T"].size == 11


def test_cli_bad_parameter_is_one_clear_line(tmp_path):
    done = subprocess.run([sys.executable, "-m", "granular1d", "run", "rigid",
                           str(tmp_path / "r.h5"), "--set", "N=1", "t_end=5", "sample_dt=1"],
                          capture_output=True, text=True, timeout=120)
    assert done.returncode == 2
    assert done.stderr.strip() == ("granular1d: N = 1: outside the allowed range [2, inf)")
    assert not (tmp_path / "r.h5").exists()
