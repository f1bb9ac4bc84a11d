"""ssli.label against `ssli label --dump_pairs` on the SUMO fixture (with its
maps) and on the real Argoverse samples (map-free)."""

import csv
import math

import numpy as np
import pytest

import ssli
from conftest import AV1_SCENES, SUMO_SCENES, map_for

COLUMNS = ["scene", "target", "other", "d_min", "oncoming", "kept", "intent", "rg", "cd", "dm",
           "ti"]


def dump_rows(path):
    with open(path, newline="") as f:
        reader = csv.reader(f)
        assert next(reader) == COLUMNS
        rows = {}
        for row in reader:
            rows.setdefault(row[0], []).append(row)
    return rows


def as_dump_rows(table):
    """The table formatted as interact/pair_table.cc prints it."""
    def fixed(v):
        return "" if math.isnan(v) else f"{v:.4f}"

    def cls(v):
        return "" if v < 0 else str(int(v))

    n = len(table["other"])
    return [[table["scene"][i], table["target"][i], table["other"][i], fixed(table["d_min"][i]),
             str(int(table["oncoming"][i])), str(int(table["kept"][i])), table["intent"][i],
             fixed(table["rg"][i]), cls(table["cd"][i]), cls(table["dm"][i]), cls(table["ti"][i])]
            for i in range(n)]


def test_label_equals_dump_pairs_with_maps(sumo_labels):
    _, pairs = sumo_labels
    expect = dump_rows(pairs)
    kept = 0
    for path in SUMO_SCENES:
        scene = ssli.read_scene(str(path))
        table = ssli.label(scene, map_for(scene))
        assert sorted(table) == sorted(COLUMNS)
        assert as_dump_rows(table) == expect.get(path.stem, []), path.stem
        kept += int(table["kept"].sum())
    assert kept > 0  # the fixture has interacting pairs, so CD/DM/TI are compared


def test_label_equals_dump_pairs_on_real_argoverse(av1_labels):
    _, pairs = av1_labels
    expect = dump_rows(pairs)
    rows = 0
    for path in AV1_SCENES:
        table = ssli.label(ssli.read_scene(str(path)))
        assert as_dump_rows(table) == expect.get(path.stem, []), path.stem
        rows += len(table["other"])
    assert rows == sum(len(v) for v in expect.values()) > 0


def test_label_columns_are_typed_arrays():
    scene = ssli.read_scene(str(SUMO_SCENES[0]))
    table = ssli.label(scene, map_for(scene))
    assert table["d_min"].dtype == np.float64 and table["kept"].dtype == bool
    assert table["ti"].dtype == np.int8
    kept = table["kept"]
    assert (table["cd"][kept] >= 0).all() and (table["cd"][~kept] == -1).all()
    assert not np.isnan(table["d_min"]).any()  # exact distances, as --dump_pairs


def test_label_rejects_an_unknown_frame():
    with pytest.raises(ssli.Error, match="frame must be robust or paper"):
        ssli.label(ssli.read_scene(str(AV1_SCENES[0])), None, frame="sideways")
