#!/usr/bin/env python3
"""A toy PyTorch forecaster trained on an ssli dataset cache and scored with
ssli.metrics (python/README.md).

Every actor row of every scene (SPEC §1 tensors, target frame) goes through a
small MLP: its 20-step past (dx, dy, mask) -> K = 6 futures of 30 steps
(offsets from its step-19 position) and 6 confidence scores. Trained with
the winner-takes-all regression + classification loss of LaneGCN, then every
SPEC §7 metric of the validation cache, computed in the target frame (every
metric is invariant to a rigid motion), interaction metrics included when
the cache comes from `ssli label`.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/train_toy_model.py \
        --train=out/train_labels/dataset.cache --val=out/val_labels/dataset.cache --epochs=5
"""

import argparse
import json

import numpy as np
import torch

import ssli

K = 6
STEPS = ssli.FUTURE_STEPS


class SceneDataset(torch.utils.data.Dataset):
    """One cached scene per item: its actor rows as tensors plus its labels."""

    def __init__(self, path):
        self.cache = ssli.Cache(path)

    def __len__(self):
        return len(self.cache)

    def __getitem__(self, index):
        scene = self.cache[index]
        a = scene.arrays()  # read-only views; torch wants writable memory
        return {
            "name": scene.name,
            "past": torch.from_numpy(np.array(a["past"])),
            "ctrs": torch.from_numpy(np.array(a["ctrs"])),
            "future": torch.from_numpy(np.array(a["future"])).view(-1, STEPS, 2),
            "future_valid": torch.from_numpy(np.array(a["future_valid"])),
            "interacting": scene.interacting if scene.has_labels else None,
            "interacting_weak": scene.interacting_weak if scene.has_labels else None,
        }


def collate(items):
    """Actor rows of all scenes concatenated; offsets split them again."""
    sizes = [len(item["past"]) for item in items]
    batch = {key: torch.cat([item[key] for item in items])
             for key in ("past", "ctrs", "future", "future_valid")}
    batch["offsets"] = np.concatenate([[0], np.cumsum(sizes)])
    batch["items"] = items
    return batch


class ToyForecaster(torch.nn.Module):
    def __init__(self, width=64):
        super().__init__()
        self.body = torch.nn.Sequential(torch.nn.Linear(60, width), torch.nn.ReLU(),
                                        torch.nn.Linear(width, width), torch.nn.ReLU())
        self.reg = torch.nn.Linear(width, K * STEPS * 2)
        self.cls = torch.nn.Linear(width, K)

    def forward(self, past, ctrs):
        h = self.body(past)
        offsets = self.reg(h).view(-1, K, STEPS, 2)
        return ctrs[:, None, None, :] + offsets, self.cls(h)


def loss_of(model, batch):
    """Winner-takes-all: smooth L1 of the mode closest at the last valid step,
    cross-entropy pushing the scores towards that mode."""
    reg, cls = model(batch["past"], batch["ctrs"])
    valid = batch["future_valid"] > 0.5
    has = valid.any(dim=1)
    reg, cls, truth, valid = reg[has], cls[has], batch["future"][has], valid[has]
    last = STEPS - 1 - torch.argmax(valid.flip(1).int(), dim=1)
    rows = torch.arange(len(last))
    end_error = torch.linalg.norm(reg[rows, :, last] - truth[rows, last][:, None], dim=-1)
    best = torch.argmin(end_error, dim=1)
    error = torch.nn.functional.smooth_l1_loss(reg[rows, best], truth, reduction="none").sum(-1)
    regression = (error * valid).sum() / valid.sum()
    return regression + torch.nn.functional.cross_entropy(cls, best)


def evaluate(model, loader):
    """ssli.metrics of the whole set, one entry per scene (all its actors)."""
    forecasts, probabilities, truth, valid, interacting, weak = {}, {}, {}, {}, {}, {}
    model.eval()
    with torch.no_grad():
        for batch in loader:
            reg, cls = model(batch["past"], batch["ctrs"])
            prob = torch.softmax(cls, dim=1)
            for s, item in enumerate(batch["items"]):
                rows = slice(batch["offsets"][s], batch["offsets"][s + 1])
                name = item["name"]
                forecasts[name] = reg[rows].double().numpy()
                probabilities[name] = prob[rows].double().numpy()
                truth[name] = batch["future"][rows].double().numpy()
                valid[name] = batch["future_valid"][rows].numpy() > 0.5
                if item["interacting"] is not None:
                    interacting[name] = item["interacting"]
                    weak[name] = item["interacting_weak"]
    return ssli.metrics(forecasts, truth, None, K, STEPS, 2.0, probabilities, gt_valid=valid,
                        interacting=interacting, interacting_weak=weak)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--train", required=True, help="dataset cache to train on")
    parser.add_argument("--val", required=True, help="dataset cache to score")
    parser.add_argument("--epochs", type=int, default=5)
    parser.add_argument("--batch_size", type=int, default=8)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--out", help="write the metrics here as JSON")
    args = parser.parse_args()

    torch.manual_seed(args.seed)
    generator = torch.Generator().manual_seed(args.seed)
    train = torch.utils.data.DataLoader(SceneDataset(args.train), batch_size=args.batch_size,
                                        shuffle=True, collate_fn=collate, generator=generator)
    val = torch.utils.data.DataLoader(SceneDataset(args.val), batch_size=args.batch_size,
                                      collate_fn=collate)
    model = ToyForecaster()
    optimiser = torch.optim.Adam(model.parameters(), lr=1e-3)
    for epoch in range(args.epochs):
        model.train()
        total, steps = 0.0, 0
        for batch in train:
            optimiser.zero_grad()
            loss = loss_of(model, batch)
            loss.backward()
            optimiser.step()
            total, steps = total + loss.item(), steps + 1
        print(f"epoch {epoch}: mean loss {total / steps:.4f}")
    result = evaluate(model, val)
    keys = ["minADE_1", "minFDE_1", "minADE_6", "minFDE_6", "MR_6", "brier_minFDE_6",
            "i_minFDE_6_all", "i_minFDE_6_strong", "ni_minFDE_6", "CAM_1", "CAM_6"]
    for key in keys:
        value = result[key]
        print(f"{key:18s} {'-' if value is None else f'{value:.4f}'}")
    print(f"scenes             {result['counts']['scenes']}")
    if args.out:
        with open(args.out, "w") as f:
            json.dump(result, f, indent=2)


if __name__ == "__main__":
    main()
