"""PyTorch twin of ssli's nets/ SSL-Interactions network (SPEC §5).

The modules follow LaneGCN's reference code (uber-research/LaneGCN,
lanegcn.py / layers.py) op by op: per-pair query and context projections,
one Linear per LaneConv relation applied to gathered rows, index_add_, and so
on, so it runs the architecture the way the reference PyTorch code does.
Differences from the reference, shared with ssli:
  * M2A uses 12 m, A2A 4 blocks, MapNet 2 blocks, no A2M/M2M (SPEC §5);
  * attention pairs are numbered with each scene's real row offsets (the
    reference skips the offset increments for a scene without pairs);
  * an attention block always normalises (the reference skips the norm when
    the whole batch has no context) and MapNet always runs (the reference
    returns nothing when the batch has no 32-hop edge);
  * the header returns modes in branch order (the reference sorts by score);
  * pretext heads f_RG/CD/DM/TI on [v_T - v_j, d0] (SPEC §5).

State-dict names equal ssli's parameter names except where ssli stacks
tensors: `to_ssli` / `from_ssli` convert (map_net.fuse.relations.<i>.weight =
[ctr | pre0..5 | suc0..5 | left | right] column blocks; header.pred.{k}.*
stacked over the K modes).
"""
import math

import numpy as np
import torch
from torch import nn
from torch.nn import functional as F

NUM_SCALES = 6
PRETEXT_OUTPUTS = {"rg": 1, "cd": 4, "dm": 3, "ti": 5}
RELATION_KEYS = ["ctr"] + [f"pre{i}" for i in range(NUM_SCALES)] + \
                [f"suc{i}" for i in range(NUM_SCALES)] + ["left", "right"]


def default_config():
    return dict(actor_channels=[32, 64, 128], actor_blocks_per_group=2, actor_width=128,
                map_width=128, map_blocks=2, m2a_blocks=2, m2a_distance=12.0, use_a2a=True,
                a2a_blocks=4, a2a_distance=100.0, num_modes=6, future_steps=30,
                pretext=[], pretext_width=128)


class Linear(nn.Module):
    """LaneGCN `Linear`: nn.Linear without bias, GroupNorm(1), optional ReLU."""

    def __init__(self, n_in, n_out, act=True):
        super().__init__()
        self.linear = nn.Linear(n_in, n_out, bias=False)
        self.norm = nn.GroupNorm(1, n_out)
        self.act = act

    def forward(self, x):
        out = self.norm(self.linear(x))
        return F.relu(out) if self.act else out


class Conv1d(nn.Module):
    """LaneGCN `Conv1d`: Conv1d without bias, GroupNorm(1), optional ReLU."""

    def __init__(self, n_in, n_out, kernel_size=3, stride=1, act=True):
        super().__init__()
        self.conv = nn.Conv1d(n_in, n_out, kernel_size=kernel_size,
                              padding=(kernel_size - 1) // 2, stride=stride, bias=False)
        self.norm = nn.GroupNorm(1, n_out)
        self.act = act

    def forward(self, x):
        out = self.norm(self.conv(x))
        return F.relu(out) if self.act else out


class Res1d(nn.Module):
    def __init__(self, n_in, n_out, stride=1):
        super().__init__()
        self.conv1 = nn.Conv1d(n_in, n_out, kernel_size=3, stride=stride, padding=1, bias=False)
        self.conv2 = nn.Conv1d(n_out, n_out, kernel_size=3, padding=1, bias=False)
        self.bn1 = nn.GroupNorm(1, n_out)
        self.bn2 = nn.GroupNorm(1, n_out)
        if stride != 1 or n_out != n_in:
            self.downsample = nn.Sequential(
                nn.Conv1d(n_in, n_out, kernel_size=1, stride=stride, bias=False),
                nn.GroupNorm(1, n_out))
        else:
            self.downsample = None

    def forward(self, x):
        out = F.relu(self.bn1(self.conv1(x)))
        out = self.bn2(self.conv2(out))
        if self.downsample is not None:
            x = self.downsample(x)
        return F.relu(out + x)


class LinearRes(nn.Module):
    def __init__(self, n_in, n_out):
        super().__init__()
        self.linear1 = nn.Linear(n_in, n_out, bias=False)
        self.linear2 = nn.Linear(n_out, n_out, bias=False)
        self.norm1 = nn.GroupNorm(1, n_out)
        self.norm2 = nn.GroupNorm(1, n_out)
        if n_in != n_out:
            self.transform = nn.Sequential(nn.Linear(n_in, n_out, bias=False),
                                           nn.GroupNorm(1, n_out))
        else:
            self.transform = None

    def forward(self, x):
        out = F.relu(self.norm1(self.linear1(x)))
        out = self.norm2(self.linear2(out))
        out = out + (self.transform(x) if self.transform is not None else x)
        return F.relu(out)


class ActorNet(nn.Module):
    def __init__(self, cfg):
        super().__init__()
        n_in = 3
        groups = []
        for i, n_out in enumerate(cfg["actor_channels"]):
            group = [Res1d(n_in, n_out, stride=1 if i == 0 else 2)]
            for _ in range(1, cfg["actor_blocks_per_group"]):
                group.append(Res1d(n_out, n_out))
            groups.append(nn.Sequential(*group))
            n_in = n_out
        self.groups = nn.ModuleList(groups)
        n = cfg["actor_width"]
        self.lateral = nn.ModuleList([Conv1d(c, n, act=False) for c in cfg["actor_channels"]])
        self.output = Res1d(n, n)

    def forward(self, actors):
        out = actors
        outputs = []
        for group in self.groups:
            out = group(out)
            outputs.append(out)
        out = self.lateral[-1](outputs[-1])
        for i in range(len(outputs) - 2, -1, -1):
            out = F.interpolate(out, scale_factor=2, mode="linear", align_corners=False)
            out = out + self.lateral[i](outputs[i])
        return self.output(out)[:, :, -1]


class MapNet(nn.Module):
    def __init__(self, cfg):
        super().__init__()
        n = cfg["map_width"]
        self.input = nn.Sequential(nn.Linear(2, n), nn.ReLU(inplace=True), Linear(n, n, act=False))
        self.seg = nn.Sequential(nn.Linear(2, n), nn.ReLU(inplace=True), Linear(n, n, act=False))
        fuse = {key: [] for key in ["ctr", "norm", "ctr2", "left", "right"] +
                [f"{k}{i}" for i in range(NUM_SCALES) for k in ("pre", "suc")]}
        for _ in range(cfg["map_blocks"]):
            for key in fuse:
                if key == "norm":
                    fuse[key].append(nn.GroupNorm(1, n))
                elif key == "ctr2":
                    fuse[key].append(Linear(n, n, act=False))
                else:
                    fuse[key].append(nn.Linear(n, n, bias=False))
        self.fuse = nn.ModuleDict({k: nn.ModuleList(v) for k, v in fuse.items()})

    def forward(self, graph):
        feat = F.relu(self.input(graph["ctrs"]) + self.seg(graph["feats"]))
        res = feat
        for i in range(len(self.fuse["ctr"])):
            temp = self.fuse["ctr"][i](feat)
            for key in self.fuse:
                if key.startswith("pre") or key.startswith("suc"):
                    k1, k2 = key[:3], int(key[3:])
                    u, v = graph[k1][k2]
                    temp.index_add_(0, u, self.fuse[key][i](feat[v]))
            for key in ("left", "right"):
                u, v = graph[key]
                if len(u) > 0:
                    temp.index_add_(0, u, self.fuse[key][i](feat[v]))
            feat = F.relu(self.fuse["norm"][i](temp))
            feat = self.fuse["ctr2"][i](feat)
            feat = F.relu(feat + res)
            res = feat
        return feat


def attention_pairs(agt_ctrs, agt_offsets, ctx_ctrs, ctx_offsets, dist_th):
    """(hi, wi) of all same-scene pairs within dist_th, in batch rows."""
    hi, wi = [], []
    for s in range(len(agt_offsets) - 1):
        a0, a1 = agt_offsets[s], agt_offsets[s + 1]
        c0, c1 = ctx_offsets[s], ctx_offsets[s + 1]
        if a1 == a0 or c1 == c0:
            continue
        dist = agt_ctrs[a0:a1].view(-1, 1, 2) - ctx_ctrs[c0:c1].view(1, -1, 2)
        dist = torch.sqrt((dist ** 2).sum(2))
        idcs = torch.nonzero(dist <= dist_th, as_tuple=False)
        hi.append(idcs[:, 0] + a0)
        wi.append(idcs[:, 1] + c0)
    if not hi:
        empty = torch.zeros(0, dtype=torch.long)
        return empty, empty
    return torch.cat(hi), torch.cat(wi)


class Att(nn.Module):
    def __init__(self, n_agt, n_ctx):
        super().__init__()
        self.dist = nn.Sequential(nn.Linear(2, n_ctx), nn.ReLU(inplace=True), Linear(n_ctx, n_ctx))
        self.query = Linear(n_agt, n_ctx)
        self.ctx = nn.Sequential(Linear(3 * n_ctx, n_agt), nn.Linear(n_agt, n_agt, bias=False))
        self.agt = nn.Linear(n_agt, n_agt, bias=False)
        self.norm = nn.GroupNorm(1, n_agt)
        self.linear = Linear(n_agt, n_agt, act=False)

    def forward(self, agts, agt_ctrs, ctx, ctx_ctrs, hi, wi):
        res = agts
        dist = self.dist(agt_ctrs[hi] - ctx_ctrs[wi])
        query = self.query(agts[hi])
        c = self.ctx(torch.cat((dist, query, ctx[wi]), 1))
        agts = self.agt(agts)
        agts.index_add_(0, hi, c)
        agts = F.relu(self.norm(agts))
        agts = self.linear(agts)
        return F.relu(agts + res)


class AttDest(nn.Module):
    def __init__(self, n_agt):
        super().__init__()
        self.dist = nn.Sequential(nn.Linear(2, n_agt), nn.ReLU(inplace=True), Linear(n_agt, n_agt))
        self.agt = Linear(2 * n_agt, n_agt)

    def forward(self, agts, agt_ctrs, dest_ctrs):
        n_agt = agts.size(1)
        num_mods = dest_ctrs.size(1)
        dist = self.dist((agt_ctrs.unsqueeze(1) - dest_ctrs).view(-1, 2))
        agts = agts.unsqueeze(1).repeat(1, num_mods, 1).view(-1, n_agt)
        return self.agt(torch.cat((dist, agts), 1))


class Header(nn.Module):
    """LaneGCN PredNet without the final sort."""

    def __init__(self, cfg):
        super().__init__()
        n = cfg["actor_width"]
        self.num_modes = cfg["num_modes"]
        self.steps = cfg["future_steps"]
        self.pred = nn.ModuleList([nn.Sequential(LinearRes(n, n), nn.Linear(n, 2 * self.steps))
                                   for _ in range(self.num_modes)])
        self.att_dest = AttDest(n)
        self.cls = nn.Sequential(LinearRes(n, n), nn.Linear(n, 1))

    def forward(self, actors, actor_ctrs):
        reg = torch.cat([p(actors).unsqueeze(1) for p in self.pred], 1)
        reg = reg.view(reg.size(0), reg.size(1), -1, 2) + actor_ctrs.view(-1, 1, 1, 2)
        dest_ctrs = reg[:, :, -1].detach()
        feats = self.att_dest(actors, actor_ctrs, dest_ctrs)
        cls = self.cls(feats).view(-1, self.num_modes)
        return reg, cls


class PretextHead(nn.Module):
    def __init__(self, feature_width, hidden, num_modes, outputs):
        super().__init__()
        self.blocks = nn.Sequential(LinearRes(feature_width + 1, hidden), LinearRes(hidden, hidden),
                                    nn.Linear(hidden, num_modes * outputs))

    def forward(self, features, target, other, distance):
        x = torch.cat((features[target] - features[other], distance.view(-1, 1)), 1)
        return self.blocks(x)


class Net(nn.Module):
    def __init__(self, cfg):
        super().__init__()
        self.cfg = cfg
        self.actor_net = ActorNet(cfg)
        self.map_net = MapNet(cfg)
        self.m2a = nn.Module()
        self.m2a.att = nn.ModuleList([Att(cfg["actor_width"], cfg["map_width"])
                                      for _ in range(cfg["m2a_blocks"])])
        self.a2a = nn.Module()
        self.a2a.att = nn.ModuleList([Att(cfg["actor_width"], cfg["actor_width"])
                                      for _ in range(cfg["a2a_blocks"] if cfg["use_a2a"] else 0)])
        self.header = Header(cfg)
        for task in cfg["pretext"]:
            setattr(self, "pretext_" + task,
                    PretextHead(cfg["actor_width"], cfg["pretext_width"], cfg["num_modes"],
                                PRETEXT_OUTPUTS[task]))

    def forward(self, batch):
        cfg = self.cfg
        out = {}
        actors = self.actor_net(batch["past"])
        out["actor_net"] = actors
        nodes = self.map_net(batch["graph"])
        out["map_net"] = nodes
        actor_ctrs = batch["ctrs"]
        hi, wi = attention_pairs(actor_ctrs, batch["actor_offsets"], batch["graph"]["ctrs"],
                                 batch["node_offsets"], cfg["m2a_distance"])
        for att in self.m2a.att:
            actors = att(actors, actor_ctrs, nodes, batch["graph"]["ctrs"], hi, wi)
        if len(self.a2a.att) > 0:
            hi, wi = attention_pairs(actor_ctrs, batch["actor_offsets"], actor_ctrs,
                                     batch["actor_offsets"], cfg["a2a_distance"])
            for att in self.a2a.att:
                actors = att(actors, actor_ctrs, actors, actor_ctrs, hi, wi)
        out["features"] = actors
        out["reg"], out["cls"] = self.header(actors, actor_ctrs)
        target, other = batch["pair_target"], batch["pair_other"]
        if len(cfg["pretext"]) > 0:
            distance = torch.sqrt(((actor_ctrs[target] - actor_ctrs[other]) ** 2).sum(1))
            for task in cfg["pretext"]:
                out["pretext_" + task] = getattr(self, "pretext_" + task)(
                    actors, target, other, distance)
        return out


def to_ssli(net):
    """The twin's parameters under ssli's names and layouts: {name: float64 array}."""
    cfg = net.cfg
    sd = {k: v.detach().double().numpy() for k, v in net.state_dict().items()}
    out = {}
    for i in range(cfg["map_blocks"]):
        out[f"map_net.fuse.relations.{i}.weight"] = np.concatenate(
            [sd.pop(f"map_net.fuse.{key}.{i}.weight") for key in RELATION_KEYS], axis=1)
    k_modes = cfg["num_modes"]
    for suffix in ["0.linear1.weight", "0.linear2.weight", "0.norm1.weight", "0.norm1.bias",
                   "0.norm2.weight", "0.norm2.bias", "1.weight", "1.bias"]:
        out[f"header.pred.{{k}}.{suffix}"] = np.concatenate(
            [sd.pop(f"header.pred.{k}.{suffix}") for k in range(k_modes)], axis=0)
    for name in list(sd):
        if name.startswith("pretext_"):
            task, rest = name.split(".", 1)
            # ssli names the head's Sequential entries directly: pretext_rg.0, .1, .2.
            out[task + "." + rest[len("blocks."):]] = sd.pop(name)
    out.update(sd)
    return {k: np.ascontiguousarray(v).reshape(-1) for k, v in out.items()}


def from_ssli(net, params):
    """Loads {ssli name: flat array} into the twin."""
    cfg = net.cfg
    sd = net.state_dict()
    expanded = {}
    for name, flat in params.items():
        flat = np.asarray(flat, dtype=np.float64)
        if name.startswith("map_net.fuse.relations."):
            i = name.split(".")[3]
            n = cfg["map_width"]
            w = flat.reshape(n, len(RELATION_KEYS) * n)
            for r, key in enumerate(RELATION_KEYS):
                expanded[f"map_net.fuse.{key}.{i}.weight"] = w[:, r * n:(r + 1) * n]
        elif name.startswith("header.pred.{k}."):
            suffix = name[len("header.pred.{k}."):]
            parts = np.split(flat, cfg["num_modes"])
            for k in range(cfg["num_modes"]):
                expanded[f"header.pred.{k}.{suffix}"] = parts[k]
        elif name.startswith("pretext_"):
            task, rest = name.split(".", 1)
            expanded[f"{task}.blocks.{rest}"] = flat
        else:
            expanded[name] = flat
    missing = set(sd) - set(expanded)
    extra = set(expanded) - set(sd)
    if missing or extra:
        raise ValueError(f"parameter names differ: missing {sorted(missing)[:5]}, "
                         f"extra {sorted(extra)[:5]}")
    new_sd = {}
    for name, tensor in sd.items():
        value = expanded[name]
        if value.size != tensor.numel():
            raise ValueError(f"{name}: {value.size} values for shape {tuple(tensor.shape)}")
        new_sd[name] = torch.from_numpy(np.ascontiguousarray(value).reshape(tensor.shape)).to(
            tensor.dtype)
    net.load_state_dict(new_sd)


def batch_from_arrays(scenes, dtype=torch.float32):
    """Collates scenes (dicts of numpy arrays, as in the fixture / batch files).

    Each scene: past (N, 60), ctrs (N, 2), graph_ctrs (M, 2), graph_feats (M, 2),
    pre/suc: lists of 6 (u, v) int arrays, left/right (u, v); pairs (P, 2) local rows.
    """
    actor_offsets, node_offsets = [0], [0]
    for s in scenes:
        actor_offsets.append(actor_offsets[-1] + len(s["ctrs"]))
        node_offsets.append(node_offsets[-1] + len(s["graph_ctrs"]))
    cat = lambda key: torch.from_numpy(np.concatenate([s[key] for s in scenes], 0)).to(dtype)

    def edges(get):
        us, vs = [], []
        for s, off in zip(scenes, node_offsets):
            u, v = get(s)
            us.append(np.asarray(u, dtype=np.int64) + off)
            vs.append(np.asarray(v, dtype=np.int64) + off)
        return torch.from_numpy(np.concatenate(us)), torch.from_numpy(np.concatenate(vs))

    graph = {"ctrs": cat("graph_ctrs"), "feats": cat("graph_feats"),
             "pre": [edges(lambda s, i=i: s["pre"][i]) for i in range(NUM_SCALES)],
             "suc": [edges(lambda s, i=i: s["suc"][i]) for i in range(NUM_SCALES)],
             "left": edges(lambda s: s["left"]), "right": edges(lambda s: s["right"])}
    target, other = [], []
    for s, off in zip(scenes, actor_offsets):
        for t, o in np.asarray(s.get("pairs", np.zeros((0, 2))), dtype=np.int64).reshape(-1, 2):
            target.append(t + off)
            other.append(o + off)
    past = cat("past").view(-1, 3, 20)
    return {"past": past, "ctrs": cat("ctrs"), "graph": graph, "actor_offsets": actor_offsets,
            "node_offsets": node_offsets, "pair_target": torch.tensor(target, dtype=torch.long),
            "pair_other": torch.tensor(other, dtype=torch.long)}
