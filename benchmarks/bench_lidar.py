"""Speed of one 360-beam LiDAR scan: Scene2D.ray_cast and Lidar2D.scan vs a numpy cast.

Run:  python benchmarks/bench_lidar.py [--reps N] [--batches B]

Two scenes: 20 random non-overlapping polygons of 16-24 edges (convex and not), and a
mixed scene of 20 shapes (disks, ellipses at random angles, boxes, polygons).  For robot
positions in the free space, the scan rg(x, θ) (3.33) of a 360-beam sensor is computed
by ``Scene2D.ray_cast`` (the compiled angular raster), by ``Lidar2D.scan`` (noiseless,
and with noise and dropout, which adds the LaserScan and the random draws), and by a
brute-force numpy cast (every beam against every edge and conic, vectorised), whose
results are checked against ``ray_cast`` before timing.  Every path is warmed up first;
the figures are the median (and the minimum) over B batches of N calls, in µs per scan,
with the ratio of the medians against ``Scene2D.ray_cast``.  Target: ≤ 15 µs for the
20-polygon scene.
"""

from __future__ import annotations

import argparse
import math
import statistics
import time
from collections.abc import Callable

import numpy as np
import shapely
from numpy.typing import NDArray

from hybridnav.geometry import Box, Disk, Ellipse, Polygon, Scene2D, Shape2D
from hybridnav.sensors import Lidar2D

F = NDArray[np.float64]
N_BEAMS = 360
INC = 2 * math.pi / N_BEAMS


def _star(rng: np.random.Generator, c: F, s: float, m: int, convex: bool) -> Polygon:
    ang = np.cumsum(rng.uniform(0.5, 1.0, m))
    ang = ang / ang[-1] * 2 * math.pi
    rad = np.ones(m) if convex else rng.uniform(0.5, 1.0, m)
    return Polygon(c + s * np.column_stack([rad * np.cos(ang), rad * np.sin(ang)]))


def make_scene(kind: str, n: int, seed: int, half: float = 13.0) -> list[Shape2D]:
    """n random shapes in [−half, half]², pairwise more than 0.5 apart."""
    rng = np.random.default_rng(seed)
    obs: list[Shape2D] = []
    geoms: list[shapely.Geometry] = []
    kinds = ["polygon", "nonconvex", "disk", "ellipse", "box"]
    while len(obs) < n:
        c = rng.uniform(-half, half, 2)
        s = rng.uniform(1.0, 2.0)
        k = kinds[len(obs) % 2] if kind == "polygons" else kinds[len(obs) % len(kinds)]
        o: Shape2D
        if k == "disk":
            o = Disk(c, s)
        elif k == "ellipse":
            o = Ellipse(c, (s, s * rng.uniform(0.3, 0.8)), rng.uniform(0, math.pi))
        elif k == "box":
            o = Box(c - s * 0.7, c + s * np.array([0.7, 0.4]))
        else:
            o = _star(rng, c, s, int(rng.integers(16, 25)), k == "polygon")
        g = o.to_shapely()
        if all(g.distance(h) > 0.5 for h in geoms):
            obs.append(o)
            geoms.append(g)
    return obs


def free_points(scene: Scene2D, n: int, seed: int, half: float = 13.0) -> list[tuple[float, float]]:
    rng = np.random.default_rng(seed)
    out: list[tuple[float, float]] = []
    while len(out) < n:
        p = (float(rng.uniform(-half, half)), float(rng.uniform(-half, half)))
        if scene.clearance(*p) > 0.2:
            out.append(p)
    return out


class NumpyCaster:
    """Brute-force reference: each beam against every polygon edge and every conic."""

    def __init__(self, obs: list[Shape2D]) -> None:
        a, b = [], []
        conics = []
        for o in obs:
            if isinstance(o, Polygon | Box):
                v = o.vertex_array
                a.append(v)
                b.append(np.roll(v, -1, axis=0))
            elif isinstance(o, Disk):
                conics.append((*o.center, o.radius, o.radius, 0.0))
            else:
                conics.append((*o.center, *o.semi_axes, o.angle))
        self.a = np.concatenate(a) if a else np.zeros((0, 2))
        self.e = (np.concatenate(b) if b else np.zeros((0, 2))) - self.a
        self.conics = np.array(conics).reshape(-1, 5)

    def __call__(self, px: float, py: float, angle_min: float, rmax: float) -> F:
        th = angle_min + INC * np.arange(N_BEAMS)
        dx, dy = np.cos(th)[:, None], np.sin(th)[:, None]
        ax = (self.a[:, 0] - px)[None, :]
        ay = (self.a[:, 1] - py)[None, :]
        ex, ey = self.e[:, 0][None, :], self.e[:, 1][None, :]
        with np.errstate(divide="ignore", invalid="ignore"):
            den = dx * ey - dy * ex
            t = (ax * ey - ay * ex) / den
            s = (ax * dy - ay * dx) / den
            t = np.where((t >= 0) & (s >= 0) & (s <= 1), t, np.inf)
        best = t.min(axis=1) if t.shape[1] else np.full(N_BEAMS, np.inf)
        if len(self.conics):
            cx, cy, ea, eb, ang = (self.conics[:, i][None, :] for i in range(5))
            c, sn = np.cos(ang), np.sin(ang)
            qx = (c * (px - cx) + sn * (py - cy)) / ea
            qy = (-sn * (px - cx) + c * (py - cy)) / eb
            mx = (c * dx + sn * dy) / ea
            my = (-sn * dx + c * dy) / eb
            aa = mx * mx + my * my
            bb = qx * mx + qy * my
            cc = qx * qx + qy * qy - 1.0
            disc = bb * bb - aa * cc
            with np.errstate(invalid="ignore"):
                tc = (-bb - np.sqrt(disc)) / aa
            tc = np.where((disc >= 0) & (tc >= 0), tc, np.inf)
            best = np.minimum(best, tc.min(axis=1))
        return np.where(best > rmax, np.inf, best)


def timeit(fn: Callable[[int], object], reps: int, batches: int, n_pts: int) -> tuple[float, float]:
    """(median, min) over batches of the µs per call; fn(i) runs the i-th query.  The
    minimum is the figure least disturbed by other processes on a shared machine."""
    for i in range(min(reps, 200)):
        fn(i % n_pts)
    per = []
    for _ in range(batches):
        t0 = time.perf_counter()
        for i in range(reps):
            fn(i % n_pts)
        per.append((time.perf_counter() - t0) / reps * 1e6)
    return statistics.median(per), min(per)


def run(name: str, obs: list[Shape2D], reps: int, batches: int, rmax: float) -> None:
    scene = Scene2D(obs)
    pts = free_points(scene, 200, seed=1)
    heads = np.random.default_rng(2).uniform(-math.pi, math.pi, len(pts)).tolist()
    ref = NumpyCaster(obs)
    out = np.empty(N_BEAMS)
    for (px, py), h in zip(pts, heads, strict=True):
        got = scene.ray_cast(px, py, h - math.pi, INC, N_BEAMS, rmax, out)
        exp = ref(px, py, h - math.pi, rmax)
        with np.errstate(invalid="ignore"):  # inf − inf
            same = (got == exp) | (np.abs(got - exp) <= 1e-9 * max(1.0, rmax))
        assert np.sum(~same) <= 1, (name, px, py, np.flatnonzero(~same))  # grazing only
    lid = Lidar2D(range=rmax, resolution_deg=1.0)
    noisy = Lidar2D(range=rmax, resolution_deg=1.0, noise_std=0.01, dropout=0.01)
    rng = np.random.default_rng(3)
    n = len(pts)
    amin = [h - math.pi for h in heads]
    rows = {
        "Scene2D.ray_cast (out=)": timeit(
            lambda i: scene.ray_cast(pts[i][0], pts[i][1], amin[i], INC, N_BEAMS, rmax, out),
            reps,
            batches,
            n,
        ),
        "Scene2D.ray_cast (new array)": timeit(
            lambda i: scene.ray_cast(pts[i][0], pts[i][1], amin[i], INC, N_BEAMS, rmax),
            reps,
            batches,
            n,
        ),
        "Lidar2D.scan (noiseless)": timeit(
            lambda i: lid.scan(scene, pts[i], heads[i]), reps, batches, n
        ),
        "Lidar2D.scan (noise + dropout)": timeit(
            lambda i: noisy.scan(scene, pts[i], heads[i], rng), reps, batches, n
        ),
        "numpy brute force": timeit(
            lambda i: ref(pts[i][0], pts[i][1], amin[i], rmax),
            max(1, reps // 50),
            batches,
            n,
        ),
    }
    base = rows["Scene2D.ray_cast (out=)"][0]
    edges = sum(len(o.vertex_array) for o in obs if isinstance(o, Polygon | Box))
    print(f"\n{name}: {len(obs)} shapes, {edges} polygon edges, {N_BEAMS} beams, Rs = {rmax:g}")
    print(f"  {'':34s} {'median':>9s} {'(min)':>9s}  µs/scan   ratio")
    for label, (med, low) in rows.items():
        print(f"  {label:34s} {med:9.2f} {low:9.2f}            x{med / base:7.1f}")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--reps", type=int, default=1000, help="calls per batch")
    ap.add_argument("--batches", type=int, default=11, help="batches (median and min shown)")
    args = ap.parse_args()
    polys = make_scene("polygons", 20, seed=0)
    mixed = make_scene("mixed", 20, seed=0)
    for rmax in (30.0, 8.0):
        run("20 polygons", polys, args.reps, args.batches, rmax)
    run("mixed (disks, ellipses, boxes, polygons)", mixed, args.reps, args.batches, 30.0)


if __name__ == "__main__":
    main()
