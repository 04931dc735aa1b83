"""Fixtures of the Python module's suite: the shipped US-101 sample (its window
cache built once into a temporary folder), the zoo command beside the module,
and small model configs written by the tests."""

import json
import os
import subprocess
import sys

import pytest

SOURCE = os.environ.get("ZOO_SOURCE_DIR", os.path.dirname(os.path.dirname(os.path.dirname(__file__))))
ZOO_BIN = os.environ.get("ZOO_BIN", os.path.join(SOURCE, "build", "bin", "zoo"))
sys.path.insert(0, os.environ.get("PYTHONPATH", os.path.join(SOURCE, "build", "python")))
SAMPLE = os.path.join(SOURCE, "configs", "datasets", "ngsim-us101-sample.toml")


@pytest.fixture(scope="session", autouse=True)
def cache_dir(tmp_path_factory):
    """Caches in a folder of the suite's own (the CLI runs inherit it)."""
    path = tmp_path_factory.mktemp("cache")
    os.environ["ZOO_CACHE_DIR"] = str(path)
    return path


def zoo_cli(*args):
    """Runs the zoo command with this process's torch threads (the float sums of
    the matrix products depend on them); its stdout, and a failure with its
    stderr."""
    import torch

    threads = ["--threads", str(torch.get_num_threads())]
    run = subprocess.run([ZOO_BIN, *map(str, args), *threads, "--quiet"], capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
    return run.stdout


def zoo_cli_json(*args):
    return json.loads(zoo_cli(*args, "--json"))


@pytest.fixture(scope="session")
def test_split(cache_dir):
    import zoo

    return zoo.Dataset(SAMPLE, split="test")


def write_tiny_vlstm(folder):
    """A V-LSTM small enough to train in seconds."""
    path = folder / "tiny-vlstm.toml"
    path.write_text(
        f"extends = '{SOURCE}/configs/models/vlstm.toml'\n"
        "[model]\nembedding = 8\nencoder_hidden = 16\ndecoder_hidden = 16\n"
    )
    return path
