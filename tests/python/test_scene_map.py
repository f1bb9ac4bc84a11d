"""ssli.read_scene and ssli.read_map against an independent reading of the
same files with Python's csv and xml modules."""

import csv
import gc
import re
import xml.etree.ElementTree as ET

import numpy as np
import pytest

import ssli
from conftest import AV1_SCENES, SUMO_MAPS, SUMO_SCENES, run_ssli


def parse_csv(path):
    """Tracks in order of first appearance; steps = ranks of the timestamps."""
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    stamps = sorted({float(r["TIMESTAMP"]) for r in rows})
    step_of = {t: i for i, t in enumerate(stamps)}
    order, types, xy = [], {}, {}
    for r in rows:
        tid = r["TRACK_ID"]
        if tid not in types:
            order.append(tid)
            types[tid] = r["OBJECT_TYPE"]
            xy[tid] = {}
        xy[tid][step_of[float(r["TIMESTAMP"])]] = (float(r["X"]), float(r["Y"]))
    return rows[0]["CITY_NAME"], stamps, order, types, xy


@pytest.mark.parametrize("path", AV1_SCENES + SUMO_SCENES[:3], ids=lambda p: p.name)
def test_read_scene_matches_csv(path):
    scene = ssli.read_scene(str(path))
    city, stamps, order, types, xy = parse_csv(path)
    assert scene.name == path.stem
    assert scene.city == city
    np.testing.assert_array_equal(scene.timestamps, stamps)
    assert scene.track_id == order
    assert scene.object_type == [types[t] for t in order]
    assert len(scene) == len(order)
    assert scene.track_id[scene.target_index] == next(t for t in order if types[t] == "AGENT")
    assert scene.object_type[scene.av_index] == "AV"
    expect_valid = np.zeros((len(order), 50), dtype=bool)
    expect_xy = np.full((len(order), 50, 2), np.nan)
    for i, tid in enumerate(order):
        for step, point in xy[tid].items():
            expect_valid[i, step] = True
            expect_xy[i, step] = point
    np.testing.assert_array_equal(scene.valid, expect_valid)
    np.testing.assert_array_equal(scene.xy, expect_xy)  # NaN where no row


def test_read_scene_agent_classes_from_side_file():
    path = SUMO_SCENES[0]
    scene = ssli.read_scene(str(path))
    with open(path.with_suffix(".classes"), newline="") as f:
        classes = {r["TRACK_ID"]: r["CLASS"] for r in csv.DictReader(f)}
    assert scene.agent_class == [classes.get(t, "unknown") for t in scene.track_id]
    assert "car" in scene.agent_class


def test_real_argoverse_scene_has_unknown_classes():
    scene = ssli.read_scene(str(AV1_SCENES[0]))
    assert set(scene.agent_class) == {"unknown"}


@pytest.mark.parametrize("name", ["SUMO_GRID", "SUMO_PRIORITY"])
def test_read_map_matches_xml(name):
    path = SUMO_MAPS / f"{name}.xml"
    root = ET.parse(path).getroot()
    nodes = {n.get("id"): (float(n.get("x")), float(n.get("y"))) for n in root.iter("node")}
    ways = list(root.iter("way"))
    lane_map = ssli.read_map(str(path))
    assert lane_map.city == name
    assert len(lane_map) == len(ways)
    np.testing.assert_array_equal(lane_map.lane_id, [int(w.get("lane_id")) for w in ways])
    for i in (0, len(ways) // 2, len(ways) - 1):
        tags = {t.get("k"): t.get("v") for t in ways[i].iter("tag")}
        points = [nodes[nd.get("ref")] for nd in ways[i].iter("nd")]
        np.testing.assert_array_equal(lane_map.centerline(i), points)
        lane = lane_map.lane(i)
        assert lane["turn_direction"] == tags["turn_direction"]
        assert ssli.TURN_DIRECTIONS[lane_map.turn_direction[i]] == tags["turn_direction"]
        assert lane["is_intersection"] == (tags["is_intersection"] == "True")
        assert lane_map.is_intersection[i] == (tags["is_intersection"] == "True")
        assert lane_map.has_traffic_control[i] == (tags["has_traffic_control"] == "True")
        assert lane["l_neighbor_id"] == (None if tags["l_neighbor_id"] == "None"
                                         else int(tags["l_neighbor_id"]))
        assert lane_map.index_of(lane["id"]) == i
    assert lane_map.index_of(-12345) == -1


def test_lanes_in_box_agrees_with_brute_force():
    lane_map = ssli.read_map(str(SUMO_MAPS / "SUMO_GRID.xml"))
    box = (50.0, 50.0, 150.0, 150.0)
    expect = []
    for i in range(len(lane_map)):
        c = lane_map.centerline(i)
        lo, hi = c.min(axis=0), c.max(axis=0)
        if lo[0] <= box[2] and box[0] <= hi[0] and lo[1] <= box[3] and box[1] <= hi[1]:
            expect.append(i)
    assert expect  # the box is inside the grid
    np.testing.assert_array_equal(lane_map.lanes_in_box(*box), expect)


def test_views_are_read_only_and_keep_their_owner_alive():
    scene = ssli.read_scene(str(AV1_SCENES[0]))
    stamps = scene.timestamps
    expect = np.array(stamps)
    assert not stamps.flags.writeable
    with pytest.raises(ValueError):
        stamps[0] = 1.0
    lane_map = ssli.read_map(str(SUMO_MAPS / "SUMO_GRID.xml"))
    line = lane_map.centerline(3)
    assert np.shares_memory(line, lane_map.centerline(3))  # a view, not a copy
    expect_line = np.array(line)
    del scene, lane_map
    gc.collect()
    np.testing.assert_array_equal(stamps, expect)  # the owners live on in the views
    np.testing.assert_array_equal(line, expect_line)


def test_copies_are_writable_and_independent():
    scene = ssli.read_scene(str(AV1_SCENES[0]))
    xy = scene.xy
    xy[:] = 0.0
    assert not np.array_equal(scene.xy, xy)


@pytest.mark.parametrize("path", AV1_SCENES, ids=lambda p: p.name)
def test_read_scene_agrees_with_ssli_inspect(path):
    _, out, _ = run_ssli("inspect", f"--scene={path}")
    match = re.search(r": (\d+) tracks \((\d+) observed at step 19\), ([0-9.]+) s span", out)
    assert match, out
    scene = ssli.read_scene(str(path))
    assert len(scene) == int(match.group(1))
    assert int(scene.valid[:, 19].sum()) == int(match.group(2))
    assert f"{scene.timestamps[49] - scene.timestamps[0]:.3f}" == match.group(3)
