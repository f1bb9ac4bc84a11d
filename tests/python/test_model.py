"""ssli.Model(checkpoint).predict against `ssli eval --model`'s
predictions.csv (a tiny network trained by the fixture)."""

import csv

import numpy as np
import pytest

import ssli
from conftest import SUMO_SCENES, map_for


def eval_predictions(path):
    """scene -> track -> (K, 30, 2) trajectories and (K,) probabilities."""
    rows = {}
    with open(path, newline="") as f:
        for r in csv.DictReader(f):
            rows.setdefault(r["scene"], {}).setdefault(r["track"], []).append(r)
    out = {}
    for scene, tracks in rows.items():
        out[scene] = {}
        for track, track_rows in tracks.items():
            k = 1 + max(int(r["mode"]) for r in track_rows)
            xy = np.zeros((k, 30, 2))
            p = np.zeros(k)
            for r in track_rows:
                xy[int(r["mode"]), int(r["step"]) - 1] = (float(r["x"]), float(r["y"]))
                p[int(r["mode"])] = float(r["prob"])
            out[scene][track] = (xy, p)
    return out


def assert_equals_eval(forecast, expect):
    tracks = expect[forecast["name"]]
    assert forecast["track_id"] == list(tracks)
    assert forecast["finite"]
    for i, track in enumerate(forecast["track_id"]):
        np.testing.assert_array_equal(forecast["trajectories"][i], tracks[track][0])
        np.testing.assert_array_equal(forecast["probabilities"][i], tracks[track][1])


def test_predict_cache_equals_ssli_eval(tiny_model, sumo_labels):
    checkpoint, evaluation = tiny_model
    expect = eval_predictions(evaluation / "predictions.csv")
    model = ssli.Model(checkpoint)
    assert model.num_modes == 6 and model.num_parameters > 0
    forecasts = model.predict(ssli.Cache(sumo_labels[0]))
    assert [f["name"] for f in forecasts] == [p.stem for p in SUMO_SCENES]
    for f in forecasts:
        assert f["trajectories"].shape == (len(f["track_id"]), 6, 30, 2)
        np.testing.assert_allclose(f["probabilities"].sum(axis=1), 1.0, rtol=1e-12)
        assert_equals_eval(f, expect)


def test_predict_tensors_in_eval_batches_equals_ssli_eval(tiny_model, sumo_labels):
    checkpoint, evaluation = tiny_model
    expect = eval_predictions(evaluation / "predictions.csv")
    cache = ssli.Cache(sumo_labels[0])
    forecasts = ssli.Model(checkpoint).predict([s for s in cache], batch_size=8)
    assert len(forecasts) == 20
    for f in forecasts:
        assert_equals_eval(f, expect)


def test_predict_raw_scene_equals_its_cache_record(tiny_model, sumo_labels):
    checkpoint, _ = tiny_model
    model = ssli.Model(checkpoint)
    cache = ssli.Cache(sumo_labels[0])
    scene = ssli.read_scene(str(SUMO_SCENES[4]))
    one = model.predict(ssli.preprocess(scene, map_for(scene)))
    same = model.predict(cache[scene.name])
    assert one["name"] == scene.name
    np.testing.assert_array_equal(one["trajectories"], same["trajectories"])
    # One scene alone and inside eval's batch differ at most by float rounding.
    batched = model.predict(cache, indices=[cache.index_of(scene.name)])[0]
    np.testing.assert_allclose(one["trajectories"], batched["trajectories"], atol=1e-3)


def test_predict_subset_of_cache_records(tiny_model, sumo_labels):
    checkpoint, _ = tiny_model
    cache = ssli.Cache(sumo_labels[0])
    forecasts = ssli.Model(checkpoint).predict(cache, indices=[3, 0, -1 + 20])
    assert [f["record"] for f in forecasts] == [3, 0, 19]
    with pytest.raises(ssli.Error, match="record 20 outside its 20 scenes"):
        ssli.Model(checkpoint).predict(cache, indices=[20])
    with pytest.raises(ValueError):
        ssli.Model(checkpoint).predict([cache[0]], indices=[0])
