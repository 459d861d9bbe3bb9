"""Speed of the 2D geometry hot path: Scene2D.observe / clearance vs shapely and numpy.

Run:  python benchmarks/bench_geometry.py [--reps N] [--batches B]

Builds scenes of 10 and 16 mixed obstacles (polygons of 4-20 edges, convex and not,
boxes, disks, ellipses), warms every path up, then times each query over many calls
with ``time.perf_counter`` and reports the median over several batches, in µs per
call, with the ratios against Scene2D.observe.  The shapely and numpy versions answer
the same question (nearest obstacle, d, Π, count, d(Ls(p, 0), O_k)); their results
are checked against Scene2D before timing.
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
from shapely.ops import nearest_points

from hybridnav.geometry import Box, Disk, Ellipse, Polygon, Scene2D, Shape2D

F = NDArray[np.float64]


def make_scene(n: int, seed: int) -> list[Shape2D]:
    """n mixed obstacles on a grid of cells (so that they do not overlap)."""
    rng = np.random.default_rng(seed)
    kinds = ["polygon", "disk", "ellipse", "nonconvex", "box", "polygon", "ellipse", "disk"]
    obs: list[Shape2D] = []
    side = math.ceil(math.sqrt(n))
    for i in range(n):
        c = np.array([(i % side) * 6.0 - 9.0, (i // side) * 6.0 - 9.0]) + rng.uniform(-0.5, 0.5, 2)
        s = rng.uniform(1.0, 2.2)
        kind = kinds[i % len(kinds)]
        if kind == "disk":
            obs.append(Disk(c, s))
        elif kind == "ellipse":
            obs.append(Ellipse(c, (s, s * rng.uniform(0.2, 0.7)), rng.uniform(0, math.pi)))
        elif kind == "box":
            obs.append(Box(c - s * 0.7, c + s * 0.7))
        else:
            m = int(rng.integers(4, 21))
            ang = np.cumsum(rng.uniform(0.5, 1.0, m))
            ang = ang / ang[-1] * 2 * math.pi
            rad = np.ones(m) if kind == "polygon" else rng.uniform(0.45, 1.0, m)
            obs.append(Polygon(c + s * np.column_stack([rad * np.cos(ang), rad * np.sin(ang)])))
    return obs


def free_points(scene: Scene2D, n: int, seed: int) -> list[tuple[float, float]]:
    rng = np.random.default_rng(seed)
    out: list[tuple[float, float]] = []
    while len(out) < n:
        p = (float(rng.uniform(-12, 14)), float(rng.uniform(-12, 14)))
        if scene.clearance(*p) > 0.05:
            out.append(p)
    return out


# ---------------------------------------------------------------- shapely version


def shapely_observer(obs: list[Shape2D]) -> Callable[[float, float], tuple]:
    geoms = np.array([o.to_shapely() for o in obs], dtype=object)  # ellipses as 256-gons

    def observe(px: float, py: float) -> tuple:
        p = shapely.Point(px, py)
        d = shapely.distance(geoms, p)
        k = int(np.argmin(d))
        q, _ = nearest_points(geoms[k], p)
        seg = shapely.LineString([(px, py), (0.0, 0.0)])
        return k, float(d[k]), q.x, q.y, 1, float(geoms[k].distance(seg))

    return observe


def shapely_clearance(obs: list[Shape2D]) -> Callable[[float, float], float]:
    geoms = np.array([o.to_shapely() for o in obs], dtype=object)

    def clearance(px: float, py: float) -> float:
        return float(shapely.distance(geoms, shapely.Point(px, py)).min())

    return clearance


# ---------------------------------------------------------------- numpy version


class NumpyObserver:
    """The same query with plain vectorised numpy (no compiled kernels)."""

    def __init__(self, obs: list[Shape2D]) -> None:
        self.kind = []  # per obstacle: ("poly", i) / ("disk", i) / ("ell", i)
        a, b, owner, convex = [], [], [], []
        disks, ells = [], []
        for i, o in enumerate(obs):
            if isinstance(o, Disk):
                self.kind.append(("disk", len(disks)))
                disks.append((*o.center, o.radius, i))
            elif isinstance(o, Ellipse):
                self.kind.append(("ell", len(ells)))
                ax, bx = o.semi_axes
                ang = o.angle if ax >= bx else o.angle + math.pi / 2
                ells.append((*o.center, max(ax, bx), min(ax, bx), math.cos(ang), math.sin(ang), i))
            else:
                v = o.vertex_array
                self.kind.append(("poly", i))
                a.append(v)
                b.append(np.roll(v, -1, axis=0))
                owner.append(np.full(len(v), i))
                convex.append(o.is_convex)
        self.n = len(obs)
        self.a = np.vstack(a)
        self.b = np.vstack(b)
        self.e = self.b - self.a
        self.l2 = np.sum(self.e**2, axis=1)
        self.owner = np.concatenate(owner)
        self.poly_ids = np.unique(self.owner)
        self.starts = np.searchsorted(self.owner, self.poly_ids)
        self.convex = dict(zip(self.poly_ids.tolist(), convex, strict=True))
        self.disks = np.array(disks, dtype=float).reshape(-1, 4)
        self.ells = np.array(ells, dtype=float).reshape(-1, 7)

    def _ellipse_feet(self, px: float, py: float) -> tuple[F, F, F]:
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            return self._ellipse_feet_raw(px, py)

    def _ellipse_feet_raw(self, px: float, py: float) -> tuple[F, F, F]:
        cx, cy, ea, eb, c, s = (self.ells[:, j] for j in range(6))
        dx, dy = px - cx, py - cy
        u, w = c * dx + s * dy, -s * dx + c * dy
        y0, y1 = np.abs(u), np.abs(w)
        z0, z1 = y0 / ea, y1 / eb
        inside = z0**2 + z1**2 <= 1.0
        r0 = (ea / eb) ** 2
        r0m1 = r0 - 1.0
        n0 = r0 * z0
        t = np.maximum(np.maximum(z1, 1.0), n0 - r0m1)
        for _ in range(12):  # Newton on G^(-1/2) - 1 from the left, as in the kernel
            uu = t + r0m1
            q0, q1 = n0 / uu, z1 / t
            g = q0 * q0 + q1 * q1
            step = g * (np.sqrt(g) - 1.0) / (q0 * q0 / uu + q1 * q1 / t)
            t = t + step
            if np.all((np.abs(step) <= 1e-14 * t) | inside):
                break
        x0 = r0 * y0 / (t + r0m1) * np.sign(u)
        x1 = y1 / t * np.sign(w)
        fx = cx + c * x0 - s * x1
        fy = cy + s * x0 + c * x1
        d = np.where(inside, 0.0, np.hypot(px - fx, py - fy))
        return d, fx, fy

    def distances(self, px: float, py: float) -> F:
        out = np.empty(self.n)
        # polygons: point-segment distances over all edges, crossing number
        t = np.clip(
            ((px - self.a[:, 0]) * self.e[:, 0] + (py - self.a[:, 1]) * self.e[:, 1]) / self.l2,
            0.0,
            1.0,
        )
        fx = self.a[:, 0] + t * self.e[:, 0]
        fy = self.a[:, 1] + t * self.e[:, 1]
        d2 = (px - fx) ** 2 + (py - fy) ** 2
        ay, by = self.a[:, 1], self.b[:, 1]
        cross = (ay > py) != (by > py)
        with np.errstate(divide="ignore", invalid="ignore"):
            xint = self.a[:, 0] + (py - ay) * self.e[:, 0] / self.e[:, 1]
        hit = cross & (px < xint)
        dmin = np.sqrt(np.minimum.reduceat(d2, self.starts))
        odd = np.add.reduceat(hit.astype(np.int64), self.starts) % 2 == 1
        out[self.poly_ids] = np.where(odd, 0.0, dmin)
        if len(self.disks):
            dd = np.hypot(px - self.disks[:, 0], py - self.disks[:, 1]) - self.disks[:, 2]
            out[self.disks[:, 3].astype(int)] = np.maximum(dd, 0.0)
        if len(self.ells):
            de, _, _ = self._ellipse_feet(px, py)
            out[self.ells[:, 6].astype(int)] = de
        return out

    def clearance(self, px: float, py: float) -> float:
        return float(self.distances(px, py).min())

    def observe(self, px: float, py: float) -> tuple:
        d = self.distances(px, py)
        k = int(np.argmin(d))
        kind, j = self.kind[k]
        if kind == "disk":
            cx, cy, r, _ = self.disks[j]
            v = np.array([px - cx, py - cy])
            q = np.array([cx, cy]) + r * v / np.linalg.norm(v)
            e = np.array([-px, -py])
            tt = np.clip((np.array([cx, cy]) - [px, py]) @ e / (e @ e), 0, 1)
            sd = max(0.0, float(np.hypot(*(np.array([px, py]) + tt * e - [cx, cy]))) - r)
            return k, float(d[k]), float(q[0]), float(q[1]), 1, sd
        if kind == "ell":
            _, fx, fy = self._ellipse_feet(px, py)
            sd = self._ell_segment_distance(j, px, py, float(d[k]))
            return k, float(d[k]), float(fx[j]), float(fy[j]), 1, sd
        sel = self.owner == k
        a, e, l2 = self.a[sel], self.e[sel], self.l2[sel]
        t = np.clip(((px - a[:, 0]) * e[:, 0] + (py - a[:, 1]) * e[:, 1]) / l2, 0.0, 1.0)
        fx, fy = a[:, 0] + t * e[:, 0], a[:, 1] + t * e[:, 1]
        dist = np.hypot(px - fx, py - fy)
        i = int(np.argmin(dist))
        count = 1
        if not self.convex[k]:
            lim = dist[i] + 1e-9 * max(1.0, math.hypot(px, py))
            vd = np.hypot(px - a[:, 0], py - a[:, 1])
            count = max(1, int(np.sum(dist <= lim)) - int(np.sum(vd <= lim)))
        # segment Ls(p, 0) to the polygon: min of endpoint/vertex distances (no crossing)
        sd = self._poly_segment_distance(a, e, px, py)
        return k, float(d[k]), float(fx[i]), float(fy[i]), count, sd

    def _ell_segment_distance(self, j: int, px: float, py: float, dp: float) -> float:
        """d(Ls(p, 0), E_j): the kernel's closed form, in plain Python/numpy."""
        cx, cy, ea, eb, c, s, _ = self.ells[j]
        ua, wa = c * (px - cx) + s * (py - cy), -s * (px - cx) + c * (py - cy)
        ub, wb = c * -cx + s * -cy, -s * -cx + c * -cy
        pa, qa = ua / ea, wa / eb
        pd, qd = ub / ea - pa, wb / eb - qa
        aa = pa * pa + qa * qa - 1.0
        if aa <= 0.0 or (ub / ea) ** 2 + (wb / eb) ** 2 <= 1.0:
            return 0.0
        dd = pd * pd + qd * qd
        ad = pa * pd + qa * qd
        disc = ad * ad - dd * aa
        if disc >= 0.0:
            t1, t2 = (-ad - math.sqrt(disc)) / dd, (-ad + math.sqrt(disc)) / dd
            if t2 >= 0.0 and t1 <= 1.0:
                return 0.0
        else:
            tx, ty = ub - ua, wb - wa
            ln2 = tx * tx + ty * ty
            nx, ny = -ty / math.sqrt(ln2), tx / math.sqrt(ln2)
            off = nx * ua + ny * wa
            if off < 0.0:
                nx, ny, off = -nx, -ny, -off
            h = math.hypot(ea * nx, eb * ny)
            t = ((ea * ea * nx / h - ua) * tx + (eb * eb * ny / h - wa) * ty) / ln2
            if 0.0 <= t <= 1.0:
                return max(0.0, off - h)
        d0, _, _ = self._ellipse_feet(0.0, 0.0)
        return min(dp, float(d0[j]))

    @staticmethod
    def _poly_segment_distance(a: F, e: F, px: float, py: float) -> float:
        b = a + e
        s = np.array([-px, -py])
        o1 = (s[0]) * (a[:, 1] - py) - (s[1]) * (a[:, 0] - px)
        o2 = (s[0]) * (b[:, 1] - py) - (s[1]) * (b[:, 0] - px)
        o3 = e[:, 0] * (py - a[:, 1]) - e[:, 1] * (px - a[:, 0])
        o4 = e[:, 0] * (0.0 - a[:, 1]) - e[:, 1] * (0.0 - a[:, 0])
        if np.any((o1 * o2 < 0) & (o3 * o4 < 0)):
            return 0.0
        ls = s @ s
        tv = np.clip(((a[:, 0] - px) * s[0] + (a[:, 1] - py) * s[1]) / ls, 0, 1)
        dv = np.hypot(a[:, 0] - (px + tv * s[0]), a[:, 1] - (py + tv * s[1]))
        best = float(dv.min())
        for qx, qy in ((px, py), (0.0, 0.0)):
            t = np.clip(
                ((qx - a[:, 0]) * e[:, 0] + (qy - a[:, 1]) * e[:, 1]) / np.sum(e**2, axis=1), 0, 1
            )
            best = min(
                best, float(np.hypot(qx - a[:, 0] - t * e[:, 0], qy - a[:, 1] - t * e[:, 1]).min())
            )
        return best


# ---------------------------------------------------------------- timing


def time_per_call(
    fn: Callable[[float, float], object],
    points: list[tuple[float, float]],
    reps: int,
    batches: int,
) -> float:
    """Median over batches of the mean time per call, in µs."""
    n = len(points)
    calls = max(n, reps)
    meds = []
    for _ in range(batches):
        t0 = time.perf_counter()
        for i in range(calls):
            p = points[i % n]
            fn(p[0], p[1])
        meds.append((time.perf_counter() - t0) / calls * 1e6)
    return statistics.median(meds)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--reps", type=int, default=100_000, help="calls per batch (compiled)")
    ap.add_argument("--batches", type=int, default=7)
    args = ap.parse_args()

    for n_obs in (10, 16):
        obs = make_scene(n_obs, seed=n_obs)
        t0 = time.perf_counter()
        scene = Scene2D(obs)
        build = (time.perf_counter() - t0) * 1e6
        pts = free_points(scene, 500, seed=1)
        shp = shapely_observer(obs)
        shp_c = shapely_clearance(obs)
        npo = NumpyObserver(obs)
        # check the references answer the same question before timing them
        for p in pts[:100]:
            ref = scene.observe(*p)
            assert shp(*p)[0] == ref[0] and abs(shp(*p)[1] - ref[1]) < 1e-2
            got = npo.observe(*p)
            assert got[0] == ref[0] and got[4] == ref[4], (got, ref)
            assert np.allclose(got[1:4] + got[5:], ref[1:4] + ref[5:], atol=1e-9), (got, ref)
        for fn in (scene.observe, scene.clearance):  # warm up
            for p in pts:
                fn(*p)
        slow = max(args.reps // 50, len(pts))
        t_obs = time_per_call(scene.observe, pts, args.reps, args.batches)
        t_clr = time_per_call(scene.clearance, pts, args.reps, args.batches)
        t_shp = time_per_call(shp, pts, slow, args.batches)
        t_shc = time_per_call(shp_c, pts, slow, args.batches)
        t_np = time_per_call(npo.observe, pts, slow, args.batches)
        t_npc = time_per_call(npo.clearance, pts, slow, args.batches)
        kinds = {}
        for o in obs:
            kinds[type(o).__name__] = kinds.get(type(o).__name__, 0) + 1
        n_edges = sum(len(o.vertex_array) for o in obs if isinstance(o, Polygon | Box))
        print(
            f"\nscene of {n_obs} obstacles {kinds}, {n_edges} polygon edges "
            f"(Scene2D built in {build:.0f} µs)"
        )
        print(f"  {'query':<34}{'µs/call':>10}{'× observe':>12}")
        rows = [
            ("Scene2D.observe", t_obs),
            ("Scene2D.clearance", t_clr),
            ("shapely observe (256-gon ellipses)", t_shp),
            ("shapely clearance", t_shc),
            ("numpy observe", t_np),
            ("numpy clearance", t_npc),
        ]
        for name, t in rows:
            print(f"  {name:<34}{t:>10.2f}{t / t_obs:>12.1f}")


if __name__ == "__main__":
    main()
