"""zoo from Python: datasets, models and metrics of zoo's C++ core.

The classes come from the extension module ``zoo._zoo`` (python/src); the
tensors it hands over are torch.Tensors of the same LibTorch, not copies.
python/README.md is the guide.
"""

def _import_torch():
    """Debian's torch (python3-torch: the LibTorch zoo is built on). An
    interpreter without it (a pyenv or venv python3 first on the PATH) gets
    Debian's dist-packages appended when torch imports from there, which it
    does for the same Python minor version; otherwise one clear line."""
    import os
    import sys

    try:
        import torch  # noqa: F401
        return
    except ImportError as missing:
        debian = "/usr/lib/python3/dist-packages"
        if os.path.isdir(os.path.join(debian, "torch")) and debian not in sys.path:
            sys.path.append(debian)
            try:
                import torch  # noqa: F401,F811
                return
            except ImportError:
                sys.path.remove(debian)
        raise ImportError(
            f"zoo's Python module needs Debian's python3-torch, which {sys.executable} cannot "
            "import; run it with /usr/bin/python3 (bash scripts/setup.sh installs python3-torch)"
        ) from missing


_import_torch()  # first: the tensor types the extension hands over

from ._zoo import (  # noqa: E402
    Batch,
    BatchIterator,
    Config,
    Dataset,
    Error,
    Evaluation,
    Model,
    Prediction,
    Session,
    __version__,
    default_session,
    keep_freed_memory,
    load_model,
    set_threads,
)
from ._zoo import check_model as _check_model  # noqa: E402
from ._zoo import evaluate_split as _evaluate_split  # noqa: E402
from . import config as _config  # noqa: E402
from . import data, metrics  # noqa: E402,F401

# As the zoo command does before any work: big intermediate tensors reuse the
# heap's freed blocks instead of fresh pages from the kernel (a GIRAFFE
# decoder pass 219 -> 79 ms, zoo/runtime.h). Process-wide; python/README.md.
keep_freed_memory()

Config.get = _config.get
Config.to_dict = _config.to_dict


def plugins(session=None):
    """The plugins loaded from zoo's search path: name, version, file, components."""
    return (session or default_session()).plugins()


def evaluate(model, dataset):
    """Scores ``model`` on a dataset split exactly as ``zoo eval`` does (its [eval]
    settings and metrics, the seeded draws); the same dict as ``zoo eval --json``."""
    import json

    return json.loads(_evaluate_split(model, dataset))


class CheckReport:
    """The result of zoo.check: ``passed`` and the lines ``zoo check`` prints."""

    def __init__(self, passed, summary):
        self.passed = passed
        self.summary = summary

    def __bool__(self):
        return self.passed

    def __repr__(self):
        return self.summary


def check(model, dataset=None):
    """zoo check of a loaded model (causality, masked slots, batch size,
    determinism, save/load, edge scenes, gradients): on hand-built scenes, or on
    the first test windows of ``dataset``. Fresh models are built from the model's
    config (and checkpoint) for each property."""
    return CheckReport(*_check_model(model, dataset))


__all__ = [
    "Batch",
    "BatchIterator",
    "CheckReport",
    "Config",
    "Dataset",
    "Error",
    "Evaluation",
    "Model",
    "Prediction",
    "Session",
    "check",
    "data",
    "default_session",
    "evaluate",
    "load_model",
    "metrics",
    "plugins",
    "set_threads",
]
