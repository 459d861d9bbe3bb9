"""A 3D range sensor (spinning multi-beam LiDAR) and the point cloud it returns.

The thesis's sensor-based chapter-5 controller (§5.6, Algorithm 5) works from the
visible boundary points ∂O of the obstacles within the sensing radius Rs (5.30): beam i
returns the range to the first point of ∂O_W ∪ ∂W along its direction, and the detected
point is λ_i = x + range_i · u_i.  Beams lie on an elevation × azimuth grid in the world
frame (the chapter's robot is a ball without attitude).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np
from numpy.typing import ArrayLike, NDArray

from hybridnav.geometry.scene3d import Scene3D

__all__ = ["Lidar3D", "PointCloud"]

FloatArray = NDArray[np.float64]


def _readonly(a: ArrayLike) -> FloatArray:
    out = np.array(a, dtype=np.float64, order="C")
    out.setflags(write=False)
    return out


@dataclass(frozen=True, eq=False)
class PointCloud:
    """One 3D scan: beam i from ``origin`` along the unit vector ``directions[i]``.

    ``ranges`` follows REP 117: a finite value in [0, range_max] is a return; ``+inf``
    means nothing was detected within range_max; ``NaN`` is a dropped beam.  Arrays are
    stored read-only.  ``noise_std`` is the sensor's stated standard deviation σ of a
    range (its datasheet value, 0 for exact ranges): the chapter-5 scan perception
    widens its landing and exit tests by a multiple of it
    (:class:`~hybridnav.perception.scan3d.ScanPerception3D`).
    """

    origin: FloatArray
    directions: FloatArray
    ranges: FloatArray
    range_max: float
    noise_std: float

    def __init__(
        self,
        origin: ArrayLike,
        directions: ArrayLike,
        ranges: ArrayLike,
        range_max: float,
        noise_std: float = 0.0,
    ) -> None:
        o = _readonly(origin)
        d = np.asarray(directions, dtype=np.float64)
        if not d.flags.writeable and d.flags.c_contiguous:
            dirs = d  # share the sensor's cached, read-only grid
        else:
            dirs = _readonly(d)
        r = _readonly(ranges).reshape(-1)
        if o.shape != (3,) or not np.all(np.isfinite(o)):
            raise ValueError(f"origin must be a finite 3-vector, got shape {o.shape}")
        if dirs.ndim != 2 or dirs.shape[1] != 3 or dirs.shape[0] != r.shape[0]:
            raise ValueError(
                f"directions must be (N, 3) with N = len(ranges) = {r.shape[0]}, got {dirs.shape}"
            )
        rm = float(range_max)
        if not (rm > 0.0 and math.isfinite(rm)):
            raise ValueError(f"range_max must be a finite number > 0, got {range_max!r}")
        sd = float(noise_std)
        if not (sd >= 0.0 and math.isfinite(sd)):
            raise ValueError(f"noise_std must be a finite number >= 0, got {noise_std!r}")
        object.__setattr__(self, "origin", o)
        object.__setattr__(self, "directions", dirs)
        object.__setattr__(self, "ranges", r)
        object.__setattr__(self, "range_max", rm)
        object.__setattr__(self, "noise_std", sd)

    def __len__(self) -> int:
        return int(self.ranges.shape[0])

    @cached_property
    def valid(self) -> NDArray[np.bool_]:
        """Beams with a return: finite and within [0, range_max]."""
        r = self.ranges
        with np.errstate(invalid="ignore"):
            m = np.isfinite(r) & (r >= 0.0) & (r <= self.range_max)
        m.setflags(write=False)
        return m

    @cached_property
    def points(self) -> FloatArray:
        """λ_i = origin + range_i · u_i, (N, 3); NaN rows where beam i has no return."""
        r = np.where(self.valid, self.ranges, np.nan)
        p = self.origin[None, :] + r[:, None] * self.directions
        p.setflags(write=False)
        return p

    @property
    def hit_points(self) -> FloatArray:
        """The detected points only, (M, 3): the sampled visible boundary ∂O (5.30)."""
        return self.points[self.valid]


@dataclass(frozen=True)
class Lidar3D:
    """A range sensor with beams on an elevation × azimuth grid (world frame).

    Azimuths are k · 360°/n_az for k = 0..n_az − 1, with
    n_az = round(360 / azimuth_resolution_deg) (a full turn, no duplicate at 360°; the
    resolution is rounded so that the turn closes);
    elevations run from ``elevation_min_deg`` to ``elevation_max_deg`` inclusive in
    n_el = round((max − min) / elevation_resolution_deg) + 1 steps (evenly spaced
    between the two limits).  Beam i = i_el · n_az + i_az.  A beam at azimuth θ and
    elevation φ has the unit direction (cos φ cos θ, cos φ sin θ, sin φ).

    ``range`` is the sensing radius Rs.  ``noise_std`` adds Gaussian noise to each
    return, clipped to [0, range]; ``dropout`` is the probability that a beam is
    dropped (NaN).  Randomness comes only from the ``rng`` passed to :meth:`scan`.
    """

    range: float
    azimuth_resolution_deg: float
    elevation_resolution_deg: float
    elevation_min_deg: float = -90.0
    elevation_max_deg: float = 90.0
    noise_std: float = 0.0
    dropout: float = 0.0
    _grid: tuple[FloatArray, FloatArray, FloatArray] = field(
        init=False, repr=False, compare=False, hash=False
    )

    def __post_init__(self) -> None:
        def num(name: str) -> float:
            try:
                v = float(getattr(self, name))
            except (TypeError, ValueError):
                raise ValueError(f"{name} must be a number, got {getattr(self, name)!r}") from None
            if not math.isfinite(v):
                raise ValueError(f"{name} must be finite, got {v}")
            object.__setattr__(self, name, v)
            return v

        rng_ = num("range")
        az = num("azimuth_resolution_deg")
        el = num("elevation_resolution_deg")
        lo = num("elevation_min_deg")
        hi = num("elevation_max_deg")
        sd = num("noise_std")
        dp = num("dropout")
        if rng_ <= 0.0:
            raise ValueError(f"range must be > 0, got {rng_}")
        if not 0.0 < az <= 360.0:
            raise ValueError(f"azimuth_resolution_deg must be in (0, 360], got {az}")
        if el <= 0.0:
            raise ValueError(f"elevation_resolution_deg must be > 0, got {el}")
        if not -90.0 <= lo <= hi <= 90.0:
            raise ValueError(
                f"need -90 <= elevation_min_deg <= elevation_max_deg <= 90, got {lo}, {hi}"
            )
        if sd < 0.0:
            raise ValueError(f"noise_std must be >= 0, got {sd}")
        if not 0.0 <= dp <= 1.0:
            raise ValueError(f"dropout must be in [0, 1], got {dp}")
        n_az = max(1, round(360.0 / az))
        n_el = round((hi - lo) / el) + 1 if hi > lo else 1
        azimuths = np.deg2rad(np.arange(n_az) * (360.0 / n_az))
        elevations = np.deg2rad(np.linspace(lo, hi, n_el))
        ce = np.cos(elevations)[:, None]
        dirs = np.stack(
            [
                ce * np.cos(azimuths)[None, :],
                ce * np.sin(azimuths)[None, :],
                np.broadcast_to(np.sin(elevations)[:, None], (n_el, n_az)),
            ],
            axis=-1,
        ).reshape(-1, 3)
        dirs /= np.linalg.norm(dirs, axis=1, keepdims=True)
        object.__setattr__(
            self, "_grid", (_readonly(azimuths), _readonly(elevations), _readonly(dirs))
        )

    @property
    def n_azimuth(self) -> int:
        """Number of azimuth steps per elevation ring."""
        return int(self._grid[0].shape[0])

    @property
    def n_elevation(self) -> int:
        """Number of elevation rings."""
        return int(self._grid[1].shape[0])

    @property
    def n_beams(self) -> int:
        """n_elevation · n_azimuth."""
        return int(self._grid[2].shape[0])

    @property
    def azimuths(self) -> FloatArray:
        """Azimuth of each column (radians, from 0, counter-clockwise about +z)."""
        return self._grid[0]

    @property
    def elevations(self) -> FloatArray:
        """Elevation of each ring (radians, ascending)."""
        return self._grid[1]

    @property
    def directions(self) -> FloatArray:
        """(n_beams, 3) unit beam directions, read-only and cached."""
        return self._grid[2]

    def scan(
        self, scene: Scene3D, x: ArrayLike, rng: np.random.Generator | None = None
    ) -> PointCloud:
        """The point cloud seen from position x against the scene's true geometry.

        Ranges are exact (one compiled ray cast over the grid); then, with noise_std > 0,
        each return gets additive N(0, noise_std²) noise clipped to [0, range]; with
        dropout > 0 each beam is independently replaced by NaN with that probability.
        The cloud carries ``noise_std`` as its stated σ.
        ``rng`` is required (ValueError otherwise) as soon as either is non-zero.
        """
        if not isinstance(scene, Scene3D):
            raise ValueError(f"scene must be a Scene3D, got {type(scene)}")
        p = np.asarray(x, dtype=np.float64)
        if p.shape != (3,) or not np.all(np.isfinite(p)):
            raise ValueError(f"x must be a finite 3-vector, got {x!r}")
        random = self.noise_std > 0.0 or self.dropout > 0.0
        if random and rng is None:
            raise ValueError(
                "noise_std > 0 or dropout > 0 needs an rng (numpy.random.Generator): "
                "randomness comes only from the generator passed"
            )
        az, el, dirs = self._grid
        step = 2.0 * math.pi / az.shape[0]
        ranges = scene.ray_cast_grid(
            float(p[0]), float(p[1]), float(p[2]), dirs, 0.0, step, az.shape[0], el, self.range
        )
        if random:
            assert rng is not None
            if self.noise_std > 0.0:
                hit = np.isfinite(ranges)
                noisy = ranges[hit] + rng.normal(0.0, self.noise_std, int(hit.sum()))
                ranges[hit] = np.clip(noisy, 0.0, self.range)
            if self.dropout > 0.0:
                ranges[rng.random(ranges.shape[0]) < self.dropout] = np.nan
        return PointCloud(p, dirs, ranges, self.range, self.noise_std)
