#!/usr/bin/env python3
"""The Python binding's overhead against the command line, and ssli.Cache
iteration against reading the same tensors from .npy files with numpy.

    PYTHONPATH=build/python /usr/bin/python3 bench/python_binding_bench.py \
        --ssli=build/bin/ssli [--data=DIR --map=DIR] [--repeat=5]

Three comparisons on the same scenes (default: the 20-scene SUMO fixture):
  1. ssli.label over every scene in one Python loop against `ssli label
     --threads=1 --dump_pairs` (the command also writes its cache and report);
  2. ssli.metrics over every actor of every scene against `ssli eval
     --predictions --threads=1` on the same forecasts (the command also
     reads the cache and the CSV);
  3. one pass over ssli.Cache (records as SceneTensors, and as batches of 32)
     against np.load of the same arrays saved one .npy file per array.
Times are the best of --repeat runs, wall clock, one thread everywhere.
"""

import argparse
import csv
import os
import subprocess
import tempfile
import time
from pathlib import Path

import numpy as np

import ssli

ROOT = Path(__file__).resolve().parents[1]


def best_time(fn, repeat):
    times = []
    for _ in range(repeat):
        start = time.perf_counter()
        fn()
        times.append(time.perf_counter() - start)
    return min(times)


def run(*args):
    subprocess.run([str(a) for a in args], check=True, capture_output=True)


def write_predictions(cache, path, seed=1):
    """Noisy copies of every actor's ground truth, 6 modes, as predictions.csv."""
    rng = np.random.default_rng(seed)
    forecasts = {}
    with open(path, "w", newline="") as f:
        out = csv.writer(f)
        out.writerow(["scene", "track", "mode", "prob", "step", "x", "y"])
        for scene in cache:
            truth = np.nan_to_num(scene.future_city)
            modes = truth[:, None] + rng.normal(0, 1.5, (len(truth), 6, 30, 2))
            probs = rng.dirichlet(np.ones(6), len(truth))
            forecasts[scene.name] = (modes, probs, scene)
            for a, track in enumerate(scene.track_id):
                for m in range(6):
                    for s in range(30):
                        out.writerow([scene.name, track, m, repr(probs[a, m]), s + 1,
                                      repr(modes[a, m, s, 0]), repr(modes[a, m, s, 1])])
    return forecasts


def metrics_arguments(forecasts):
    f, p, g, v, i, w, c = {}, {}, {}, {}, {}, {}, {}
    for name, (modes, probs, scene) in forecasts.items():
        f[name], p[name] = modes, probs
        g[name] = scene.future_city
        v[name] = scene.arrays()["future_valid"] > 0.5
        if scene.has_labels:
            i[name], w[name] = scene.interacting, scene.interacting_weak
        c[name] = scene.agent_class
    return (f, g, None, 6, 30, 2.0, p), dict(gt_valid=v, interacting=i, interacting_weak=w,
                                           agent_classes=c)


def save_npy(cache, directory):
    for scene in cache:
        d = directory / scene.name
        d.mkdir()
        a = scene.arrays()
        for key, value in a.items():
            if key == "edges":
                for edge, (u, v) in value.items():
                    np.save(d / f"edge_{edge}_u.npy", u)
                    np.save(d / f"edge_{edge}_v.npy", v)
            else:
                np.save(d / f"{key}.npy", value)


def load_npy(directory):
    arrays = 0
    for d in sorted(directory.iterdir()):
        for f in sorted(d.iterdir()):
            arrays += np.load(f).size > -1
    return arrays


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--ssli", required=True, help="the ssli executable")
    parser.add_argument("--data", default=ROOT / "tests/data/sumo_fixture/val", type=Path)
    parser.add_argument("--map", default=ROOT / "tests/data/sumo_fixture/maps", type=Path)
    parser.add_argument("--repeat", type=int, default=5)
    args = parser.parse_args()
    scenes_paths = sorted(args.data.glob("*.csv"))
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        # 1. label
        def cli_label():
            run(args.ssli, "label", f"--data={args.data}", f"--map={args.map}",
                f"--out={tmp / 'labels'}", "--threads=1", f"--dump_pairs={tmp / 'pairs.csv'}")
        cli = best_time(cli_label, args.repeat)
        scenes = [ssli.read_scene(str(p)) for p in scenes_paths]
        maps = {s.city: ssli.read_map(str(args.map / f"{s.city}.xml")) for s in scenes}
        py = best_time(lambda: [ssli.label(s, maps[s.city]) for s in scenes], args.repeat)
        n = len(scenes)
        print(f"label, {n} scenes:   ssli.label {py * 1e3:8.1f} ms ({py / n * 1e3:.2f} ms/scene)"
              f"   ssli label --threads=1 {cli * 1e3:8.1f} ms ({cli / n * 1e3:.2f} ms/scene)")

        # 2. metrics
        cache = ssli.Cache(tmp / "labels" / "dataset.cache")
        forecasts = write_predictions(cache, tmp / "predictions.csv")
        positional, keywords = metrics_arguments(forecasts)
        agents = sum(len(v[2].track_id) for v in forecasts.values())
        py = best_time(lambda: ssli.metrics(*positional, **keywords), args.repeat)
        cli = best_time(lambda: run(args.ssli, "eval", f"--predictions={tmp / 'predictions.csv'}",
                                    f"--data={cache.path}", f"--out={tmp / 'eval'}",
                                    "--threads=1"), args.repeat)
        print(f"metrics, {len(forecasts)} scenes / {agents} agents:   ssli.metrics "
              f"{py * 1e3:8.1f} ms   ssli eval --predictions {cli * 1e3:8.1f} ms")

        # 3. cache iteration
        (tmp / "npy").mkdir()
        save_npy(cache, tmp / "npy")
        files = sum(1 for _ in (tmp / "npy").rglob("*.npy"))
        records = best_time(lambda: [s.arrays() for s in cache], args.repeat)
        batches = best_time(lambda: list(cache.batches(batch_size=32)), args.repeat)
        npy = best_time(lambda: load_npy(tmp / "npy"), args.repeat)
        size = os.path.getsize(cache.path)
        print(f"read {len(cache)} scenes ({size / 1e6:.1f} MB cache, {files} .npy files): "
              f"Cache records {records * 1e3:.1f} ms ({len(cache) / records:.0f} scenes/s), "
              f"Cache.batches(32) {batches * 1e3:.1f} ms ({len(cache) / batches:.0f} scenes/s), "
              f"np.load {npy * 1e3:.1f} ms ({len(cache) / npy:.0f} scenes/s)")


if __name__ == "__main__":
    main()
