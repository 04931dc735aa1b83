"""zoo's metrics from Python: the numbers ``zoo eval`` reports."""

import json

from ._zoo import Evaluation
from ._zoo import metrics_table as _metrics_table


def evaluate(prediction, batch, horizons=None, miss_threshold=2.0):
    """The metrics of one prediction against its batch, as a dict in the layout
    of ``zoo eval --json`` (rmse per horizon, ade, fde, best_of_k, nll, ...).
    Over many batches, add each to one zoo.Evaluation instead: its sums are
    the ones ``zoo eval`` keeps."""
    e = Evaluation(horizons, miss_threshold)
    e.add(prediction, batch)
    return json.loads(e.to_json())


def table(result):
    """The table ``zoo eval`` prints, for a result dict (zoo.evaluate, Evaluation.to_json)."""
    return _metrics_table(json.dumps(result))


__all__ = ["Evaluation", "evaluate", "table"]
