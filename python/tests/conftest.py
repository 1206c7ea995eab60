"""Shared by the Python tests: the command line they compare with, and how to read its files."""
import csv
import json
import os
import subprocess

import numpy as np
import pytest

SOURCE_DIR = os.environ.get("ECPD_SOURCE_DIR", os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..")))
ECPD = os.environ.get("ECPD_BINARY", os.path.join(SOURCE_DIR, "build", "ecpd"))
DATA = os.path.join(os.path.dirname(__file__), "data")


def source(relative):
    return os.path.join(SOURCE_DIR, relative)


def data(name):
    return os.path.join(DATA, name)


def cli(*args, expect=0):
    """Runs build/ecpd; returns its stdout. Fails the test on another exit code."""
    p = subprocess.run([ECPD, *map(str, args)], capture_output=True, text=True)
    assert p.returncode == expect, f"ecpd {' '.join(map(str, args))}: exit {p.returncode}: {p.stderr}"
    return p.stdout


def read_csv_columns(path):
    """A CSV ecpd wrote, as {column: numpy array} parsed independently of the module."""
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    header, body = rows[0], rows[1:]
    return {name: np.array([float(r[k]) for r in body]) for k, name in enumerate(header)}


def read_json(path):
    with open(path) as f:
        return json.load(f)


def without(d, *keys):
    """A deep copy of a JSON object without the (dotted) keys that differ run to run."""
    d = json.loads(json.dumps(d))
    for key in keys:
        *parents, last = key.split(".")
        here = d
        for p in parents:
            here = here[p]
        here.pop(last, None)
    return d


@pytest.fixture(scope="session")
def ecpd():
    import ecpd as module
    return module
