#!/usr/bin/env python3
"""Independent map-free labeler for the five real Argoverse sample files.

A second implementation of SPEC §1 (smoother, target frame, actor rule),
§2 (candidates, d_Tj, oncoming), §3 (map-free intent) and §4 (RG, CD, DM,
map-free TI), written from the SPEC text in plain Python (no numpy) and
sharing no code with interact/. The smoother is solved by iteratively
reweighted least squares (the Huber objective is convex, so IRLS reaches the
same minimiser Ceres does). Its output is pasted into
argoverse_sample_test.cc as the expected values:

    python3 tests/interact/argoverse_reference.py tests/data/argoverse_sample/data/*.csv
"""
import csv
import math
import os
import sys

STEPS, NOW = 50, 19
HUBER_A, LAMBDA, MOVING = 0.5, 30.0, 0.5


def read_scene(path):
    rows = list(csv.DictReader(open(path)))
    stamps = sorted({float(r["TIMESTAMP"]) for r in rows})
    assert len(stamps) == STEPS, path
    rank = {t: i for i, t in enumerate(stamps)}
    tracks, order = {}, []
    for r in rows:
        tid = r["TRACK_ID"]
        if tid not in tracks:
            tracks[tid] = {"type": r["OBJECT_TYPE"], "xy": [None] * STEPS}
            order.append(tid)
        tracks[tid]["xy"][rank[float(r["TIMESTAMP"])]] = (float(r["X"]), float(r["Y"]))
    return stamps, [(tid, tracks[tid]) for tid in order]


def solve(a, b):
    """Gaussian elimination with partial pivoting; b is a list of columns."""
    n = len(a)
    m = [row[:] + [col[i] for col in b] for i, row in enumerate(a)]
    for c in range(n):
        p = max(range(c, n), key=lambda r: abs(m[r][c]))
        m[c], m[p] = m[p], m[c]
        for r in range(c + 1, n):
            f = m[r][c] / m[c][c]
            if f:
                for k in range(c, len(m[r])):
                    m[r][k] -= f * m[c][k]
    x = [[0.0] * n for _ in b]
    for j in range(len(b)):
        for r in range(n - 1, -1, -1):
            s = m[r][n + j] - sum(m[r][k] * x[j][k] for k in range(r + 1, n))
            x[j][r] = s / m[r][r]
    return x


def smooth(xy, stamps, first_step=0, last_step=STEPS - 1):
    obs = [s for s in range(first_step, last_step + 1) if xy[s] is not None]
    f, l = obs[0], obs[-1]
    n = l - f + 1
    # Initial guess: observations, linear interpolation across gaps.
    p = [None] * n
    for a, b in zip(obs, obs[1:] + [None]):
        p[a - f] = xy[a]
        if b is not None:
            for g in range(a + 1, b):
                u = (g - a) / (b - a)
                p[g - f] = tuple((1 - u) * xy[a][k] + u * xy[b][k] for k in range(2))
    if n >= 3:
        dtd = [[0.0] * n for _ in range(n)]
        for t in range(1, n - 1):
            c = {t - 1: 1.0, t: -2.0, t + 1: 1.0}
            for i, ci in c.items():
                for j, cj in c.items():
                    dtd[i][j] += LAMBDA * ci * cj
        for _ in range(2000):
            w = [0.0] * n
            for s in obs:
                r2 = (p[s - f][0] - xy[s][0]) ** 2 + (p[s - f][1] - xy[s][1]) ** 2
                w[s - f] = 1.0 if r2 <= HUBER_A ** 2 else HUBER_A / math.sqrt(r2)
            a = [[dtd[i][j] + (w[i] if i == j else 0.0) for j in range(n)] for i in range(n)]
            rhs = [[w[i] * (xy[i + f][k] if xy[i + f] is not None and w[i] else 0.0)
                    for i in range(n)] for k in range(2)]
            x = solve(a, rhs)
            new = [(x[0][i], x[1][i]) for i in range(n)]
            change = max(max(abs(new[i][0] - p[i][0]), abs(new[i][1] - p[i][1])) for i in range(n))
            p = new
            if change < 1e-13:
                break
    pos = {f + i: p[i] for i in range(n)}
    speed, raw, moving = {}, {}, {}
    for t in range(f, l + 1):
        if f == l:
            speed[t], moving[t] = 0.0, False
            continue
        a, b = max(f, t - 1), min(l, t + 1)
        dx, dy = pos[b][0] - pos[a][0], pos[b][1] - pos[a][1]
        speed[t] = math.hypot(dx, dy) / (stamps[b] - stamps[a])
        raw[t] = math.atan2(dy, dx)
        moving[t] = speed[t] >= MOVING
    heading = None
    if any(moving.values()):
        heading = {}
        for t in range(f, l + 1):
            for r in range(0, n):
                if t - r >= f and moving[t - r]:
                    heading[t] = raw[t - r]
                    break
                if t + r <= l and moving[t + r]:
                    heading[t] = raw[t + r]
                    break
    return {"first": f, "last": l, "pos": pos, "speed": speed, "heading": heading}


def angle_diff(a, b):
    d = math.fmod(abs(a - b), 2 * math.pi)
    return 2 * math.pi - d if d > math.pi else d


def wrap(a):
    a = math.remainder(a, 2 * math.pi)
    return a + 2 * math.pi if a <= -math.pi else a


def label_position(xy, sm, s):
    if xy[s] is not None:
        return xy[s]
    if sm["first"] <= s <= sm["last"]:
        return sm["pos"][s]
    return None


def dist(a, b):
    return math.sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]))


def label(path):
    stamps, tracks = read_scene(path)
    target_id, target = next((tid, t) for tid, t in tracks if t["type"] == "AGENT")
    txy = target["xy"]
    # Robust target frame: smoother over observed steps 0..19 only.
    obs_sm = smooth(txy, stamps, 0, NOW)
    if obs_sm["heading"] is not None:
        h0 = obs_sm["heading"][NOW]
    elif txy[NOW - 1] is not None and txy[NOW - 1] != txy[NOW]:
        h0 = math.atan2(txy[NOW][1] - txy[NOW - 1][1], txy[NOW][0] - txy[NOW - 1][0])
    else:
        h0 = 0.0
    c, s_ = math.cos(h0), math.sin(h0)
    ox, oy = txy[NOW]
    to_frame = lambda p: (c * (p[0] - ox) + s_ * (p[1] - oy), -s_ * (p[0] - ox) + c * (p[1] - oy))

    tsm = smooth(txy, stamps)
    last = max(s for s in range(STEPS) if txy[s] is not None)
    # §3 map-free intent.
    moved = dist(tsm["pos"][tsm["last"]], tsm["pos"][tsm["first"]])
    dpsi = 0.0
    if tsm["heading"] is not None:
        dpsi = sum(wrap(tsm["heading"][t + 1] - tsm["heading"][t]) for t in range(NOW, last))
    dpsi = math.degrees(dpsi)
    run = best = 0
    for t in range(tsm["first"], tsm["last"] + 1):
        run = run + 1 if tsm["speed"][t] < 1.0 else 0
        best = max(best, run)
    slow = best >= 10
    dy = to_frame(tsm["pos"][last])[1] - to_frame(tsm["pos"][NOW])[1]
    if moved < 2.0 or abs(dpsi) > 150.0:
        intent = "Other"
    elif dpsi >= 30.0:
        intent = "Left-turn-waiting" if slow else "Left-turn"
    elif dpsi <= -30.0:
        intent = "Right-turn-waiting" if slow else "Right-turn"
    elif abs(dpsi) < 15.0:
        intent = "Lane-change" if abs(dy) >= 2.5 else "Straight"
    else:
        intent = "Other"
    left = intent in ("Left-turn", "Left-turn-waiting")
    right = intent in ("Right-turn", "Right-turn-waiting")

    rows = []
    tf = [txy[NOW + k] for k in range(1, 31)]
    for tid, tr in tracks:
        xy = tr["xy"]
        if tid == target_id or xy[NOW] is None:
            continue
        fx, fy = to_frame(xy[NOW])
        if abs(fx) > 100.0 or abs(fy) > 100.0:
            continue
        jf = [xy[NOW + k] for k in range(1, 31)]
        if sum(p is not None for p in jf) < 10:
            continue
        best_d2, t1, t2 = math.inf, 0, 0
        for a in range(30):
            for b in range(30):
                if tf[a] is None or jf[b] is None:
                    continue
                d2 = (tf[a][0] - jf[b][0]) * (tf[a][0] - jf[b][0]) + \
                     (tf[a][1] - jf[b][1]) * (tf[a][1] - jf[b][1])
                if d2 < best_d2:
                    best_d2, t1, t2 = d2, a + 1, b + 1
        d_min = math.sqrt(best_d2)
        rg = dist(tf[19], jf[19]) if tf[19] is not None and jf[19] is not None else None
        oncoming = kept = False
        cd = dm = ti = None
        if d_min < 5.0:
            jsm = smooth(xy, stamps)
            h = None
            if tsm["heading"] is not None and jsm["heading"] is not None:
                h = math.degrees(angle_diff(tsm["heading"][NOW], jsm["heading"][NOW]))
                p = [label_position(txy, tsm, NOW), label_position(txy, tsm, 29),
                     label_position(xy, jsm, NOW), label_position(xy, jsm, 29)]
                closing = None not in p and dist(p[0], p[2]) > dist(p[1], p[3])
                oncoming = h > 135.0 and closing
            kept = not oncoming or left
            if kept:
                common = [k for k in range(30) if tf[k] is not None and jf[k] is not None]
                if common:
                    d = min(dist(tf[k], jf[k]) for k in common)
                    cd = 0 if d <= 5 else 1 if d <= 10 else 2 if d <= 15 else 3
                if len(common) >= 2:
                    change = dist(tf[common[-1]], jf[common[-1]]) - dist(tf[common[0]], jf[common[0]])
                    dm = 0 if change >= 2 else 1 if change <= -2 else 2
                aligned = h is None or h < 30.0
                same = aligned and abs(fy) < 1.75
                rn = aligned and -5.25 <= fy <= -1.75
                ln = aligned and 1.75 <= fy <= 5.25
                if (intent == "Straight" and not same) or (left and rn) or (right and ln) \
                        or d_min > 3.0:
                    ti = 4
                else:
                    if t1 != t2:
                        lead = t1 > t2
                    else:
                        pj, pt = jf[t2 - 1], tf[t1 - 1]
                        lead = (pj[0] - pt[0]) * c + (pj[1] - pt[1]) * s_ > 0
                    ti = (2 if lead else 3) if left else (0 if lead else 1)
        rows.append((tid, d_min, t1, t2, oncoming, kept, rg, cd, dm, ti))
    return target_id, intent, dpsi, moved, rows


def main():
    for path in sys.argv[1:]:
        stem = os.path.splitext(os.path.basename(path))[0]
        target_id, intent, dpsi, moved, rows = label(path)
        print(f"scene {stem} target {target_id} intent {intent} dpsi {dpsi:.9f} moved {moved:.9f}"
              f" candidates {len(rows)} kept {sum(r[5] for r in rows)}")
        for tid, d_min, t1, t2, onc, kept, rg, cd, dm, ti in rows:
            fmt = lambda v: "" if v is None else str(v)
            print(f'  {{"{tid.split("-")[-1]}", {d_min:.10f}, {t1}, {t2}, {int(onc)}, {int(kept)}, '
                  f'{"-1" if rg is None else f"{rg:.10f}"}, {fmt(cd) or -1}, {fmt(dm) or -1}, '
                  f'{fmt(ti) or -1}}},')


if __name__ == "__main__":
    main()
