"""Writes tests/nets/data/twin_forward_fixture.json: a tiny SSL-Interactions
network (SPEC §5 layers, small widths), random parameters and scenes, and the
twin's float64 outputs, for ssli's forward-equivalence test.

    /usr/bin/python3 bench/pytorch/make_forward_fixture.py [output.json]
"""
import json
import os
import sys

import numpy as np
import torch

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import ssli_twin  # noqa: E402


def random_scene(rng, actors, nodes, spread):
    scene = {"past": rng.uniform(-1, 1, (actors, 60)), "ctrs": rng.uniform(-spread, spread, (actors, 2))}
    scene["past"][:, 40:] = (rng.uniform(0, 1, (actors, 20)) > 0.2).astype(np.float64)
    scene["ctrs"][0] = 0.0
    scene["graph_ctrs"] = rng.uniform(-spread, spread, (nodes, 2))
    scene["graph_feats"] = rng.uniform(-2, 2, (nodes, 2))

    def edges(count):
        if nodes == 0:
            count = 0
        return [rng.integers(0, max(nodes, 1), count).tolist(),
                rng.integers(0, max(nodes, 1), count).tolist()]

    scene["pre"] = [edges(max(0, nodes - 2 * i)) for i in range(6)]
    scene["suc"] = [edges(max(0, nodes - 3 * i)) for i in range(6)]
    scene["left"] = edges(nodes // 3)
    scene["right"] = edges(0)  # an empty relation
    scene["pairs"] = [[0, j] for j in range(1, actors)]
    return scene


def main():
    out_path = sys.argv[1] if len(sys.argv) > 1 else os.path.join(
        os.path.dirname(__file__), "..", "..", "tests", "nets", "data", "twin_forward_fixture.json")
    torch.manual_seed(5)
    rng = np.random.default_rng(5)
    cfg = ssli_twin.default_config()
    cfg.update(actor_channels=[2, 3, 4], actor_width=4, map_width=3, pretext_width=3,
               num_modes=2, future_steps=3, a2a_blocks=2, pretext=["rg", "cd", "dm", "ti"])
    net = ssli_twin.Net(cfg).double()
    with torch.no_grad():
        for p in net.parameters():
            p.add_(torch.empty_like(p).uniform_(-0.3, 0.3))
    scenes = [random_scene(rng, 3, 10, 12.0), random_scene(rng, 1, 0, 5.0),
              random_scene(rng, 2, 8, 12.0)]
    # ssli keeps inputs as float32: make the fixture's inputs float32-exact.
    for s in scenes:
        for key in ("past", "ctrs", "graph_ctrs", "graph_feats"):
            s[key] = s[key].astype(np.float32).astype(np.float64)
    batch = ssli_twin.batch_from_arrays(scenes, dtype=torch.float64)
    with torch.no_grad():
        out = net(batch)
    outputs = {k: out[k] for k in ("actor_net", "map_net", "features", "reg", "cls")}
    for task in cfg["pretext"]:
        outputs["pretext_" + task] = out["pretext_" + task]
    doc = {
        "about": "ssli_twin float64 outputs; regenerate with bench/pytorch/make_forward_fixture.py",
        "config": cfg,
        "parameters": {k: v.tolist() for k, v in ssli_twin.to_ssli(net).items()},
        "scenes": [{k: (v.tolist() if isinstance(v, np.ndarray) else v) for k, v in s.items()}
                   for s in scenes],
        "outputs": {k: v.reshape(v.shape[0], -1).tolist() for k, v in outputs.items()},
    }
    os.makedirs(os.path.dirname(os.path.abspath(out_path)), exist_ok=True)
    with open(out_path, "w") as f:
        json.dump(doc, f, separators=(",", ":"))
    print(f"wrote {out_path}: {sum(len(v) for v in doc['parameters'].values())} parameters")


if __name__ == "__main__":
    main()
