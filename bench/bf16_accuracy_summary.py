#!/usr/bin/python3
"""bf16 against f32 accuracy, paired by seed (docs/kernels.md, "bf16 accuracy").

Reads the runs of one variant trained in both precisions by `ssli ablate
--precision=f32|bf16` (the same command otherwise) and writes the record of
bench/results/*_bf16_accuracy_*.json: every run's curated validation metrics
and, per metric, the mean and sample standard deviation over seeds of each
precision and of the paired difference bf16 - f32.

Each --f32/--bf16 source is a study directory (its results/<variant>.seed<k>.json)
or an earlier record (its runs of that precision), so a precision whose runs
are unchanged can be reused:

  bench/bf16_accuracy_summary.py --variant=dm --f32=bench/results/OLD.json \
      --bf16=STUDY_DIR --what=... --machine=... --command=... --out=NEW.json
"""
import argparse
import glob
import json
import os
import statistics
import sys

METRICS = ["minFDE_6", "minADE_6", "MR_6", "minFDE_1"]


def runs_of(source, variant, precision):
    """{seed: {metric: value}} of `variant` in `precision` from a study dir or a record."""
    runs = {}
    if os.path.isdir(source):
        for path in sorted(glob.glob(os.path.join(source, "results", variant + ".seed*.json"))):
            with open(path) as f:
                result = json.load(f)
            plan_precision = result["plan"].get("precision", "f32")
            if plan_precision != precision:
                sys.exit(f"{path}: trained in {plan_precision}, expected {precision}")
            curated = result["val"]["curated"]
            runs[result["seed"]] = {m: round(curated[m], 4) for m in METRICS}
    else:
        with open(source) as f:
            record = json.load(f)
        for run in record["runs"]:
            if run["variant"] == variant and run["precision"] == precision:
                runs[run["seed"]] = {m: run[m] for m in METRICS}
    if not runs:
        sys.exit(f"{source}: no {precision} runs of {variant}")
    return runs


def summary(f32, bf16):
    seeds = sorted(set(f32) & set(bf16))
    out = {}
    for m in METRICS:
        a = [f32[s][m] for s in seeds]
        b = [bf16[s][m] for s in seeds]
        d = [y - x for x, y in zip(a, b)]
        out[m] = {
            "f32_mean": round(statistics.mean(a), 4),
            "f32_sd": round(statistics.stdev(a), 4),
            "bf16_mean": round(statistics.mean(b), 4),
            "bf16_sd": round(statistics.stdev(b), 4),
            "paired_diff_mean": round(statistics.mean(d), 4),
            "paired_diff_sd": round(statistics.stdev(d), 4),
            "seeds_bf16_worse": sum(1 for x in d if x > 0),
        }
    return seeds, out


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--variant", required=True)
    parser.add_argument("--f32", required=True, help="study directory or earlier record")
    parser.add_argument("--bf16", required=True, help="study directory or earlier record")
    parser.add_argument("--what", required=True)
    parser.add_argument("--machine", required=True)
    parser.add_argument("--command", required=True)
    parser.add_argument("--val", default="val_int curated, 399 scenes")
    parser.add_argument("--out", required=True)
    args = parser.parse_args()
    f32 = runs_of(args.f32, args.variant, "f32")
    bf16 = runs_of(args.bf16, args.variant, "bf16")
    seeds, stats = summary(f32, bf16)
    if len(seeds) < 2:
        sys.exit(f"only {len(seeds)} paired seeds")
    runs = [
        dict(precision=p, variant=args.variant, seed=s, **runs[s])
        for p, runs in (("f32", f32), ("bf16", bf16))
        for s in seeds
    ]
    record = {
        "what": args.what,
        "machine": args.machine,
        "command": args.command,
        "val": args.val,
        "runs": runs,
        "summary": stats,
    }
    tmp = args.out + ".tmp"
    with open(tmp, "w") as f:
        json.dump(record, f, indent=1)
        f.write("\n")
    os.replace(tmp, args.out)
    for m in METRICS:
        s = stats[m]
        print(f"{args.variant} {m}: f32 {s['f32_mean']} +- {s['f32_sd']}, bf16 {s['bf16_mean']} "
              f"+- {s['bf16_sd']}, paired {s['paired_diff_mean']:+} +- {s['paired_diff_sd']} "
              f"({s['seeds_bf16_worse']} of {len(seeds)} seeds worse)")


if __name__ == "__main__":
    main()
