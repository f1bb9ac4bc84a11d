"""Bad input raises ssli.Error (or IndexError/KeyError/TypeError) with the
message the command line prints, never crashes the interpreter; long calls
release the GIL; the module is built without -march=native."""

import json
import os
import threading
import time
from pathlib import Path

import numpy as np
import pytest

import ssli
from conftest import AV1_SCENES, SUMO_SCENES, map_for, run_ssli

GOOD = AV1_SCENES[0].read_text()


def with_field(row, column, value):
    """GOOD with one field of one row replaced."""
    lines = GOOD.splitlines(keepends=True)
    fields = lines[row].rstrip("\n").split(",")
    fields[column] = value
    lines[row] = ",".join(fields) + "\n"
    return "".join(lines)


def cli_message(command, *args):
    """The CLI's message for a failing call: stderr minus 'ssli <command>: '."""
    code, _, err = run_ssli(command, *args, check=False)
    assert code != 0
    prefix = f"ssli {command}: "
    line = next(l for l in err.splitlines() if l.startswith(prefix))
    return line[len(prefix):]


BAD_SCENES = {
    "bad_header.csv": GOOD.replace("OBJECT_TYPE", "KIND", 1),
    "bad_number.csv": with_field(5, 3, "x1"),
    "bad_object_type.csv": with_field(7, 2, "TRUCK"),
    "no_agent.csv": GOOD.replace("AGENT", "OTHERS"),
    "empty.csv": "",
    "binary.csv": "\x00\x01\x02garbage\n\xff",
}


@pytest.mark.parametrize("name", sorted(BAD_SCENES))
def test_bad_scene_raises_the_cli_message(tmp_path, name):
    path = tmp_path / name
    path.write_text(BAD_SCENES[name], errors="surrogateescape")
    with pytest.raises(ssli.Error) as raised:
        ssli.read_scene(str(path))
    assert str(raised.value) == cli_message("inspect", f"--scene={path}")
    assert str(path) in str(raised.value)


def test_missing_files_raise(tmp_path):
    with pytest.raises(ssli.Error) as raised:
        ssli.read_scene(str(tmp_path / "none.csv"))
    assert str(raised.value) == cli_message("inspect", f"--scene={tmp_path / 'none.csv'}")
    with pytest.raises(ssli.Error):
        ssli.read_map(str(tmp_path / "none.xml"))
    with pytest.raises(ssli.Error):
        ssli.Cache(tmp_path / "none.cache")
    with pytest.raises(ssli.Error):
        ssli.Model(tmp_path / "none.ckpt")


def test_bad_map_raises_with_file_and_line(tmp_path):
    path = tmp_path / "bad.xml"
    path.write_text('<ArgoverseVectorMap>\n<node id="0" x="1" y="oops" />\n</ArgoverseVectorMap>\n')
    with pytest.raises(ssli.Error) as raised:
        ssli.read_map(str(path))
    assert str(path) in str(raised.value)
    assert str(raised.value) in cli_message("inspect", f"--scene={AV1_SCENES[0]}",
                                            f"--map={path}")


def test_corrupted_cache_raises_the_cli_message(tmp_path, sumo_cache):
    data = bytearray(Path(sumo_cache).read_bytes())
    truncated = tmp_path / "truncated.cache"
    truncated.write_bytes(data[: len(data) // 2])
    with pytest.raises(ssli.Error) as raised:
        ssli.Cache(truncated)
    assert str(raised.value) == cli_message("inspect", f"--cache={truncated}", "--scene=0")
    # A flipped byte in the middle of the records: that record's checksum
    # (or size) catches it; every other record still reads.
    data[len(data) // 2] ^= 0xFF
    flipped = tmp_path / "flipped.cache"
    flipped.write_bytes(bytes(data))
    cache = ssli.Cache(flipped)
    bad = []
    for i in range(len(cache)):
        try:
            cache[i]
        except ssli.Error as e:
            bad.append((i, str(e)))
    assert len(bad) == 1
    index, message = bad[0]
    # (A name no record has makes the command read every record.)
    assert message == cli_message("inspect", f"--cache={flipped}", "--scene=no_such_scene")
    with pytest.raises(ssli.Error):
        list(cache.batches(batch_size=4))


def test_bad_checkpoint_raises_the_cli_message(tmp_path, sumo_cache):
    path = tmp_path / "bad.ckpt"
    path.write_bytes(b"SSLI not really a checkpoint")
    with pytest.raises(ssli.Error) as raised:
        ssli.Model(path)
    assert str(raised.value) in cli_message("eval", f"--model={path}", f"--data={sumo_cache}",
                                            f"--out={tmp_path / 'eval'}")


def test_preprocess_errors():
    scene = ssli.read_scene(str(AV1_SCENES[0]))
    with pytest.raises(ssli.Error, match="frame must be robust or paper"):
        ssli.preprocess(scene, None, frame="bogus")
    with pytest.raises(TypeError):
        ssli.preprocess("not a scene")
    with pytest.raises(TypeError):
        ssli.label(scene, "not a map")
    with pytest.raises(ssli.Error):
        ssli.collate([None])


GT = np.cumsum(np.ones((30, 2)), axis=0)
BAD_METRICS = [
    ({1: [GT[:, :1]]}, {1: GT}, None, "forecasts must be"),
    ({1: [GT]}, {1: GT[:, :1]}, None, "forecasts must be"),
    ({1: [GT[:10]]}, {1: GT}, None, "forecasts have 10 steps"),
    ({1: [GT + np.nan]}, {1: GT}, None, ""),
    ({1: [GT, GT]}, {1: GT}, {1: [0.5]}, "probabilities"),
    ({1: [GT, GT]}, {1: GT}, {1: [-1.0, 2.0]}, ""),
    ({1: [GT, GT]}, {1: GT}, {1: [0.0, 0.0]}, ""),
    ({1: [GT]}, {2: GT}, None, "no forecast"),
    ({1: [GT]}, {1: GT}, {2: [1.0]}, "no probabilities"),
    ({}, {}, None, "no scenes"),
    ({1: [["a", "b"]] * 30}, {1: GT}, None, "not numeric"),
    ({1: []}, {1: GT}, None, ""),
    ({1: [np.zeros((40, 2))]}, {1: np.zeros((40, 2))}, None, "40 steps"),
    ([GT], {1: GT}, None, "must be dicts"),
]


@pytest.mark.parametrize("case", range(len(BAD_METRICS)))
def test_bad_metrics_input_raises(case):
    forecasts, gts, probabilities, message = BAD_METRICS[case]
    with pytest.raises(ssli.Error, match=message):
        ssli.metrics(forecasts, gts, None, 6, 30, 2.0, probabilities)


@pytest.mark.parametrize("k,horizon,threshold", [(0, 30, 2.0), (6, 0, 2.0), (6, 31, 2.0),
                                                 (6, 30, -1.0), (6, 30, float("nan"))])
def test_bad_metric_options_raise(k, horizon, threshold):
    with pytest.raises(ssli.Error):
        ssli.metrics({1: [GT]}, {1: GT}, None, k, horizon, threshold)


def test_bad_labels_for_metrics_raise():
    modes = np.stack([GT, GT])[:, None]
    truth = np.stack([GT, GT])
    with pytest.raises(ssli.Error, match="outside its 2 agents"):
        ssli.metrics({1: modes}, {1: truth}, interacting={1: [5]}, interacting_weak={1: [False]})
    with pytest.raises(ssli.Error):
        ssli.metrics({1: modes}, {1: truth}, interacting={1: [0]}, interacting_weak={1: [False]})
    with pytest.raises(ssli.Error, match="equally long"):
        ssli.metrics({1: modes}, {1: truth}, interacting={1: [1]}, interacting_weak={1: []})
    with pytest.raises(ssli.Error, match="unknown agent class"):
        ssli.metrics({1: modes}, {1: truth}, agent_classes={1: ["car", "spaceship"]})


def test_long_calls_release_the_gil(sumo_cache):
    # One call long enough to measure (the batch grows until it takes
    # >= 0.15 s), run on a worker thread: this thread keeps ticking while the
    # worker is inside it only if the call released the GIL; otherwise it
    # would be stuck until the call returned (a tick or two at most).
    cache = ssli.Cache(sumo_cache)
    records = list(range(len(cache)))
    repeat = 1
    while True:
        start = time.perf_counter()
        cache.read_batch(records * repeat)
        if time.perf_counter() - start >= 0.15 or repeat >= 512:
            break
        repeat *= 2
    inside = threading.Event()
    done = threading.Event()

    def work():
        inside.set()
        cache.read_batch(records * repeat)
        done.set()

    worker = threading.Thread(target=work)
    worker.start()
    inside.wait()
    ticks = 0
    while not done.is_set():
        ticks += 1
        time.sleep(0.001)
    worker.join()
    assert ticks >= 20, ticks


def test_module_is_not_built_for_the_native_cpu():
    build = Path(ssli._ssli.__file__).resolve().parents[2]
    commands = json.loads((build / "compile_commands.json").read_text())
    python_units = [c for c in commands if "/python/" in c["file"]]
    assert python_units
    for unit in python_units:
        text = unit.get("command", " ".join(unit.get("arguments", [])))
        assert "-march" not in text and "-mavx" not in text, unit["file"]
