#!/usr/bin/env python3
"""Fault injection for the ssli subcommands that write files (docs/reliability.md): kill -9 at random points, and a full disk (ENOSPC on a
small tmpfs).

  fault_injection.py --ssli=build/ssli --command=cache --work=DIR [--kills=6 --seed=1]

For the chosen command it
  1. runs it once undisturbed into a reference output (the expected bytes);
  2. puts an older, different but valid output in place, then kills the
     command with SIGKILL after a random delay (seeded) in [0, the reference
     run's duration], --kills times. After every kill: the output path holds
     either the old bytes or the complete new bytes (never a torn file), and
     no lock is left held (the next run starts);
  3. runs it again to the end (train: with --resume) and checks the result is
     bit-identical to the reference; train's log then has every step once;
  4. (root only; else reported and skipped) runs it with the output on a
     tmpfs with room for the old output only: exit status 1 with "No space
     left on device", the old output unchanged, no temporary file left.
Exits 0 when every check held, 1 otherwise.
"""
import argparse
import glob
import hashlib
import json
import os
import random
import shutil
import signal
import subprocess
import sys
import struct
import time
import zlib

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SAMPLE = os.path.join(ROOT, "tests", "data", "argoverse_sample", "data")
SUMO = os.path.join(ROOT, "tests", "data", "sumo_fixture")
FAILURES = []


def check(condition, message):
    if not condition:
        FAILURES.append(message)
        print("FAIL: " + message, flush=True)


def digest(path):
    if not os.path.exists(path):
        return None
    if os.path.isdir(path):
        h = hashlib.sha256()
        for name in sorted(os.listdir(path)):
            if name.endswith(".lock"):
                continue
            h.update(name.encode() + b"\0" + (digest(os.path.join(path, name)) or "").encode())
        return h.hexdigest()
    with open(path, "rb") as f:
        return hashlib.sha256(f.read()).hexdigest()


def stable_digest(path):
    """digest() of a JSON file without its timings (keys naming seconds,
    times or rates): what must be bit-exact in a result that records how
    long it took. None if absent or not JSON."""
    def strip(value):
        if isinstance(value, dict):
            return {k: strip(v) for k, v in value.items()
                    if not any(w in k for w in ("second", "time", "elapsed"))}
        if isinstance(value, list):
            return [strip(v) for v in value]
        return value
    try:
        with open(path) as f:
            value = strip(json.load(f))
    except (OSError, ValueError):
        return None
    return hashlib.sha256(json.dumps(value, sort_keys=True).encode()).hexdigest()


def run(args, timeout=600):
    return subprocess.run(args, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                          timeout=timeout)


class Case:
    """One subcommand: how to run it into `out`, which files are its output."""

    def __init__(self, ssli, work, command):
        self.ssli, self.work, self.command = ssli, work, command
        self.data = os.path.join(work, "data")
        self.old_data = os.path.join(work, "old_data")

    def prepare(self):
        os.makedirs(self.data, exist_ok=True)
        os.makedirs(self.old_data, exist_ok=True)
        scenes = sorted(glob.glob(os.path.join(SAMPLE, "*.csv")))
        for s in scenes:
            shutil.copy(s, self.data)
        shutil.copy(scenes[0], self.old_data)  # a smaller, different valid input
        if self.command in ("train", "eval", "audit", "report", "ablate"):
            labels = os.path.join(self.work, "labels")
            r = run([self.ssli, "label", "--data=" + self.data, "--out=" + labels, "--threads=1"])
            check(r.returncode == 0, "label for the fixture: " + r.stderr[-500:])
            self.cache = os.path.join(labels, "dataset.cache")
        if self.command in ("eval", "audit"):
            net = os.path.join(self.work, "net")
            r = run([self.ssli, "train", "--train=" + self.cache, "--out=" + net, "--epochs=1",
                     "--batch_size=2", "--max_steps=2", "--val_every=0", "--net_width=16",
                     "--threads=1", "--seed=1"])
            check(r.returncode == 0, "train for the eval fixture: " + r.stderr[-500:])
            self.model = os.path.join(net, "last.ckpt")
        if self.command == "audit":
            scored = os.path.join(self.work, "scored")
            r = run([self.ssli, "eval", "--model=" + self.model, "--data=" + self.cache,
                     "--out=" + scored, "--threads=1"])
            check(r.returncode == 0, "eval for the audit fixture: " + r.stderr[-500:])
            self.predictions = os.path.join(scored, "predictions.csv")
        if self.command == "report":
            # The run as it was after 2 steps (the old report's) and after 8.
            self.runs = {}
            for steps in (2, 8):
                d = os.path.join(self.work, "run%d" % steps)
                r = run([self.ssli, "train", "--train=" + self.cache, "--out=" + d,
                         "--epochs=4", "--batch_size=2", "--max_steps=%d" % steps,
                         "--val_every=0", "--net_width=16", "--threads=1", "--seed=1",
                         "--pretext=all"])
                check(r.returncode == 0, "train for the report fixture: " + r.stderr[-500:])
                self.runs[steps] = d

    def argv(self, out, old=False, resume=False):
        data = self.old_data if old else self.data
        if self.command == "cache":
            return [self.ssli, "cache", "--data=" + data, "--out=" + out, "--threads=1"]
        if self.command == "label":
            return [self.ssli, "label", "--data=" + data, "--out=" + out, "--threads=1"]
        if self.command == "train":
            steps = "2" if old else "8"
            return [self.ssli, "train", "--train=" + self.cache, "--out=" + out, "--epochs=4",
                    "--batch_size=2", "--max_steps=" + steps, "--checkpoint_every=1",
                    "--val_every=0", "--net_width=16", "--threads=1", "--seed=1"] + (
                        ["--resume"] if resume else [])
        if self.command == "eval":
            return [self.ssli, "eval", "--model=" + self.model, "--data=" + self.cache,
                    "--out=" + out, "--threads=1", "--eval_batch_size=2"] + (
                        ["--eval_scenes=false"] if old else [])
        if self.command == "render":
            # The smallest scene as the old picture, the largest as the new.
            scene = os.path.join(SAMPLE, "3861.csv" if old else "3828.csv")
            return [self.ssli, "render", "--scene=" + scene, "--out=" + out]
        if self.command == "generate":
            # A 2x2 grid, 40 s of warm-up: one SUMO run of a few seconds.
            return [self.ssli, "generate", "--out=" + out, "--network=grid",
                    "--grid_junctions=2", "--sim_warmup=40", "--scenes=" + ("1" if old else "2"),
                    "--seed=" + ("2" if old else "1"), "--threads=1", "--progress=false",
                    "--overwrite"]
        if self.command == "audit":
            return [self.ssli, "audit", "--predictions=" + self.predictions,
                    "--data=" + self.data, "--out=" + out] + (
                        ["--audit_worst=1", "--audit_pictures=false"] if old else
                        ["--audit_worst=3"])
        if self.command == "report":
            # The run's files are put in place (the report's input), then
            # `ssli report` writes its plots beside them.
            source = self.runs[2 if old else 8]
            os.makedirs(out, exist_ok=True)
            for name in os.listdir(source):
                if not name.endswith(".svg") and os.path.isfile(os.path.join(source, name)):
                    if digest(os.path.join(out, name)) != digest(os.path.join(source, name)):
                        shutil.copy(os.path.join(source, name), out)
            return [self.ssli, "report", out]
        if self.command == "ablate":
            # Two short runs one after the other; the old output is the
            # tables of the same study with no run finished (--tables_only).
            return [self.ssli, "ablate", "--train=" + self.cache, "--val=" + self.cache,
                    "--out=" + out, "--variants=baseline", "--seeds=2", "--max_steps=4",
                    "--batch_size=2", "--net_width=16", "--threads=1", "--val_points=1",
                    "--lr=0.001"] + (["--tables_only"] if old else [])
        raise ValueError(self.command)

    def named_like_reference(self, out, sub, suffix):
        """The files of the reference's directory `sub` ending in `suffix`,
        at their place under `out` (the reference is made first)."""
        d = os.path.join(self.reference, sub)
        names = sorted(n for n in os.listdir(d) if n.endswith(suffix)) if os.path.isdir(d) else []
        return [os.path.join(out, sub, n) for n in names]

    def outputs(self, out):
        """(path, kind): "exact" files are compared bit for bit with the
        reference; "json" files hold timings, so they must only be complete
        JSON; "checkpoint" files must be complete checkpoints while killed
        and bit-exact at the end."""
        if self.command == "label":
            return [(os.path.join(out, "dataset.cache"), "exact"),
                    (os.path.join(out, "label_report.json"), "json")]
        if self.command == "train":
            return [(os.path.join(out, "last.ckpt"), "checkpoint")]
        if self.command == "eval":
            return [(os.path.join(out, "predictions.csv"), "exact"),
                    (os.path.join(out, "metrics.json"), "json")]
        if self.command == "generate":
            # The split is published whole; each map file is atomic.
            return [(os.path.join(out, "train"), "exact")] + [
                (p, "exact") for p in self.named_like_reference(out, "maps", "")]
        if self.command == "audit":
            return [(os.path.join(out, "audit_report.json"), "exact"),
                    (os.path.join(out, "summary.txt"), "exact"),
                    (os.path.join(out, "metrics.json"), "json")] + [
                        (p, "exact") for p in self.named_like_reference(out, "svg", ".svg")]
        if self.command == "report":
            return [(p, "exact") for p in self.named_like_reference(out, "", ".svg")]
        if self.command == "ablate":
            # Finished runs' results survive later kills; the tables are old or
            # new. The JSON files record timings: exact apart from those.
            return [(os.path.join(out, n), "exact")
                    for n in ("table1.md", "table2.md", "val_curve.svg")] + [
                        (os.path.join(out, n), "stable_json")
                        for n in ("table1.json", "table2.json")] + [
                        (p, "stable_json")
                        for p in self.named_like_reference(out, "results", ".json")]
        return [(out, "exact")]


def kind_digest(path, kind):
    return stable_digest(path) if kind == "stable_json" else digest(path)


def complete_json(path):
    try:
        with open(path) as f:
            json.load(f)
        return True
    except (OSError, ValueError):
        return False


def complete_checkpoint(path):
    """Magic, payload size and CRC32 as solver/checkpoint.h lays them out."""
    with open(path, "rb") as f:
        data = f.read()
    if len(data) < 24 or data[:8] != b"SSLICKPT":
        return False
    _, size, crc = struct.unpack_from("<IQI", data, 8)
    return len(data) - 24 == size and zlib.crc32(data[24:]) == crc


def final_argv(case, out):
    resume = case.command == "train" and os.path.exists(os.path.join(out, "last.ckpt"))
    argv = case.argv(out, resume=resume)
    if case.command == "train" and not resume:
        argv.append("--overwrite")
    return argv


def kill_series(case, kills, seed):
    rng = random.Random(seed)
    # The reference is made at the same path as the killed runs (outputs may
    # record their own path), then moved aside.
    out = os.path.join(case.work, "killed")
    reference = os.path.join(case.work, "reference")
    start = time.monotonic()
    r = run(case.argv(out))
    duration = time.monotonic() - start
    check(r.returncode == 0, "reference run: " + r.stderr[-500:])
    os.rename(out, reference)
    case.reference = reference
    if os.path.exists(out + ".lock"):
        os.remove(out + ".lock")
    expected = {os.path.basename(p): kind_digest(p.replace(out, reference, 1), kind)
                for p, kind in case.outputs(out)}

    if case.command == "ablate":
        # A study directory belongs to one plan: no other study's output can
        # be there. What must survive is each finished run's result.
        shutil.rmtree(out, ignore_errors=True)
    else:
        r = run(case.argv(out, old=True))
        check(r.returncode == 0, "old-output run: " + r.stderr[-500:])
    old = {os.path.basename(p): kind_digest(p, kind) for p, kind in case.outputs(out)}
    for i in range(kills):
        delay = rng.uniform(0.0, duration)
        p = subprocess.Popen(final_argv(case, out), stdout=subprocess.DEVNULL,
                             stderr=subprocess.DEVNULL)
        time.sleep(delay)
        p.send_signal(signal.SIGKILL)
        p.wait()
        for path, kind in case.outputs(out):
            name = os.path.basename(path)
            where = "kill %d after %.2fs: %s" % (i, delay, name)
            if kind in ("exact", "stable_json"):
                check(kind_digest(path, kind) in (old.get(name), expected[name]),
                      where + " is neither the old nor the new output")
            elif kind == "json":
                check(complete_json(path) or (old.get(name) is None and not os.path.exists(path)),
                      where + " is not complete JSON")
            else:
                check(complete_checkpoint(path), where + " is not a complete checkpoint")
    # Run to the end: the result is the reference, bit for bit.
    r = run(final_argv(case, out))
    check(r.returncode == 0, "final run after kills: " + r.stderr[-500:])
    for path, kind in case.outputs(out):
        name = os.path.basename(path)
        if kind == "json":
            check(complete_json(path), "after the kills, %s is not complete JSON" % name)
        else:
            check(kind_digest(path, kind) == expected[name],
                  "after the kills, %s differs from the reference" % name)
    if case.command == "train":
        steps = []
        with open(os.path.join(out, "train_log.jsonl")) as f:
            for line in f:
                if line.strip():
                    steps.append(json.loads(line)["step"])
        check(steps == sorted(set(steps)) and len(steps) == 8,
              "train log after kills: steps %s, expected each of 8 once" % steps)
    leftovers = glob.glob(os.path.join(out, "*.tmp.*")) + glob.glob(out + ".tmp.*")
    check(not leftovers, "temporaries of killed runs left after a full run: %s" % leftovers)


def tree_bytes(path):
    if os.path.isfile(path):
        return os.path.getsize(path)
    return sum(os.path.getsize(os.path.join(d, f)) for d, _, files in os.walk(path) for f in files)


def enospc(case):
    if os.geteuid() != 0:
        print("ENOSPC: skipped (needs root to mount a tmpfs)")
        return False
    # The old output, made off the small disk to learn its size.
    name = {"cache": "out.cache", "render": "out.svg"}.get(case.command, "out")
    staging = os.path.join(case.work, "enospc_old_" + name)
    if case.command != "ablate":
        r = run(case.argv(staging, old=True))
        check(r.returncode == 0, "ENOSPC: old-output run: " + r.stderr[-500:])
    # Room for the old output and 16 KB more: not for a new output beside it.
    # (The commands added later get a disk filled to the last block instead:
    # their new files can be smaller than 16 KB.)
    fill = case.command in ("generate", "audit", "report", "ablate")
    size_kb = (tree_bytes(staging) + 16 * 1024) // 4096 * 4 + 4 + (64 if fill else 0)
    mount = os.path.join(case.work, "small_disk")
    os.makedirs(mount, exist_ok=True)
    r = run(["mount", "-t", "tmpfs", "-o", "size=%dk" % size_kb, "tmpfs", mount])
    if r.returncode != 0:
        print("ENOSPC: skipped (cannot mount tmpfs: %s)" % r.stderr.strip())
        return False
    try:
        out = os.path.join(mount, name)
        if os.path.isdir(staging):
            shutil.copytree(staging, out)
        elif os.path.exists(staging):
            shutil.copy(staging, out)
        old = {p: digest(p) for p, _ in case.outputs(out)}
        # report: the input is the old run itself, so the argv copies nothing.
        argv = case.argv(out, old=case.command == "report", resume=case.command == "train")
        if fill:
            free = os.statvfs(mount)
            with open(os.path.join(mount, "filler"), "wb") as f:
                f.write(b"\0" * (free.f_bavail * free.f_frsize))
        r = run(argv)
        check(r.returncode == 1, "ENOSPC: exit status %d, expected 1 (%s)" % (r.returncode,
                                                                             r.stderr[-300:]))
        check("No space left on device" in r.stdout + r.stderr,
              "ENOSPC: message lacks the cause: " + r.stderr[-300:])
        for path, before in old.items():
            check(digest(path) == before, "ENOSPC: old output %s changed" % path)
        leftovers = glob.glob(os.path.join(mount, "**", "*.tmp.*"), recursive=True) + glob.glob(
            os.path.join(mount, "**", ".*.tmp.*"), recursive=True)
        check(not leftovers, "ENOSPC: temporaries left: %s" % leftovers)
    finally:
        run(["umount", mount])
    return True


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--ssli", required=True)
    parser.add_argument("--command", required=True,
                        choices=["cache", "label", "train", "eval", "render", "generate", "audit",
                                 "report", "ablate"])
    parser.add_argument("--work", required=True)
    parser.add_argument("--kills", type=int, default=6)
    parser.add_argument("--seed", type=int, default=1)
    args = parser.parse_args()
    shutil.rmtree(args.work, ignore_errors=True)
    os.makedirs(args.work)
    case = Case(os.path.abspath(args.ssli), os.path.abspath(args.work), args.command)
    case.prepare()
    if not FAILURES:
        kill_series(case, args.kills, args.seed)
        enospc(case)
    if FAILURES:
        print("%s: %d check(s) failed" % (args.command, len(FAILURES)))
        return 1
    print("%s: kill -9 x%d and ENOSPC: old outputs kept, new ones complete, rerun bit-exact"
          % (args.command, args.kills))
    return 0


if __name__ == "__main__":
    sys.exit(main())
