"""ssli.preprocess against the records `ssli cache` writes, and ssli.Cache:
len, index, name, batched iteration, a PyTorch DataLoader over it."""

import numpy as np
import pytest
import torch

import ssli
from conftest import AV1_SCENES, SUMO_SCENES, map_for, run_ssli

TENSOR_KEYS = ["past", "ctrs", "future", "future_valid", "node_ctrs", "node_feats", "node_turn",
               "node_control", "node_intersect", "lane_id"]
EDGE_KEYS = [f"{kind}_{hops}" for kind in ("pre", "suc") for hops in (1, 2, 4, 8, 16, 32)] + [
    "left", "right"]


def assert_same_tensors(a, b):
    assert a.name == b.name and a.city == b.city
    assert a.track_id == b.track_id and a.agent_class == b.agent_class
    assert a.object_type == b.object_type
    np.testing.assert_array_equal(a.frame_origin, b.frame_origin)
    assert a.frame_heading == b.frame_heading
    x, y = a.arrays(), b.arrays()
    for key in TENSOR_KEYS:
        assert x[key].dtype == y[key].dtype, key
        np.testing.assert_array_equal(x[key], y[key], err_msg=key)
    assert sorted(x["edges"]) == sorted(EDGE_KEYS)
    for key in EDGE_KEYS:
        for i in range(2):
            np.testing.assert_array_equal(x["edges"][key][i], y["edges"][key][i], err_msg=key)


def test_preprocess_equals_the_cache_with_maps(sumo_cache):
    cache = ssli.Cache(sumo_cache)
    assert len(cache) == len(SUMO_SCENES) == 20
    for path in SUMO_SCENES:
        scene = ssli.read_scene(str(path))
        tensors = ssli.preprocess(scene, map_for(scene))
        assert tensors.num_nodes > 0
        assert_same_tensors(tensors, cache[path.stem])


def test_preprocess_equals_the_cache_on_real_argoverse(work):
    out = work / "av1.cache"
    run_ssli("cache", f"--data={AV1_SCENES[0].parent}", f"--out={out}")
    cache = ssli.Cache(out)
    assert cache.names() == [p.stem for p in AV1_SCENES]
    for path in AV1_SCENES:
        tensors = ssli.preprocess(ssli.read_scene(str(path)))
        assert tensors.num_nodes == 0  # map-free
        assert tensors.track_id[0] == ssli.read_scene(str(path)).track_id[
            ssli.read_scene(str(path)).target_index]
        assert_same_tensors(tensors, cache[path.stem])


def test_preprocess_shapes_follow_spec_section_1():
    scene = ssli.read_scene(str(SUMO_SCENES[0]))
    t = ssli.preprocess(scene, map_for(scene)).arrays()
    n = t["ctrs"].shape[0]
    assert t["past"].shape == (n, 60) and t["future"].shape == (n, 60)
    assert t["future_valid"].shape == (n, 30) and t["past"].dtype == np.float32
    np.testing.assert_allclose(t["ctrs"][0], [0.0, 0.0], atol=1e-5)  # target frame origin
    m = t["node_ctrs"].shape[0]
    for key in EDGE_KEYS:
        u, v = t["edges"][key]
        assert u.shape == v.shape and u.dtype == np.int32
        assert ((u >= 0) & (u < m) & (v >= 0) & (v < m)).all()


def test_paper_frame_differs_from_robust():
    scene = ssli.read_scene(str(AV1_SCENES[0]))
    robust = ssli.preprocess(scene)
    paper = ssli.preprocess(scene, None, frame="paper")
    assert robust.frame_heading != paper.frame_heading


def test_cache_index_name_and_errors(sumo_cache):
    cache = ssli.Cache(sumo_cache)
    names = cache.names()
    assert names == [p.stem for p in SUMO_SCENES]
    assert cache[0].name == names[0] and cache[-1].name == names[-1]
    assert cache[np.int64(3)].name == names[3]
    assert cache.index_of(names[5]) == 5 and cache.index_of("no such") == -1
    assert [s.name for s in cache] == names
    assert cache.metadata["frame"] == "robust"
    with pytest.raises(IndexError):
        cache[len(cache)]
    with pytest.raises(IndexError):
        cache[-len(cache) - 1]
    with pytest.raises(KeyError):
        cache["no such scene"]
    with pytest.raises(TypeError):
        cache[1.5]


def test_batches_concatenate_the_scenes(sumo_cache):
    cache = ssli.Cache(sumo_cache)
    seen = []
    for batch in cache.batches(batch_size=6):
        scenes = [cache[int(r)] for r in batch["records"]]
        assert batch["names"] == [s.name for s in scenes]
        sizes = [s.num_actors for s in scenes]
        np.testing.assert_array_equal(batch["actor_offset"], np.concatenate([[0], np.cumsum(sizes)]))
        nodes = [s.num_nodes for s in scenes]
        np.testing.assert_array_equal(batch["node_offset"], np.concatenate([[0], np.cumsum(nodes)]))
        np.testing.assert_array_equal(batch["actor_scene"], np.repeat(np.arange(len(scenes)), sizes))
        for key in ("past", "ctrs", "future", "future_valid", "node_ctrs", "lane_id"):
            np.testing.assert_array_equal(
                batch[key], np.concatenate([s.arrays()[key] for s in scenes]), err_msg=key)
        u, v = batch["edges"]["suc_1"]
        expect_u = np.concatenate([s.arrays()["edges"]["suc_1"][0] + off
                                   for s, off in zip(scenes, batch["node_offset"])])
        np.testing.assert_array_equal(u, expect_u)
        seen += list(batch["records"])
    assert seen == list(range(20))
    assert [len(b["names"]) for b in cache.batches(batch_size=6, drop_last=True)] == [6, 6, 6]


def test_shuffled_batches_are_deterministic_by_seed(sumo_cache):
    cache = ssli.Cache(sumo_cache)
    first = [list(b["records"]) for b in cache.batches(batch_size=4, shuffle=True, seed=7)]
    again = [list(b["records"]) for b in cache.batches(batch_size=4, shuffle=True, seed=7)]
    other = [list(b["records"]) for b in cache.batches(batch_size=4, shuffle=True, seed=8)]
    assert first == again and first != other
    assert sorted(sum(first, [])) == list(range(20))
    with pytest.raises(ValueError):
        next(cache.batches(batch_size=0))


def test_collate_equals_read_batch(sumo_cache):
    cache = ssli.Cache(sumo_cache)
    a = ssli.collate([cache[2], cache[7], cache[1]]).arrays()
    b = cache.read_batch([2, 7, 1]).arrays()
    for key in ("past", "future", "node_feats", "actor_offset", "node_offset"):
        np.testing.assert_array_equal(a[key], b[key])


class CacheDataset(torch.utils.data.Dataset):
    """The smallest Dataset over an ssli cache: one scene's arrays per item."""

    def __init__(self, path):
        self.cache = ssli.Cache(path)

    def __len__(self):
        return len(self.cache)

    def __getitem__(self, i):
        a = self.cache[i].arrays()
        return {"name": self.cache[i].name, "past": torch.from_numpy(np.array(a["past"])),
                "future": torch.from_numpy(np.array(a["future"])),
                "future_valid": torch.from_numpy(np.array(a["future_valid"]))}


def collate_actors(items):
    sizes = [len(item["past"]) for item in items]
    return {"names": [item["name"] for item in items],
            "past": torch.cat([item["past"] for item in items]),
            "future": torch.cat([item["future"] for item in items]),
            "future_valid": torch.cat([item["future_valid"] for item in items]),
            "targets": torch.tensor(np.concatenate([[0], np.cumsum(sizes)[:-1]]))}


@pytest.mark.parametrize("workers", [0, 2])
def test_torch_dataloader_over_the_cache(sumo_cache, workers):
    loader = torch.utils.data.DataLoader(CacheDataset(sumo_cache), batch_size=4, shuffle=False,
                                         collate_fn=collate_actors, num_workers=workers)
    cache = ssli.Cache(sumo_cache)
    names = []
    for batch in loader:
        names += batch["names"]
        expect = np.concatenate([cache[n].arrays()["past"] for n in batch["names"]])
        assert batch["past"].dtype == torch.float32
        np.testing.assert_array_equal(batch["past"].numpy(), expect)
        # Mask channel (2) at step 19: every target is observed now (SPEC §1).
        assert torch.all(batch["past"][batch["targets"]][:, 2 * 20 + 19] == 1)
    assert names == cache.names()
