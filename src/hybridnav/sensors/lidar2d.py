"""A 2D LiDAR: the thesis's range-bearing sensor rg(x, θ) (3.33) with a real sensor's
beam grid, noise and dropouts.

§3.5 assumes "a range-bearing sensor with angular scanning range of 360° and sensing
radius Rs"; rg(x, θ) = min(Rs, distance along the bearing θ to ∂O_W) and the detected
point is λ(x, θ) = x + rg(x, θ)(cos θ, sin θ) (3.34).  :class:`Lidar2D` samples rg on a
grid of beams and returns a :class:`~hybridnav.sensors.scan.LaserScan` shaped like
``sensor_msgs/LaserScan`` (REP 117): +inf where nothing lies within Rs (rg = Rs: "detected
nothing"), NaN for a dropped beam.  The ranges are exact (see
:meth:`hybridnav.geometry.Scene2D.ray_cast`); the optional noise is additive Gaussian on
each return (σ = 50 mm in the thesis's Fig. 3.8, 10 mm in §4.7.1), clipped to
[range_min, Rs].
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any, cast

import numpy as np
from numpy.typing import ArrayLike, NDArray

from hybridnav.geometry import _raycast2d as _rc
from hybridnav.geometry.scene2d import Scene2D
from hybridnav.sensors.scan import LaserScan

__all__ = ["Lidar2D"]

_EMPTY = np.empty(0)
_EMPTY.setflags(write=False)


def _number(v: object, name: str) -> float:
    if isinstance(v, bool):
        raise ValueError(f"{name} must be a number, got {v!r}")
    try:
        x = float(v)  # type: ignore[arg-type]
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a number, got {v!r}") from None
    if not math.isfinite(x):
        raise ValueError(f"{name} must be finite, got {x}")
    return x


@dataclass(frozen=True)
class Lidar2D:
    """A planar scanning range sensor of sensing radius Rs = ``range``.

    Beams are in the robot frame: bearing ``angle_min + i·angle_increment`` relative to
    the heading.  With ``fov_deg = 360`` there are ``n_beams = round(360 /
    resolution_deg)`` beams covering [−π, π) (−π included, +π not, so no direction is
    duplicated) and the increment is exactly 2π / n_beams; otherwise ``n_beams =
    round(fov_deg / resolution_deg) + 1`` beams span [−fov/2, +fov/2] symmetrically,
    both ends included, with increment fov / (n_beams − 1).  When ``resolution_deg``
    does not divide the field of view the actual spacing differs slightly from it.

    Fields (each validated; a bad one raises ValueError naming it):

    * ``range``: Rs > 0, metres (finite);
    * ``resolution_deg``: beam spacing in degrees, > 0 and at most 180 (at most
      ``fov_deg`` for a partial field of view);
    * ``fov_deg``: field of view in (0, 360];
    * ``noise_std``: σ >= 0 of the additive Gaussian range noise on returns;
    * ``dropout``: probability in [0, 1] that a beam is dropped (NaN);
    * ``range_min``: in [0, range): returns are clipped to [range_min, range].
    """

    range: float
    resolution_deg: float
    fov_deg: float = 360.0
    noise_std: float = 0.0
    dropout: float = 0.0
    range_min: float = 0.0
    _n: int = field(init=False, repr=False, compare=False)
    _amin: float = field(init=False, repr=False, compare=False)
    _inc: float = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        rs = _number(self.range, "range")
        if rs <= 0.0:
            raise ValueError(f"range must be > 0, got {rs}")
        fov = _number(self.fov_deg, "fov_deg")
        if not 0.0 < fov <= 360.0:
            raise ValueError(f"fov_deg must lie in (0, 360], got {fov}")
        res = _number(self.resolution_deg, "resolution_deg")
        if res <= 0.0:
            raise ValueError(f"resolution_deg must be > 0, got {res}")
        sigma = _number(self.noise_std, "noise_std")
        if sigma < 0.0:
            raise ValueError(f"noise_std must be >= 0, got {sigma}")
        p = _number(self.dropout, "dropout")
        if not 0.0 <= p <= 1.0:
            raise ValueError(f"dropout must lie in [0, 1], got {p}")
        rmin = _number(self.range_min, "range_min")
        if not 0.0 <= rmin < rs:
            raise ValueError(f"range_min must lie in [0, range) = [0, {rs}), got {rmin}")
        if fov == 360.0:
            if res > 180.0:
                raise ValueError(f"resolution_deg must be at most 180 for a 360° scan, got {res}")
            n = round(360.0 / res)
            amin = -math.pi
            inc = 2.0 * math.pi / n
        else:
            if res > fov:
                raise ValueError(f"resolution_deg must be at most fov_deg = {fov}, got {res}")
            n = round(fov / res) + 1
            half = math.radians(fov) / 2.0
            amin = -half
            inc = 2.0 * half / (n - 1)
        for name, value in (
            ("range", rs),
            ("resolution_deg", res),
            ("fov_deg", fov),
            ("noise_std", sigma),
            ("dropout", p),
            ("range_min", rmin),
            ("_n", int(n)),
            ("_amin", amin),
            ("_inc", inc),
        ):
            object.__setattr__(self, name, value)

    @classmethod
    def from_spec(
        cls,
        range: float,
        resolution_deg: float,
        noise_std: float = 0.0,
        fov_deg: float = 360.0,
        dropout: float = 0.0,
        range_min: float = 0.0,
    ) -> Lidar2D:
        """The sensor of a scenario's ``sensing`` block (``type: lidar``): ``range`` (Rs),
        ``resolution_deg`` and ``noise_std``, the rest defaulted."""
        return cls(
            range=range,
            resolution_deg=resolution_deg,
            fov_deg=fov_deg,
            noise_std=noise_std,
            dropout=dropout,
            range_min=range_min,
        )

    @property
    def n_beams(self) -> int:
        """Number of beams per scan."""
        return self._n

    @property
    def angle_min(self) -> float:
        """Bearing of beam 0 in the robot frame (radians): −π for 360°, else −fov/2."""
        return self._amin

    @property
    def angle_increment(self) -> float:
        """Angle between consecutive beams (radians)."""
        return self._inc

    @property
    def angles(self) -> NDArray[np.float64]:
        """The bearing of every beam in the robot frame (radians)."""
        return self._amin + self._inc * np.arange(self._n, dtype=np.float64)

    def scan(
        self,
        scene: Scene2D,
        x: ArrayLike,
        heading: float = 0.0,
        rng: np.random.Generator | None = None,
    ) -> LaserScan:
        """One scan from the robot at position x with the given heading (radians).

        Beam i measures rg(x, heading + θ_i) with θ_i the robot-frame bearing: the exact
        distance to ∂O_W (obstacles and the workspace boundary), +inf when nothing lies
        within ``range`` (and 0 from inside an obstacle).  Then, drawn from ``rng``
        only: Gaussian noise of std ``noise_std`` on every return (one normal draw per
        beam, used only where there is a return, so the stream does not depend on the
        scene), every return clipped to [range_min, range]; each beam dropped (NaN) with
        probability ``dropout`` (one uniform draw per beam).  ``rng`` is required
        (ValueError) when noise_std > 0 or dropout > 0; a noiseless scan needs none.
        """
        noisy = self.noise_std > 0.0
        drops = self.dropout > 0.0
        if (noisy or drops) and rng is None:
            raise ValueError(
                "rng: a numpy.random.Generator is required when noise_std > 0 or dropout > 0"
            )
        if rng is not None and not isinstance(rng, np.random.Generator):
            raise TypeError(f"rng must be a numpy.random.Generator, got {type(rng)}")
        try:
            xs, ys = cast(Any, x)
            px = float(xs)
            py = float(ys)
        except (TypeError, ValueError):
            raise ValueError(f"x must be a 2D position (x, y), got {x!r}") from None
        h = float(heading)
        if not (math.isfinite(px) and math.isfinite(py)):
            raise ValueError(f"x must be finite, got {x!r}")
        if not math.isfinite(h):
            raise ValueError(f"heading must be finite, got {heading!r}")
        ranges = scene.ray_cast(px, py, h + self._amin, self._inc, self._n, self.range)
        if noisy or drops or self.range_min > 0.0:
            normal = uniform = _EMPTY
            if rng is not None:  # (checked above: present when drawn from)
                if noisy:
                    normal = rng.standard_normal(self._n)
                if drops:
                    uniform = rng.random(self._n)
            _rc.perturb_scan(
                ranges, normal, self.noise_std, uniform, self.dropout, self.range_min, self.range
            )
        return LaserScan(
            angle_min=self._amin,
            angle_increment=self._inc,
            ranges=ranges,
            range_max=self.range,
            range_min=self.range_min,
        )
