"""ssli.metrics: argoverse-api's published oracle values, an independent
re-computation of argoverse-api's definitions, and `ssli eval`'s
metrics.json on the same predictions."""

import csv
import json
import math

import numpy as np
import pytest

import ssli
from conftest import ORACLES

LOW_PROB = 0.05  # argoverse-api LOW_PROB_THRESHOLD_FOR_METRICS


def test_argoverse_oracles():
    oracles = json.loads(ORACLES.read_text())
    gt = np.array(oracles["ground_truth"])
    assert gt.shape == (30, 2)
    checked = 0
    for case in oracles["cases"]:
        forecasts = [np.array(oracles[name]) for name in case["forecasts"]]
        probabilities = None if case["probs"] is None else {1: case["probs"]}
        result = ssli.metrics({1: forecasts}, {1: gt}, {1: "MIA"}, case["K"], 30, 1.0,
                              probabilities)
        for key, value in case["expect"].items():
            argo_key = key.replace("p_", "p-").replace("brier_", "brier-")
            assert result[argo_key] == pytest.approx(value, abs=1e-4), (case, key)
            checked += 1
    assert checked == 25


def argoverse_reference(forecasts, gts, k, horizon, threshold, probabilities):
    """argoverse-api's get_displacement_errors_and_miss_rate, restated."""
    sums = {}
    for key, gt in gts.items():
        trajectories = forecasts[key]
        n = min(k, len(trajectories))
        if probabilities is not None:
            order = np.argsort([-p for p in probabilities[key]], kind="stable")[:n]
            p = np.array([probabilities[key][i] for i in order])
            p = p / p.sum()
        else:
            order = np.arange(n)
        fdes = [np.linalg.norm(trajectories[i][:horizon][-1] - gt[:horizon][-1]) for i in order]
        best = int(np.argmin(fdes))
        fde = fdes[best]
        ade = np.mean(np.linalg.norm(trajectories[order[best]][:horizon] - gt[:horizon], axis=1))
        values = {"minADE": ade, "minFDE": fde, "MR": float(fde > threshold)}
        if probabilities is not None:
            cost = min(-math.log(p[best]), -math.log(LOW_PROB))
            values.update({"p-minADE": ade + cost, "p-minFDE": fde + cost,
                           "p-MR": 1.0 if fde > threshold else 1.0 - p[best],
                           "brier-minADE": ade + (1 - p[best]) ** 2,
                           "brier-minFDE": fde + (1 - p[best]) ** 2})
        for name, v in values.items():
            sums[name] = sums.get(name, 0.0) + v
    return {name: v / len(gts) for name, v in sums.items()}


@pytest.mark.parametrize("k,horizon,with_probabilities", [(6, 30, True), (1, 30, True),
                                                          (3, 20, True), (6, 30, False)])
def test_random_forecasts_match_argoverse_definitions(k, horizon, with_probabilities):
    rng = np.random.default_rng(k * 100 + horizon)
    gts, forecasts, probabilities = {}, {}, {}
    for seq in range(40):
        gt = np.cumsum(rng.normal(0, 1, (30, 2)), axis=0)
        gts[seq] = gt
        forecasts[seq] = [gt + rng.normal(0, 2, (30, 2)) for _ in range(6)]
        probabilities[seq] = list(rng.dirichlet(np.ones(6)))
    probabilities = probabilities if with_probabilities else None
    got = ssli.metrics(forecasts, gts, None, k, horizon, 2.0, probabilities)
    expect = argoverse_reference(forecasts, gts, k, horizon, 2.0, probabilities)
    assert set(expect) <= set(got)
    for name, value in expect.items():
        assert got[name] == pytest.approx(value, rel=1e-12, abs=1e-12), name
    if with_probabilities:
        # The SPEC §7 keys use the same horizon, with K = 6.
        assert got["minFDE_6"] == pytest.approx(argoverse_reference(
            forecasts, gts, 6, horizon, 2.0, probabilities)["minFDE"], rel=1e-12)


def test_cam_counts_close_predictions_that_the_truth_keeps_apart():
    # Two agents 10 m apart in truth; agent 1's single mode runs 1 m beside
    # agent 0's at steps 21..30 only: 10 CAM events (SPEC §7).
    t = np.arange(1, 31)[:, None] * np.array([[1.0, 0.0]])
    truth = np.stack([t, t + [0.0, 10.0]])
    modes = np.stack([t, t + [0.0, 10.0]])[:, None].copy()
    modes[1, 0, 20:] = t[20:] + [0.0, 1.0]
    result = ssli.metrics({"s": modes}, {"s": truth}, None, 6, 30, 2.0)
    assert result["CAM_1"] == result["CAM_6"] == 10.0
    assert result["counts"]["scenes"] == 1


def read_predictions(path):
    by_scene = {}
    with open(path, newline="") as f:
        for row in csv.DictReader(f):
            track = by_scene.setdefault(row["scene"], {}).setdefault(row["track"], {})
            mode = track.setdefault(int(row["mode"]), {"prob": float(row["prob"]), "xy": {}})
            mode["xy"][int(row["step"])] = (float(row["x"]), float(row["y"]))
    return by_scene


def test_equals_ssli_eval_metrics_json(tiny_model, sumo_labels):
    _, evaluation = tiny_model
    cache = ssli.Cache(sumo_labels[0])
    predictions = read_predictions(evaluation / "predictions.csv")
    forecasts, probabilities, gts, valid = {}, {}, {}, {}
    interacting, weak, classes = {}, {}, {}
    for scene in cache:
        tracks = predictions[scene.name]
        k = len(tracks[scene.track_id[0]])
        forecasts[scene.name] = np.array([[[tracks[t][m]["xy"][s] for s in range(1, 31)]
                                           for m in range(k)] for t in scene.track_id])
        probabilities[scene.name] = np.array([[tracks[t][m]["prob"] for m in range(k)]
                                              for t in scene.track_id])
        gts[scene.name] = scene.future_city
        valid[scene.name] = scene.arrays()["future_valid"] > 0.5
        if scene.has_labels:
            interacting[scene.name] = scene.interacting
            weak[scene.name] = scene.interacting_weak
        classes[scene.name] = scene.agent_class
    got = ssli.metrics(forecasts, gts, None, 6, 30, 2.0, probabilities, gt_valid=valid,
                       interacting=interacting, interacting_weak=weak, agent_classes=classes)
    expect = json.loads((evaluation / "metrics.json").read_text())
    expect.pop("eval")
    expect.pop("scenes", None)
    assert expect["counts"]["interactive_scenes"] > 0
    assert expect["i_minFDE_6_all"] is not None and expect["CAM_6"] is not None
    for key, value in expect.items():
        assert got[key] == value, key
