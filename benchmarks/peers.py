#!/usr/bin/python3
"""The R = 0 and R = 2 jobs of docs/performance.md done the way a user without btfx would: NumPy for Eq. 1-5,
SciPy's cKDTree (R = 0) or faiss' IndexFlatL2 (R = 2) for Eq. 6, the eigen-texture rows gathered into an FMF.

Whole processes, timed A B A B against `btfx extrapolate` on the same inputs (a sample .btf written by
btfx and four PFM scans), each writing its output file:

    benchmarks/peers.py --btfx build/examples/btfx --sim DIR [--runs 3] [--jobs r0,r2] [--work DIR]

DIR holds sample.btf and scan_{000,090,180,270}.pfm (`btfx simulate --material leather --size 512
--sample-size 128 --k 100 --out DIR`). Needs Debian's python3-numpy, python3-scipy and python3-faiss, and
libopenblas0-pthread: with the reference BLAS that --no-install-recommends leaves, faiss runs ~26x slower.
The peer is this same file run with --peer r0|r2 (so its import and start-up count, as they would).
"""
import argparse
import json
import os
import statistics
import struct
import subprocess
import sys
import time

SCAN_NAMES = ["scan_000.pfm", "scan_090.pfm", "scan_180.pfm", "scan_270.pfm"]


def read_pfm(path, np):
    with open(path, "rb") as f:
        kind = f.readline().strip()
        w, h = map(int, f.readline().split())
        scale = float(f.readline())
        data = np.frombuffer(f.read(), dtype="<f4" if scale < 0 else ">f4")
    c = 3 if kind == b"PF" else 1
    img = data.reshape(h, w, c)[::-1]  # PFM rows run bottom-up
    return np.ascontiguousarray(img, dtype=np.float32)


def read_fmf(path, np):
    """A btfx-written !FMF12FCER (docs/formats.md): sampling, size, offsets of the fields an output patches."""
    b = open(path, "rb").read()
    if not b.startswith(b"!FMF12FCER"):
        sys.exit(f"{path}: expected a !FMF12FCER file")
    at = 10
    u32 = lambda: struct.unpack_from("<I", b, at)[0]
    _meta, version = struct.unpack_from("<II", b, at)
    at += 8 + 3 * 80 + 4 + 12
    if version >= 2:
        at += 4
    if version >= 3:
        at += 4 + u32()
    if version >= 4:
        n = u32()
        at += 4
        for _ in range(n):
            at += 4 + u32()
    nv = u32()
    at += 4
    views, lights = [], []
    for _ in range(nv):
        tv, pv, nl = struct.unpack_from("<ffI", b, at)
        at += 12
        views.append((tv, pv))
        lights = [struct.unpack_from("<ff", b, at + 8 * i) for i in range(nl)]
        at += 8 * nl
    size_at = at
    w, h = struct.unpack_from("<II", b, at)
    at += 8
    at += 4 + 36 * u32()  # rotations
    hv = b[at]
    at += 1
    if hv >= 1:
        at += 4
    if hv >= 2:
        hw, hh = struct.unpack_from("<II", b, at)
        at += 8 + 2 * hw * hh
    k1, ss, k2, rows, cols = struct.unpack_from("<IBIII", b, at)
    cols_at = at + 13
    at += 17
    k = min(k1, k2)
    dt = {2: "<f2", 4: "<f4", 8: "<f8"}[ss]
    u = np.frombuffer(b, dtype=dt, count=rows * k, offset=at + ss * k).reshape(rows, k)
    vs_at = at + ss * (k + rows * k)
    vs = np.frombuffer(b, dtype=dt, count=cols * k, offset=vs_at).reshape(cols, k)
    return dict(bytes=b, views=views, lights=lights, w=w, h=h, u=u, vs=vs, nc=rows // (nv * len(lights)),
                size_at=size_at, cols_at=cols_at, vs_at=vs_at, height_map=hv >= 2)


def topview(s, theta_deg=22.0):
    """btfx's find_topview: the topmost view, the light ring nearest theta with phi = 0, 90, 180, 270 deg."""
    import math
    view = min(range(len(s["views"])), key=lambda v: s["views"][v][0])
    best, sel = 1e300, None
    for ring in s["lights"]:
        found = []
        for o in range(4):
            want = math.radians(90 * o)
            hit = [l for l, d in enumerate(s["lights"]) if abs(d[0] - ring[0]) <= 1e-3 and
                   abs(math.remainder(d[1] - want, 2 * math.pi)) < 1e-3]
            found.append(hit[0] if hit else None)
        dist = abs(ring[0] - math.radians(theta_deg))
        if None not in found and dist < best - 1e-12:
            best, sel = dist, found
    return view, sel


def peer(kind, sample_path, scans_dir, out_path):
    import numpy as np
    s = read_fmf(sample_path, np)
    scans = [read_pfm(os.path.join(scans_dir, n), np) for n in SCAN_NAMES]
    view, lights = topview(s)
    nc, nl = s["nc"], len(s["lights"])
    vs = s["vs"].astype(np.float64)
    tops = []
    for l in lights:  # I^B: U rows (c + nC (l + nL v)) times VS
        rows = [c + nc * (l + nl * view) for c in range(nc)]
        tops.append((vs @ s["u"][rows].astype(np.float64).T).reshape(s["h"], s["w"], nc))
    mb = np.mean([t.reshape(-1, nc).mean(0) for t in tops], 0)
    ms = np.mean([t.reshape(-1, nc).astype(np.float64).mean(0) for t in scans], 0)
    f = np.where(ms > 0, mb / np.where(ms > 0, ms, 1), 1.0)  # Eq. 2
    aligned = [(t * f).astype(np.float32) for t in scans]  # Eq. 1

    def vectors(images, radius):  # Eq. 5 colour over a (2R + 1)^2 neighbourhood, clamped at the border
        stack = np.concatenate(images, axis=2)
        if radius == 0:
            return stack.reshape(-1, stack.shape[2])
        h, w, d = stack.shape
        pad = np.pad(stack, ((radius, radius), (radius, radius), (0, 0)), mode="edge")
        parts = [pad[dy:dy + h, dx:dx + w] for dy in range(2 * radius + 1) for dx in range(2 * radius + 1)]
        return np.concatenate(parts, axis=2).reshape(-1, d * len(parts))

    radius = 0 if kind == "r0" else 2
    cb = np.ascontiguousarray(vectors([t.astype(np.float32) for t in tops], radius), dtype=np.float32)
    cs = np.ascontiguousarray(vectors(aligned, radius), dtype=np.float32)
    if kind == "r0":
        from scipy.spatial import cKDTree
        _, idx = cKDTree(cb).query(cs, k=1, workers=-1)
    else:
        import faiss
        index = faiss.IndexFlatL2(cb.shape[1])
        index.add(cb)
        _, idx = index.search(cs, 1)
        idx = idx[:, 0]
    h, w = scans[0].shape[:2]
    frame = bytearray(s["bytes"][:s["vs_at"]])
    struct.pack_into("<II", frame, s["size_at"], w, h)
    struct.pack_into("<I", frame, s["cols_at"], w * h)
    with open(out_path + ".tmp", "wb") as o:
        o.write(frame)
        s["vs"][idx].tofile(o)
    os.replace(out_path + ".tmp", out_path)
    np.save(out_path + ".idx.npy", idx.astype(np.int64))


def timed(cmd, work):
    """Wall seconds and peak RSS (MB) of one process."""
    rss = os.path.join(work, "rss.txt")
    t0 = time.perf_counter()
    r = subprocess.run(["/usr/bin/time", "-f", "%M", "-o", rss, *cmd], stdout=subprocess.DEVNULL,
                       stderr=subprocess.PIPE, text=True)
    dt = time.perf_counter() - t0
    if r.returncode != 0:
        sys.exit(f"{' '.join(cmd)} failed:\n{r.stderr}")
    return dt, int(open(rss).read().split()[-1]) / 1024


def plain_write_seconds(path, work, runs):
    """A plain sequential write of the same bytes (no fsync, like btfx): the write stage's yardstick."""
    data = open(path, "rb").read()
    out, times = os.path.join(work, "plain.bin"), []
    for _ in range(runs):
        if os.path.exists(out):
            os.remove(out)
        t0 = time.perf_counter()
        with open(out, "wb") as f:
            f.write(data)
        times.append(time.perf_counter() - t0)
    os.remove(out)
    return statistics.median(times)


def main():
    a = argparse.ArgumentParser()
    a.add_argument("--btfx")
    a.add_argument("--sim")
    a.add_argument("--runs", type=int, default=3)
    a.add_argument("--jobs", default="r0,r2")
    a.add_argument("--work", default="peers-work")
    a.add_argument("--peer", choices=["r0", "r2"])
    a.add_argument("--sample")
    a.add_argument("--out")
    args = a.parse_args()
    if args.peer:
        return peer(args.peer, args.sample, args.sim, args.out)
    os.makedirs(args.work, exist_ok=True)
    sample = os.path.join(args.sim, "sample.btf")
    scans = [os.path.join(args.sim, n) for n in SCAN_NAMES]
    rows = []
    for job in args.jobs.split(","):
        extra = [] if job == "r0" else ["--radius", "2", "--search", "pca-exact"]
        ours = os.path.join(args.work, f"btfx_{job}.btf")
        theirs = os.path.join(args.work, f"peer_{job}.btf")
        report = os.path.join(args.work, f"btfx_{job}.json")
        a_cmd = [args.btfx, "extrapolate", "--sample", sample, "--scans", *scans, "--out", ours, "--quiet",
                 "--report", report, *extra]
        b_cmd = [sys.executable, __file__, "--peer", job, "--sample", sample, "--sim", args.sim, "--out", theirs]
        ta, tb, writes = [], [], []
        for _ in range(args.runs):  # A B A B: the machine's drift hits both alike
            ta.append(timed(a_cmd, args.work))
            writes.append(json.load(open(report))["seconds"]["write"])
            tb.append(timed(b_cmd, args.work))
        same = open(ours, "rb").read() == open(theirs, "rb").read()
        peer_name = "SciPy cKDTree" if job == "r0" else "faiss IndexFlatL2"
        ma, mb = statistics.median(t for t, _ in ta), statistics.median(t for t, _ in tb)
        row = dict(job=job, btfx_s=ma, btfx_rss_mb=max(m for _, m in ta), btfx_write_s=statistics.median(writes),
                   plain_write_s=plain_write_seconds(ours, args.work, args.runs), peer=peer_name, peer_s=mb,
                   peer_rss_mb=max(m for _, m in tb), ratio=mb / ma, same_bytes=same, btfx_runs=ta, peer_runs=tb)
        rows.append(row)
        print(f"{job}: btfx {ma:.3f} s ({row['btfx_rss_mb']:.0f} MB; write {row['btfx_write_s']:.3f} s, plain write of the"
              f" same bytes {row['plain_write_s']:.3f} s), {peer_name} {mb:.3f} s ({row['peer_rss_mb']:.0f} MB), median of"
              f" {args.runs} -> btfx {mb / ma:.2f}x faster; outputs {'identical' if same else 'differ'}", flush=True)
    json.dump(rows, open(os.path.join(args.work, "peers.json"), "w"), indent=1)


if __name__ == "__main__":
    main()
