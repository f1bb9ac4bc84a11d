"""Fixtures of the Python-binding tests (tests/python/CMakeLists.txt runs each
file through pytest with SSLI_BIN, SSLI_SOURCE_DIR and PYTHONPATH set).

The command line writes the reference outputs (caches, --dump_pairs tables,
a tiny trained network and its `ssli eval`) once per test file, into a
temporary directory; the tests compare the module's answers with them.
"""

import os
import subprocess
from pathlib import Path

import pytest

SOURCE_DIR = Path(os.environ.get("SSLI_SOURCE_DIR", Path(__file__).resolve().parents[2]))
DATA = SOURCE_DIR / "tests" / "data"
SUMO = DATA / "sumo_fixture"
SUMO_SCENES = sorted((SUMO / "val").glob("*.csv"))
SUMO_MAPS = SUMO / "maps"
AV1_SCENES = sorted((DATA / "argoverse_sample" / "data").glob("*.csv"))
ORACLES = DATA / "eval_forecasting_oracles.json"


def ssli_bin():
    path = os.environ.get("SSLI_BIN")
    if not path:
        pytest.fail("SSLI_BIN is not set (run through ctest)")
    return path


def run_ssli(*args, check=True):
    """Runs the command line; returns (exit code, stdout, stderr)."""
    done = subprocess.run([ssli_bin(), *map(str, args)], capture_output=True, text=True,
                          env={**os.environ, "GLOG_logtostderr": "1"})
    if check and done.returncode != 0:
        pytest.fail(f"ssli {' '.join(map(str, args))} failed:\n{done.stderr}")
    return done.returncode, done.stdout, done.stderr


@pytest.fixture(scope="session")
def work(tmp_path_factory):
    return tmp_path_factory.mktemp("ssli")


@pytest.fixture(scope="session")
def sumo_labels(work):
    """`ssli label` of the SUMO fixture with its maps: (cache, pairs.csv)."""
    out = work / "sumo_labels"
    run_ssli("label", f"--data={SUMO / 'val'}", f"--map={SUMO_MAPS}", f"--out={out}",
             f"--dump_pairs={work / 'sumo_pairs.csv'}", "--threads=2")
    return out / "dataset.cache", work / "sumo_pairs.csv"


@pytest.fixture(scope="session")
def av1_labels(work):
    """`ssli label` of the real Argoverse samples, map-free: (cache, pairs.csv)."""
    out = work / "av1_labels"
    run_ssli("label", f"--data={DATA / 'argoverse_sample' / 'data'}", f"--out={out}",
             f"--dump_pairs={work / 'av1_pairs.csv'}", "--threads=2")
    return out / "dataset.cache", work / "av1_pairs.csv"


@pytest.fixture(scope="session")
def sumo_cache(work):
    """`ssli cache` of the SUMO fixture with its maps."""
    out = work / "sumo.cache"
    run_ssli("cache", f"--data={SUMO / 'val'}", f"--map={SUMO_MAPS}", f"--out={out}", "--threads=2")
    return out


@pytest.fixture(scope="session")
def tiny_model(work, sumo_labels):
    """A 2-step width-16 network on the labeled fixture and `ssli eval` of it:
    (checkpoint, eval directory holding predictions.csv and metrics.json)."""
    cache, _ = sumo_labels
    run = work / "tiny_run"
    run_ssli("train", f"--train={cache}", f"--out={run}", "--epochs=1", "--batch_size=4",
             "--max_steps=2", "--val_every=0", "--net_width=16", "--threads=1", "--seed=1")
    evaluation = work / "tiny_eval"
    run_ssli("eval", f"--model={run / 'last.ckpt'}", f"--data={cache}", f"--out={evaluation}",
             "--threads=1")
    return run / "last.ckpt", evaluation


def map_for(scene):
    """The fixture map of a SUMO scene (CITY_NAME = map name), as `--map=DIR` picks it."""
    import ssli
    return ssli.read_map(str(SUMO_MAPS / f"{scene.city}.xml"))
