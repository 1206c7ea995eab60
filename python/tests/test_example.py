"""examples/adaptive_30N.py runs: the thesis's adaptive 30 N experiment, plotted to a PNG."""
import os
import subprocess
import sys

import numpy as np

from conftest import read_json, source

SCRIPT = source("examples/adaptive_30N.py")


def run(*args):
    return subprocess.run([sys.executable, SCRIPT, *map(str, args)], capture_output=True, text=True,
                          env=dict(os.environ, MPLBACKEND="Agg"))


def test_the_example_plots_L_against_L_lim(tmp_path, ecpd):
    png = tmp_path / "plot" / "adaptive-30N.png"
    p = run("--out", png)
    assert p.returncode == 0, p.stderr
    # The figure: a PNG of the size asked for, with something drawn on it.
    import matplotlib.image
    image = matplotlib.image.imread(str(png))
    assert image.shape[:2] == (450, 800)
    assert np.unique(image.reshape(-1, image.shape[2]), axis=0).shape[0] > 20
    # What it prints is the run's summary (the same numbers as ecpd.simulate's).
    assert "sim-adaptive-30N: peak L" in p.stdout and "against L_lim 0.8 J" in p.stdout
    if os.environ.get("ECPD_KEEP_EXAMPLE_PNG"):
        os.replace(png, os.environ["ECPD_KEEP_EXAMPLE_PNG"])


def test_the_example_refuses_a_bad_scenario_in_one_line(tmp_path):
    p = run("--scenario", tmp_path / "missing.yaml", "--out", tmp_path / "x.png")
    assert p.returncode == 2
    assert p.stderr.count("\n") == 1 and "missing.yaml" in p.stderr
    assert not (tmp_path / "x.png").exists()
