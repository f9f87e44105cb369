"""ilgap: exact checks of imitation-learning rates (BC, TV moment matching,
replay estimation) on tabular MDPs, from Python. docs/python.md is the guide.

The work is done by the C++ library the `ilgap` command line uses; results are
bit-identical to the CLI's for the same seed.
"""

import json as _json
import os as _os

import numpy as _numpy

from ._ilgap import (  # noqa: F401
    Dataset,
    Instance,
    InputError,
    IoError,
    SolverError,
    __version__,
    bounds,
    data_dir,
    dataset,
    instance,
    instance_names,
    load_dataset,
    load_instance,
    sample,
    solve,
)
from . import _ilgap


def sweep(config, out, *, threads=None, resume=False, progress=True):
    """Runs a rate sweep as `ilgap sweep CONFIG --out OUT` does.

    config: a preset name ("quick", "paper", ...), a sweep JSON file, or a
    configuration as a dict (docs/sweeps.md). Writes trials.csv, summary.json
    and summary.md into `out`; returns {trials, trials_resumed, seconds,
    busy_seconds, cpu_seconds}. Threads default to the machine's cores;
    results do not depend on them.
    """
    if threads is None:
        threads = _os.cpu_count() or 1
    if isinstance(config, dict):
        return _ilgap._sweep(_json.dumps(config), True, _os.fspath(out), threads, resume, progress)
    return _ilgap._sweep(_os.fspath(config), False, _os.fspath(out), threads, resume, progress)


def read_trials(directory):
    """A sweep's trials.csv as {column: NumPy array}, one entry per row.

    instance and estimator are str arrays, the counts int64, the measurements
    float64 (NaN where a row has none). pandas users: DataFrame(read_trials(d)).
    """
    return _ilgap._read_trials(_os.fspath(directory))


def read_summary(directory):
    """A sweep's summary.json as a dict in which every list of records (fits,
    constants, their cells, ...) becomes {field: NumPy array} columns; nested
    objects become dotted fields ("fit.alpha") and fixed-length lists 2-D
    columns ("fit.alpha_ci": (rows, 2)); a value a record lacks is NaN in a
    numeric column, else None. docs/formats.md describes the fields."""
    return _columns(_json.loads(_ilgap._read_summary_text(_os.fspath(directory))))


def _columns(value):
    if isinstance(value, dict):
        return {key: _columns(item) for key, item in value.items()}
    if isinstance(value, list) and value and all(isinstance(item, dict) for item in value):
        records = [_flatten(item) for item in value]
        keys = list(dict.fromkeys(key for record in records for key in record))
        # A field a record lacks (e.g. a fit that had too few cells) is None
        # there, NaN in a numeric column.
        return {key: _column([record.get(key) for record in records]) for key in keys}
    return value


def _flatten(record, prefix=""):
    flat = {}
    for key, item in record.items():
        if isinstance(item, dict):
            flat.update(_flatten(item, f"{prefix}{key}."))
        else:
            flat[prefix + key] = item
    return flat


def _column(values):
    if any(isinstance(v, list) and any(isinstance(x, (dict, list)) for x in v) for v in values):
        return [_columns(v) for v in values]  # a table per row, e.g. a constant's cells
    lengths = {len(v) for v in values if isinstance(v, list)}
    if lengths and (len(lengths) > 1 or not all(isinstance(v, list) for v in values)):
        return values  # ragged: left as lists
    numbers = [v for v in values if v is not None]
    if len(numbers) < len(values) and all(
        isinstance(v, (int, float)) and not isinstance(v, bool) for v in numbers
    ):
        return _numpy.array([_numpy.nan if v is None else v for v in values], dtype=float)
    return _numpy.array(values)


__all__ = [
    "Dataset",
    "Instance",
    "InputError",
    "IoError",
    "SolverError",
    "bounds",
    "data_dir",
    "dataset",
    "instance",
    "instance_names",
    "load_dataset",
    "load_instance",
    "read_summary",
    "read_trials",
    "sample",
    "solve",
    "sweep",
]
