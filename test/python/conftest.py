"""Shared fixtures of the Python tests. CTest sets PYTHONPATH to the build tree's python/ and
FCGRASP_CLI, FCGRASP_BUILD_DIR, FCGRASP_SOURCE_DIR (test/CMakeLists.txt)."""
import json
import os
import subprocess

import numpy as np
import pytest

import fcgrasp


def env_path(name):
    value = os.environ.get(name)
    if not value:
        pytest.fail(f"{name} is not set: run the Python tests through CTest (ctest -R python_)")
    return value


@pytest.fixture(scope="session")
def cli():
    """Runs the fcgrasp tool; returns (exit status, stdout, stderr)."""
    tool = env_path("FCGRASP_CLI")

    def run(*args):
        done = subprocess.run([tool, *map(str, args)], capture_output=True, text=True, timeout=300)
        return done.returncode, done.stdout, done.stderr

    return run


@pytest.fixture(scope="session")
def source_dir():
    return env_path("FCGRASP_SOURCE_DIR")


@pytest.fixture(scope="session")
def mug_path(source_dir):
    return os.path.join(source_dir, "data", "025_mug.ply")


@pytest.fixture(scope="session")
def sphere():
    return fcgrasp.builtin_object("sphere")


def read_json(path):
    with open(path) as f:
        return json.load(f)


def random_contact_sets(points, count, fingers, seed):
    """`count` sets of distinct point indices, K x fingers int64."""
    rng = np.random.default_rng(seed)
    return np.array([rng.choice(len(points), fingers, replace=False) for _ in range(count)],
                    dtype=np.int64)
