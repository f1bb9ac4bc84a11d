"""ssli from Python: scenes, maps, SPEC §1 tensors, interaction labels, metrics,
the dataset cache and trained models, computed by the same C++ libraries as
the `ssli` command line.

    import ssli
    scene = ssli.read_scene("tests/data/argoverse_sample/data/2645.csv")
    tensors = ssli.preprocess(scene)                 # SPEC §1, map-free
    pairs = ssli.label(scene)                        # `ssli label --dump_pairs` columns
    cache = ssli.Cache("out/val_labels/dataset.cache")
    for batch in cache.batches(batch_size=32):       # dicts of numpy arrays
        ...
    forecasts = ssli.Model("runs/base/best.ckpt").predict(cache)
    print(ssli.metrics(forecasted, gt, max_n_guesses=6, horizon=30, miss_threshold=2.0))

Arrays: read-only views of memory the C++ object owns (they keep it alive), or
fresh copies where the C++ layout is not one contiguous block; each property
says which. Every failure raises ssli.Error with the message the command line
prints. Long calls release the GIL.
"""

import json as _json

import numpy as _np

from ssli._ssli import (  # noqa: F401  (re-exported)
    Error,
    Map,
    Scene,
    SceneBatch,
    SceneTensors,
    collate,
    label,
    preprocess,
    read_map,
    read_scene,
)
from ssli import _ssli

__all__ = [
    "Cache", "Error", "Map", "Model", "Scene", "SceneBatch", "SceneTensors", "collate",
    "label", "metrics", "preprocess", "read_map", "read_scene", "TURN_DIRECTIONS",
    "FUTURE_STEPS",
]

FUTURE_STEPS = 30  # T_c, SPEC §1
TURN_DIRECTIONS = ("NONE", "LEFT", "RIGHT")  # Map.turn_direction codes


class Cache:
    """A dataset cache written by `ssli cache` or `ssli label`.

    len(cache) scenes; cache[i] (negative i counts from the end) or
    cache["name"] is a SceneTensors; cache.batches(...) yields collated
    batches as dicts of numpy arrays. Records are read on demand (pread,
    checksummed), so memory does not grow with the cache. Safe to read from
    several threads; a DataLoader with workers opens its own copy per worker
    (a Cache pickles as its path).
    """

    def __init__(self, path):
        self._path = str(path)
        self._reader = _ssli.CacheReader(self._path)

    def __len__(self):
        return len(self._reader)

    def __getitem__(self, key):
        if isinstance(key, str):
            index = self._reader.index_of(key)
            if index < 0:
                raise KeyError(f"no scene '{key}' in {self._path}")
            return self._reader.read(index)
        if isinstance(key, (int, _np.integer)):
            return self._reader.read(int(key))
        raise TypeError(f"Cache indices are int or str, not {type(key).__name__}")

    def __iter__(self):
        for i in range(len(self)):
            yield self._reader.read(i)

    def __getstate__(self):
        return {"path": self._path}

    def __setstate__(self, state):
        self.__init__(state["path"])

    def __repr__(self):
        return f"<ssli.Cache '{self._path}', {len(self)} scenes>"

    @property
    def path(self):
        return self._path

    @property
    def metadata(self):
        """The JSON header `ssli cache` / `ssli label` wrote, as a dict."""
        return _json.loads(self._reader.metadata)

    def names(self):
        """Scene names (file stems) in record order."""
        return self._reader.names()

    def index_of(self, name):
        """Record of the scene called `name`, -1 if none."""
        return self._reader.index_of(name)

    def read_batch(self, indices):
        """The records `indices` collated (SceneBatch)."""
        return self._reader.read_batch([int(i) for i in indices])

    def batches(self, batch_size=32, shuffle=False, seed=0, drop_last=False):
        """Yields SceneBatch.arrays() dicts (plus "names" and "records") of
        batch_size records each, in record order or, with shuffle, in the
        order of numpy.random.default_rng(seed).permutation (the same seed
        gives the same batches)."""
        if batch_size < 1:
            raise ValueError(f"batch_size must be >= 1, not {batch_size}")
        order = _np.arange(len(self))
        if shuffle:
            order = _np.random.default_rng(seed).permutation(len(self))
        for first in range(0, len(order), batch_size):
            records = order[first:first + batch_size]
            if drop_last and len(records) < batch_size:
                return
            batch = self._reader.read_batch([int(r) for r in records])
            arrays = batch.arrays()
            arrays["names"] = batch.names
            arrays["records"] = records
            yield arrays


class Model:
    """A network trained by `ssli train` (a best.ckpt or last.ckpt).

    predict(x) gives, per scene, every actor row's K x 30 x 2 trajectories
    (city metres, the network's branch order) and their probabilities (the
    softmax of the confidence scores, SPEC §7): the numbers `ssli eval
    --model` writes to predictions.csv. Kernels run single-threaded, as in
    each eval worker (the setting is process-wide).
    """

    def __init__(self, checkpoint):
        self._reader = _ssli.ModelReader(str(checkpoint))

    @property
    def num_modes(self):
        return self._reader.num_modes

    @property
    def num_parameters(self):
        return self._reader.num_parameters

    @property
    def architecture(self):
        return self._reader.architecture

    def predict(self, scenes, batch_size=8, indices=None):
        """scenes: a SceneTensors (returns one dict), a list of them, or a
        Cache (optionally only its records `indices`; returns a list).

        Each dict: name, record, track_id (N), trajectories (N, K, 30, 2)
        float64, probabilities (N, K) float64, finite (False if the network
        produced a non-finite number). Scenes go through the network
        batch_size at a time; `ssli eval` uses batches of 8 records, and the
        same batches give the same numbers bit for bit.
        """
        if isinstance(scenes, Cache):
            records = [] if indices is None else [int(i) for i in indices]
            return self._reader.predict_cache(scenes._reader, records, batch_size)
        if indices is not None:
            raise ValueError("indices apply to a Cache only")
        if isinstance(scenes, SceneTensors):
            return self._reader.predict_tensors([scenes], batch_size)[0]
        return self._reader.predict_tensors(list(scenes), batch_size)


def _pad_steps(array, steps_axis, what, key):
    """Pads a (..., L, 2) or (..., L) array to 30 steps along steps_axis."""
    length = array.shape[steps_axis]
    if length < 1 or length > FUTURE_STEPS:
        raise Error(f"{key}: {what} has {length} steps, expected 1..{FUTURE_STEPS}")
    if length == FUTURE_STEPS:
        return array
    pad = [(0, 0)] * array.ndim
    pad[steps_axis] = (0, FUTURE_STEPS - length)
    return _np.pad(array, pad)


def _scene_record(key, forecasts, truth, probabilities, valid, interacting, weak, classes):
    """One scene in the layout ssli._ssli._evaluate takes (agent 0 = target)."""
    try:
        modes = _np.asarray(forecasts, dtype=_np.float64)
        truth = _np.asarray(truth, dtype=_np.float64)
    except (TypeError, ValueError) as e:
        raise Error(f"{key}: trajectories are not numeric arrays ({e})") from None
    if truth.ndim == 2:  # argoverse-api: the target only
        modes, truth = modes[None], truth[None]
        if probabilities is not None:
            probabilities = _np.asarray(probabilities, dtype=_np.float64)[None]
        if valid is not None:
            valid = _np.asarray(valid, dtype=bool)[None]
    if modes.ndim != 4 or truth.ndim != 3 or modes.shape[-1] != 2 or truth.shape[-1] != 2:
        raise Error(f"{key}: forecasts must be (K, L, 2) or (agents, K, L, 2) and the ground "
                    f"truth (L, 2) or (agents, L, 2), not {modes.shape} and {truth.shape}")
    steps = truth.shape[1]
    if valid is None:
        valid = _np.ones(truth.shape[:2], dtype=bool)
    valid = _np.asarray(valid, dtype=bool)
    if valid.shape != truth.shape[:2]:
        raise Error(f"{key}: gt_valid has shape {valid.shape}, expected {truth.shape[:2]}")
    if modes.shape[2] < steps:
        raise Error(f"{key}: forecasts have {modes.shape[2]} steps, the ground truth {steps}")
    modes = modes[:, :, :steps]
    truth = _np.where(valid[..., None], truth, 0.0)  # unused steps may hold NaN
    record = {
        "name": str(key),
        "modes": _pad_steps(modes, 2, "forecasts", key),
        "truth": _pad_steps(truth, 1, "ground truth", key),
        "valid": _pad_steps(valid, 1, "gt_valid", key),
        "probabilities": None if probabilities is None
        else _np.asarray(probabilities, dtype=_np.float64),
        "interacting": None if interacting is None else _np.asarray(interacting, dtype=_np.int64),
        "interacting_weak": None,
        "agent_class": None if classes is None else [str(c) for c in classes],
    }
    if interacting is not None:
        record["interacting_weak"] = (_np.zeros(len(record["interacting"]), dtype=bool)
                                      if weak is None else _np.asarray(weak, dtype=bool))
    return record


def metrics(forecasted_trajectories, gt_trajectories, city_names=None, max_n_guesses=6,
            horizon=30, miss_threshold=2.0, forecasted_probabilities=None, *, gt_valid=None,
            interacting=None, interacting_weak=None, agent_classes=None, cam_distance=2.0):
    """Every SPEC §7 metric, with argoverse-api's arguments.

    The first seven arguments mean what they mean in argoverse-api's
    compute_forecasting_metrics (evaluation/eval_forecasting.py): dicts keyed
    by sequence id of the target's K forecasts (list of (L, 2) arrays),
    its (L, 2) ground truth and (optionally) the K probabilities (the top
    max_n_guesses by probability are kept and renormalised; without
    probabilities the first max_n_guesses). city_names is accepted for
    call compatibility and unused (DAC needs Argoverse's raster maps).

    Beyond argoverse-api, a value may hold a whole scene: forecasts
    (agents, K, L, 2), ground truth (agents, L, 2), probabilities
    (agents, K), with agent 0 the target; CAM takes every agent of a scene.
    Keyword-only: gt_valid[key] masks missing ground truth ((L,) or
    (agents, L) bool); interacting[key] lists the agent rows of A_T (SPEC
    §2) and interacting_weak[key] their TI-weak flags (a key present in
    `interacting`, even with an empty list, marks the scene as labeled);
    agent_classes[key] the agents' class names (per-class tables);
    cam_distance is d_CAM.

    Returns a dict: argoverse-api's keys for K = max_n_guesses ("minADE",
    "minFDE", "MR" and, with probabilities, "p-minADE", "p-minFDE", "p-MR",
    "brier-minADE", "brier-minFDE"), then the keys of `ssli eval`'s
    metrics.json (minADE_1 ... minFDE_6, MR_6, brier_minFDE_6,
    i_minFDE_6_all, i_minFDE_6_strong, ni_minFDE_6, CAM_1, CAM_6,
    "curated", "per_class", "counts", "options"; None where unavailable).
    """
    del city_names  # see the docstring
    if not isinstance(forecasted_trajectories, dict) or not isinstance(gt_trajectories, dict):
        raise Error("forecasted_trajectories and gt_trajectories must be dicts keyed by "
                    "sequence id")

    def lookup(table, key, what):
        if table is None:
            return None
        if not isinstance(table, dict):
            raise Error(f"{what} must be a dict keyed by sequence id")
        return table.get(key)

    records = []
    for key, truth in gt_trajectories.items():
        if key not in forecasted_trajectories:
            raise Error(f"{key}: no forecast for this sequence")
        probabilities = lookup(forecasted_probabilities, key, "forecasted_probabilities")
        if forecasted_probabilities is not None and probabilities is None:
            raise Error(f"{key}: no probabilities for this sequence")
        records.append(_scene_record(
            key, forecasted_trajectories[key], truth, probabilities,
            lookup(gt_valid, key, "gt_valid"), lookup(interacting, key, "interacting"),
            lookup(interacting_weak, key, "interacting_weak"),
            lookup(agent_classes, key, "agent_classes")))
    argoverse, report = _ssli._evaluate(records, int(max_n_guesses), int(horizon),
                                        float(miss_threshold), float(cam_distance))
    result = dict(argoverse)
    result.update(_json.loads(report))
    return result
