"""Speed of the 3D geometry hot path: Scene3D.observe / clearance and Lidar3D.scan.

Run:  python benchmarks/bench_geometry3d.py [--reps N] [--batches B] [--seed S]

Scenes: 10 convex polytopes of ~10–20 faces on a grid of cells, and a mixed scene of 10
obstacles (polytopes, boxes, spheres, ellipsoids) inside a box workspace.  Every path is
warmed up (compilation is out of the measured path), then each query is timed over
many calls with ``time.perf_counter``; the script prints the median and the minimum
over batches, in µs per call (ms per scan).  The numpy references answer the same
questions exactly (nearest obstacle, d, Π, d(Ls(p, 0), O_k); ranges of a 64 × 360
scan) with vectorised numpy over all triangles, edges and faces; their results are
checked against Scene3D before timing.  The "per-shape" reference loops over the
shapes' own Python methods.
"""

from __future__ import annotations

import argparse
import math
import statistics
import time
from collections.abc import Callable, Sequence
from typing import Any

import numpy as np
from numpy.typing import NDArray

from hybridnav.geometry import Box3D, Ellipsoid, Polytope, Scene3D, Shape3D, Sphere, Workspace3D
from hybridnav.sensors.lidar3d import Lidar3D

F = NDArray[np.float64]


# ---------------------------------------------------------------- scenes


def _cell(i: int, rng: np.random.Generator) -> F:
    return np.array([(i % 4) * 5.0 - 7.5, (i // 4) * 5.0 - 5.0, rng.uniform(-2, 2)])


def _polytope(c: F, s: float, rng: np.random.Generator, faces: tuple[int, int]) -> Polytope:
    """A random convex polytope with a face count in ``faces`` (points on a sphere)."""
    while True:
        m = int(rng.integers(7, 13))
        p = rng.normal(size=(m, 3))
        p /= np.linalg.norm(p, axis=1, keepdims=True)
        poly = Polytope(c + s * p * rng.uniform(0.85, 1.0, (m, 1)))
        if faces[0] <= poly.n_faces <= faces[1]:
            return poly


def polytope_scene(seed: int) -> Scene3D:
    rng = np.random.default_rng(seed)
    return Scene3D([_polytope(_cell(i, rng), 1.6, rng, (10, 20)) for i in range(10)])


def mixed_scene(seed: int) -> Scene3D:
    rng = np.random.default_rng(seed)
    obs: list[Shape3D] = []
    for i in range(10):
        c = _cell(i, rng)
        k = i % 4
        if k == 0:
            obs.append(_polytope(c, 1.6, rng, (10, 20)))
        elif k == 1:
            obs.append(Box3D(c - rng.uniform(0.5, 1.5, 3), c + rng.uniform(0.5, 1.5, 3)))
        elif k == 2:
            obs.append(Sphere(c, float(rng.uniform(0.8, 1.8))))
        else:
            q, _ = np.linalg.qr(rng.normal(size=(3, 3)))
            q *= np.sign(np.linalg.det(q))
            obs.append(Ellipsoid(c, rng.uniform(0.4, 1.8, 3), q))
    return Scene3D(obs, Workspace3D(Box3D((-14, -12, -6), (14, 12, 6))))


def free_points(scene: Scene3D, n: int, seed: int) -> list[tuple[float, float, float]]:
    rng = np.random.default_rng(seed)
    out: list[tuple[float, float, float]] = []
    while len(out) < n:
        p = (float(rng.uniform(-11, 11)), float(rng.uniform(-9, 9)), float(rng.uniform(-4, 4)))
        if scene.clearance(*p) > 0.05:
            out.append(p)
    return out


# ---------------------------------------------------------------- numpy references


def _point_triangles_d2(p: F, a: F, b: F, c: F) -> F:
    """Squared distances from p to many triangles (rows of a, b, c): the projection onto
    each plane when it falls inside, else the nearest of the three edges."""
    ab, ac = b - a, c - a
    n = np.cross(ab, ac)
    nn = np.einsum("ij,ij->i", n, n)
    w = p - a
    t = np.einsum("ij,ij->i", w, n) / nn
    q = p - t[:, None] * n  # projection onto the plane
    # barycentric coordinates of q
    v1 = np.einsum("ij,ij->i", np.cross(ab, q - a), n) / nn
    v2 = np.einsum("ij,ij->i", np.cross(q - a, ac), n) / nn
    inside = (v1 >= 0) & (v2 >= 0) & (v1 + v2 <= 1)
    d2 = np.where(inside, t * t * nn, np.inf)
    for u, v in ((a, b), (b, c), (c, a)):
        e = v - u
        s = np.clip(np.einsum("ij,ij->i", p - u, e) / np.einsum("ij,ij->i", e, e), 0, 1)
        r = p - (u + s[:, None] * e)
        d2 = np.minimum(d2, np.einsum("ij,ij->i", r, r))
    return np.asarray(d2, dtype=np.float64)


def _segment_segments_d2(p1: F, q1: F, p2: F, q2: F) -> F:
    """Squared distances between one segment (p1, q1) and many (rows of p2, q2)."""
    d1 = q1 - p1
    d2 = q2 - p2
    r = p1 - p2
    a = float(d1 @ d1)
    e = np.einsum("ij,ij->i", d2, d2)
    f = np.einsum("ij,ij->i", d2, r)
    c = r @ d1
    b = d2 @ d1
    n = np.cross(d1, d2)
    den = np.einsum("ij,ij->i", n, n)
    m = np.cross(d2, r)
    with np.errstate(divide="ignore", invalid="ignore"):
        s = np.where(den > 1e-28 * a * e, np.einsum("ij,ij->i", n, m) / den, 0.0)
    s = np.clip(s, 0, 1)
    t = (b * s + f) / e
    s = np.where(t < 0, np.clip(-c / a, 0, 1), np.where(t > 1, np.clip((b - c) / a, 0, 1), s))
    t = np.clip(t, 0, 1)
    dd = r + s[:, None] * d1 - t[:, None] * d2
    out = np.einsum("ij,ij->i", dd, dd)
    # parallel pairs and clamping corner cases: the endpoint-to-segment distances
    for pt in (p1, q1):
        u = np.clip(np.einsum("ij,ij->i", pt - p2, d2) / e, 0, 1)
        w = pt - (p2 + u[:, None] * d2)
        out = np.minimum(out, np.einsum("ij,ij->i", w, w))
    return np.asarray(out, dtype=np.float64)


class NumpyPolytopes:
    """Exact observe/clearance/scan for polytope scenes, vectorised over all triangles."""

    def __init__(self, obstacles: Sequence[Polytope]) -> None:
        self.a, self.b, self.c, owner = [], [], [], []
        for k, o in enumerate(obstacles):
            v, t = o.mesh()
            self.a.append(v[t[:, 0]])
            self.b.append(v[t[:, 1]])
            self.c.append(v[t[:, 2]])
            owner.append(np.full(len(t), k))
        self.A = np.vstack(self.a)
        self.B = np.vstack(self.b)
        self.C = np.vstack(self.c)
        self.owner = np.concatenate(owner)
        self.halfspaces = [o.halfspaces for o in obstacles]
        self.edges = [o.edges for o in obstacles]
        self.nobs = len(obstacles)
        hs = np.vstack([np.column_stack(o.halfspaces) for o in obstacles])
        self.faces = hs
        self.face_owner = np.concatenate(
            [np.full(len(o.halfspaces[1]), k) for k, o in enumerate(obstacles)]
        )

    def _dist_all(self, p: F) -> tuple[F, F]:
        d2 = _point_triangles_d2(p, self.A, self.B, self.C)
        per = np.full(self.nobs, np.inf)
        np.minimum.at(per, self.owner, d2)
        slack = np.full(self.nobs, -np.inf)
        np.maximum.at(slack, self.face_owner, self.faces[:, :3] @ p - self.faces[:, 3])
        return np.where(slack <= 0.0, 0.0, np.sqrt(per)), d2

    def clearance(self, px: float, py: float, pz: float) -> float:
        d, _ = self._dist_all(np.array([px, py, pz]))
        return float(d.min())

    def observe(self, px: float, py: float, pz: float) -> tuple[int, float, float]:
        p = np.array([px, py, pz])
        d, _ = self._dist_all(p)
        k = int(np.argmin(d))
        a, b = self.halfspaces[k]
        sa, sb = a @ p - b, -b
        hit = not np.any((sa > 0) & (sb > 0))
        if hit:
            with np.errstate(divide="ignore", invalid="ignore"):
                t = sa / (sa - sb)
            t0 = np.max(np.where(sa > 0, t, 0.0), initial=0.0)
            t1 = np.min(np.where((sa <= 0) & (sb > 0), t, 1.0), initial=1.0)
            hit = t0 <= t1
        if hit:
            seg = 0.0
        else:
            e = self.edges[k]
            dz = math.sqrt(
                float(np.min(_point_triangles_d2(np.zeros(3), self.a[k], self.b[k], self.c[k])))
            )
            ee = _segment_segments_d2(p, np.zeros(3), e[:, 0], e[:, 1])
            seg = min(float(d[k]), dz, math.sqrt(float(ee.min())))
        return k, float(d[k]), seg

    def scan(self, x: F, dirs: F, max_range: float) -> F:
        n, b = self.faces[:, :3], self.faces[:, 3]
        s = n @ x - b  # (F,)
        den = dirs @ n.T  # (R, F)
        with np.errstate(divide="ignore", invalid="ignore"):
            t = -s[None, :] / den
        enter = np.where(den < 0, t, -np.inf)
        leave = np.where(den > 0, t, np.inf)
        miss_face = (den >= 0) & (s[None, :] > 0)
        out = np.full(len(dirs), np.inf)
        for k in range(self.nobs):
            m = self.face_owner == k
            tn = np.maximum(enter[:, m].max(axis=1), 0.0)
            tf = leave[:, m].min(axis=1)
            ok = (tn <= tf) & ~miss_face[:, m].any(axis=1)
            out = np.where(ok, np.minimum(out, tn), out)
        return np.where(out <= max_range, out, np.inf)


# ---------------------------------------------------------------- timing


def per_call(
    fn: Callable[..., Any], args: Sequence[tuple[Any, ...]], reps: int, batches: int
) -> tuple[float, float]:
    """(median, min) over batches of the mean time per call, in seconds."""
    for a in args[: min(len(args), 50)]:
        fn(*a)
    times = []
    for b in range(batches):
        t = time.perf_counter()
        for _ in range(reps):
            for a in args:
                fn(*a)
        times.append((time.perf_counter() - t) / (reps * len(args)))
        del b
    return statistics.median(times), min(times)


def row(name: str, t: tuple[float, float], base: float | None, unit: str = "us") -> None:
    scale = 1e6 if unit == "us" else 1e3
    ratio = "" if base is None else f"   x{t[0] / base:8.1f}"
    print(f"  {name:<44s} {t[0] * scale:10.2f} {unit} (min {t[1] * scale:8.2f}){ratio}")


def main() -> None:
    ap = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    ap.add_argument("--reps", type=int, default=3)
    ap.add_argument("--batches", type=int, default=15)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--points", type=int, default=1000)
    args = ap.parse_args()

    poly = polytope_scene(args.seed)
    mixed = mixed_scene(args.seed)
    faces = [o.n_faces for o in poly.obstacles if isinstance(o, Polytope)]
    print(
        f"polytope scene: 10 polytopes, faces {min(faces)}-{max(faces)} (mean {np.mean(faces):.1f})"
    )
    print("mixed scene: polytopes, boxes, spheres, ellipsoids + box workspace")
    pts_p = free_points(poly, args.points, args.seed + 1)
    pts_m = free_points(mixed, args.points, args.seed + 2)

    ref = NumpyPolytopes([o for o in poly.obstacles if isinstance(o, Polytope)])
    for p in pts_p[:200]:  # the references answer the same questions
        k, d, *_, seg = poly.observe(*p)
        kr, dr, sr = ref.observe(*p)
        assert kr == k and abs(dr - d) < 1e-9 and abs(sr - seg) < 1e-9, (p, k, d, seg, kr, dr, sr)

    def per_shape_observe(scene: Scene3D) -> Callable[..., Any]:
        obs = scene.obstacles

        def f(px: float, py: float, pz: float) -> tuple[int, float, Any, float]:
            p = (px, py, pz)
            d = [o.distance(p) for o in obs]
            k = int(np.argmin(d))
            q, _ = obs[k].closest_point(p)
            return k, d[k], q, obs[k].segment_distance(p, (0.0, 0.0, 0.0))

        return f

    print("\nper query, median over batches (min); ratio = median / Scene3D.observe")
    t_obs = per_call(poly.observe, pts_p, args.reps, args.batches)
    row("Scene3D.observe (10 polytopes)", t_obs, None)
    row(
        "Scene3D.clearance (10 polytopes)",
        per_call(poly.clearance, pts_p, args.reps, args.batches),
        t_obs[0],
    )
    few = pts_p[: max(50, args.points // 10)]
    row("numpy reference observe (exact, vectorised)", per_call(ref.observe, few, 1, 5), t_obs[0])
    row("numpy reference clearance", per_call(ref.clearance, few, 1, 5), t_obs[0])
    row("per-shape Python methods observe", per_call(per_shape_observe(poly), few, 1, 5), t_obs[0])
    t_mix = per_call(mixed.observe, pts_m, args.reps, args.batches)
    row("Scene3D.observe (mixed, 10 obstacles)", t_mix, t_obs[0])
    row(
        "Scene3D.clearance (mixed + workspace)",
        per_call(mixed.clearance, pts_m, args.reps, args.batches),
        t_obs[0],
    )
    row(
        "per-shape Python methods observe (mixed)",
        per_call(per_shape_observe(mixed), few, 1, 5),
        t_obs[0],
    )

    lid = Lidar3D(10.0, 1.0, 180.0 / 63.0)
    assert lid.n_elevation == 64 and lid.n_azimuth == 360
    xs = [(np.array(p),) for p in pts_p[:40]]
    for (x,) in xs[:10]:
        np.testing.assert_allclose(
            lid.scan(poly, x).ranges, ref.scan(x, lid.directions, lid.range), rtol=1e-9
        )
    print(
        f"\nper 64 x 360 scan ({lid.n_beams} beams, range {lid.range}); "
        "ratio = median / Lidar3D.scan"
    )
    t_scan = per_call(lambda x: lid.scan(poly, x), xs, 1, 10)
    row("Lidar3D.scan (10 polytopes)", t_scan, None, "ms")
    row(
        "Scene3D.ray_cast, general directions",
        per_call(lambda x: poly.ray_cast(*x, lid.directions, lid.range), xs[:10], 1, 3),
        t_scan[0],
        "ms",
    )
    row(
        "numpy reference scan (vectorised Cyrus-Beck)",
        per_call(lambda x: ref.scan(x, lid.directions, lid.range), xs[:5], 1, 3),
        t_scan[0],
        "ms",
    )
    xm = [(np.array(p),) for p in pts_m[:40]]
    row(
        "Lidar3D.scan (mixed + workspace)",
        per_call(lambda x: lid.scan(mixed, x), xm, 1, 10),
        t_scan[0],
        "ms",
    )
    noisy = Lidar3D(10.0, 1.0, 180.0 / 63.0, noise_std=0.01, dropout=0.01)
    rng = np.random.default_rng(0)
    row(
        "Lidar3D.scan (mixed, noise + dropout)",
        per_call(lambda x: noisy.scan(mixed, x, rng), xm, 1, 10),
        t_scan[0],
        "ms",
    )


if __name__ == "__main__":
    main()
