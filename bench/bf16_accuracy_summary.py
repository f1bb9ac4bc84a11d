#!/usr/bin/python3
"""bf16 against f32 accuracy, paired by seed (docs/kernels.md, "bf16 accuracy").

Reads the runs of one variant trained in both precisions by `ssli ablate
--precision=f32|bf16` (the same command otherwise) and writes the record of
bench/results/*_bf16_accuracy_*.json: every run's curated validation metrics
and, per metric, the mean and sample standard deviation over seeds of each
precision and of the paired difference bf16 - f32.

Each --f32/--bf16/--perturbed source is a study directory (its
results/<variant>.seed<k>.json) or an earlier record (its runs of that
precision), so a precision whose runs are unchanged can be reused:

  bench/bf16_accuracy_summary.py --variant=dm --f32=bench/results/OLD.json \
      --bf16=STUDY_DIR --what=... --machine=... --command=... --out=NEW.json

--perturbed names f32 runs whose rounding alone was perturbed (SSLI_GEMM=eigen:
the same float32 products summed in another order; the record's runs carry
"gemm": "eigen"). With it the record also holds, per metric, the perturbation
eigen - f32 paired by seed and the verdict of the criterion "within seed
noise" (CRITERION below), and the script prints the table.

  bench/bf16_accuracy_summary.py --table RECORD.json [RECORD.json ...]

prints the paired table of records written before.
"""
import argparse
import glob
import json
import math
import os
import statistics
import sys

METRICS = ["minFDE_6", "minADE_6", "MR_6", "minFDE_1"]
SIGNIFICANCE = 0.05
CRITERION = (
    "bf16 is within seed noise on a metric when |mean paired difference bf16 - f32| is below "
    "the f32 seed-to-seed standard deviation and, where f32 runs with a perturbed rounding "
    "(SSLI_GEMM=eigen) were made on the same seeds, a two-sided paired t-test of bf16 against "
    f"them gives p >= {SIGNIFICANCE}"
)


def gemm_of(result):
    """The GEMM backend a study result was trained and evaluated with (its eval's ISA line)."""
    isa = result["val"].get("eval", {}).get("isa", "")
    return "eigen" if "gemm eigen" in isa else "onednn"


def runs_of(source, variant, precision, gemm="onednn"):
    """{seed: {metric: value}} of `variant` in `precision` on `gemm` from a study dir or a record."""
    runs = {}
    if os.path.isdir(source):
        for path in sorted(glob.glob(os.path.join(source, "results", variant + ".seed*.json"))):
            with open(path) as f:
                result = json.load(f)
            plan_precision = result["plan"].get("precision", "f32")
            if plan_precision != precision:
                sys.exit(f"{path}: trained in {plan_precision}, expected {precision}")
            if gemm_of(result) != gemm:
                sys.exit(f"{path}: trained with gemm {gemm_of(result)}, expected {gemm}")
            curated = result["val"]["curated"]
            runs[result["seed"]] = {m: round(curated[m], 4) for m in METRICS}
    else:
        with open(source) as f:
            record = json.load(f)
        for run in record["runs"]:
            if (run["variant"] == variant and run["precision"] == precision and
                    run.get("gemm", "onednn") == gemm):
                runs[run["seed"]] = {m: run[m] for m in METRICS}
    if not runs:
        sys.exit(f"{source}: no {precision} ({gemm}) runs of {variant}")
    return runs


def incomplete_beta(a, b, x):
    """The regularised incomplete beta function I_x(a, b) (continued fraction, Lentz)."""
    if x <= 0:
        return 0.0
    if x >= 1:
        return 1.0
    if x > (a + 1) / (a + b + 2):  # the fraction converges fast below the mean
        return 1.0 - incomplete_beta(b, a, 1.0 - x)
    log_front = (math.lgamma(a + b) - math.lgamma(a) - math.lgamma(b) + a * math.log(x) +
                 b * math.log(1.0 - x))
    tiny = 1e-300
    c, d = 1.0, 1.0 - (a + b) * x / (a + 1)
    d = 1.0 / (d if abs(d) > tiny else tiny)
    fraction = d
    for m in range(1, 300):
        for numerator in (m * (b - m) * x / ((a + 2 * m - 1) * (a + 2 * m)),
                          -(a + m) * (a + b + m) * x / ((a + 2 * m) * (a + 2 * m + 1))):
            d = 1.0 + numerator * d
            d = 1.0 / (d if abs(d) > tiny else tiny)
            c = 1.0 + numerator / c
            c = c if abs(c) > tiny else tiny
            fraction *= c * d
        if abs(c * d - 1.0) < 1e-15:
            break
    return math.exp(log_front) * fraction / a


def paired_t_test(a, b):
    """(t, two-sided p) of the paired t-test of b against a; p = 1 when every pair is equal."""
    d = [y - x for x, y in zip(a, b)]
    n = len(d)
    sd = statistics.stdev(d)
    if sd == 0:
        return (0.0, 1.0) if statistics.mean(d) == 0 else (math.inf, 0.0)
    t = statistics.mean(d) / (sd / math.sqrt(n))
    df = n - 1
    return t, incomplete_beta(df / 2, 0.5, df / (df + t * t))


def mean_sd(values):
    return round(statistics.mean(values), 4), round(statistics.stdev(values), 4)


def summary(f32, bf16, perturbed=None):
    seeds = sorted(set(f32) & set(bf16) & (set(perturbed) if perturbed else set(f32)))
    if len(seeds) < 2:
        sys.exit(f"only {len(seeds)} paired seeds")
    out = {}
    for m in METRICS:
        a = [f32[s][m] for s in seeds]
        b = [bf16[s][m] for s in seeds]
        d = [y - x for x, y in zip(a, b)]
        s = out[m] = {}
        s["f32_mean"], s["f32_sd"] = mean_sd(a)
        s["bf16_mean"], s["bf16_sd"] = mean_sd(b)
        s["paired_diff_mean"], s["paired_diff_sd"] = mean_sd(d)
        s["seeds_bf16_worse"] = sum(1 for x in d if x > 0)
        t, p = paired_t_test(a, b)
        s["bf16_vs_f32_t"], s["bf16_vs_f32_p"] = round(t, 3), round(p, 4)
        within = abs(statistics.mean(d)) < statistics.stdev(a)
        if perturbed:
            e = [perturbed[seed][m] for seed in seeds]
            s["perturbed_mean"], s["perturbed_sd"] = mean_sd(e)
            s["perturbation_diff_mean"], s["perturbation_diff_sd"] = mean_sd(
                [y - x for x, y in zip(a, e)])
            t, p = paired_t_test(e, b)
            s["bf16_vs_perturbed_t"], s["bf16_vs_perturbed_p"] = round(t, 3), round(p, 4)
            within = within and p >= SIGNIFICANCE
        s["within_seed_noise"] = within
    return seeds, out


def print_table(variant, seeds, stats):
    print(f"{variant}, {len(seeds)} seeds paired ({', '.join(map(str, seeds))})")
    print("| metric | f32 | bf16 | bf16 - f32 | t, p (bf16 vs f32) | eigen - f32 | "
          "t, p (bf16 vs eigen) | within noise |")
    print("|---|---|---|---|---|---|---|---|")
    for m in METRICS:
        s = stats[m]
        row = (f"| {m} | {s['f32_mean']:.3f} ± {s['f32_sd']:.3f} | {s['bf16_mean']:.3f} ± "
               f"{s['bf16_sd']:.3f} | {s['paired_diff_mean']:+.3f} ± {s['paired_diff_sd']:.3f} "
               f"({s['seeds_bf16_worse']} of {len(seeds)} worse) |")
        row += (f" {s['bf16_vs_f32_t']:+.2f}, {s['bf16_vs_f32_p']:.3f} |"
                if "bf16_vs_f32_t" in s else " - |")
        if "perturbation_diff_mean" in s:
            row += (f" {s['perturbation_diff_mean']:+.3f} ± {s['perturbation_diff_sd']:.3f} | "
                    f"{s['bf16_vs_perturbed_t']:+.2f}, {s['bf16_vs_perturbed_p']:.3f} |")
        else:
            row += " - | - |"
        if "within_seed_noise" in s:
            row += f" {'yes' if s['within_seed_noise'] else 'NO'} |"
        else:
            row += " - |"
        print(row)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--table", nargs="+", metavar="RECORD", help="print these records' tables")
    parser.add_argument("--variant")
    parser.add_argument("--f32", help="study directory or earlier record")
    parser.add_argument("--bf16", help="study directory or earlier record")
    parser.add_argument("--perturbed", help="f32 SSLI_GEMM=eigen runs: study directory or record")
    parser.add_argument("--what")
    parser.add_argument("--machine")
    parser.add_argument("--command")
    parser.add_argument("--val", default="val_int curated, 399 scenes")
    parser.add_argument("--out")
    args = parser.parse_args()
    if args.table:
        for path in args.table:
            with open(path) as f:
                record = json.load(f)
            variants = sorted({run["variant"] for run in record["runs"]})
            seeds = sorted({run["seed"] for run in record["runs"]})
            print(f"{path}:")
            print_table("/".join(variants), seeds, record["summary"])
        return
    for name in ("variant", "f32", "bf16", "what", "machine", "command", "out"):
        if getattr(args, name) is None:
            parser.error(f"--{name} is required (or --table)")
    f32 = runs_of(args.f32, args.variant, "f32")
    bf16 = runs_of(args.bf16, args.variant, "bf16")
    perturbed = runs_of(args.perturbed, args.variant, "f32", "eigen") if args.perturbed else None
    seeds, stats = summary(f32, bf16, perturbed)
    sources = [("f32", "onednn", f32), ("bf16", "onednn", bf16)]
    if perturbed:
        sources.append(("f32", "eigen", perturbed))
    runs = []
    for precision, gemm, by_seed in sources:
        for s in seeds:
            run = dict(precision=precision, variant=args.variant, seed=s, **by_seed[s])
            if gemm != "onednn":
                run["gemm"] = gemm
            runs.append(run)
    record = {
        "what": args.what,
        "machine": args.machine,
        "command": args.command,
        "val": args.val,
        "runs": runs,
        "summary": stats,
    }
    record["criterion"] = CRITERION
    tmp = args.out + ".tmp"
    with open(tmp, "w") as f:
        json.dump(record, f, indent=1)
        f.write("\n")
    os.replace(tmp, args.out)
    print_table(args.variant, seeds, stats)


if __name__ == "__main__":
    main()
