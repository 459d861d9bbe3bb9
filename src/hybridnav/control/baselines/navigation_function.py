"""Navigation function (Koditschek–Rimon 1990) for sphere worlds, SPEC §4.

φ = γ / (γ^κ + β)^{1/κ}, γ = ‖x‖², β = β0 ∏ β_i, β_i = ‖x − c_i‖² − (r_i + ra)²,
β0 = r0² − ‖x − c0‖² for a bounded disk workspace B(c0, r0), else β0 = 1.
u = −k ∇φ (its norm optionally capped at ``max_speed``) with the analytic gradient

    ∇φ = (γ^κ + β)^{−1/κ − 1} (β ∇γ − (γ/κ) ∇β),  ∇γ = 2x,
    ∇β = Σ_i (∏_{j≠i} β_j) ∇β_i,  ∇β_i = 2(x − c_i),  ∇β0 = −2(x − c0).

φ is a navigation function only for κ large enough; for small κ it has local minima
other than the target.  `Workspace` has no disk shape, so the disk workspace is given to
the controller directly; a world with a (polygonal) workspace or a non-disk obstacle is
refused.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np
from numpy.typing import NDArray

from hybridnav.control.baselines.base import SingleModeController
from hybridnav.control.common import finite_positive
from hybridnav.errors import ParameterError
from hybridnav.geometry import Disk
from hybridnav.world import World, obstacle_label


class NavigationFunction(SingleModeController):
    """The Koditschek–Rimon navigation function of a sphere world, −k∇φ."""

    def __init__(
        self,
        kappa: float,
        gain: float,
        world: World,
        ra: float = 0.0,
        workspace_disk: tuple[Sequence[float], float] | None = None,
        max_speed: float = math.inf,
    ) -> None:
        self.kappa = finite_positive("kappa", kappa)
        self.gain = finite_positive("gain", gain)
        if not float(max_speed) > 0.0:
            raise ParameterError("max_speed", f"must be > 0 (or inf), got {max_speed!r}")
        self.max_speed = float(max_speed)
        ra = float(ra)
        if not (ra >= 0.0 and math.isfinite(ra)):
            raise ParameterError("ra", f"must be a finite number ≥ 0, got {ra!r}")
        self.ra = ra
        if world.dimension != 2:
            raise ParameterError("obstacles", "the navigation function here is 2D only")
        if world.workspace is not None:
            raise ParameterError(
                "workspace",
                "the navigation function needs a sphere world: give a disk workspace "
                "(workspace_disk) instead of a polygonal one",
            )
        centres: list[tuple[float, float]] = []
        radii: list[float] = []
        for i, o in enumerate(world.obstacles):
            if not isinstance(o, Disk):
                raise ParameterError(
                    f"obstacles[{i}]",
                    f"{obstacle_label(i)} is not a disk; the navigation function needs a "
                    "sphere world (disks only)",
                )
            centres.append((float(o.center[0]), float(o.center[1])))
            radii.append(float(o.radius) + ra)
        self._c = np.array(centres, dtype=float).reshape(-1, 2)
        self._r2 = np.array(radii, dtype=float) ** 2
        self._ws: tuple[float, float, float] | None = None
        if workspace_disk is not None:
            (c0x, c0y), r0 = workspace_disk
            r0 = finite_positive("workspace_disk.radius", r0)
            self._ws = (float(c0x), float(c0y), r0)
        self._check_sphere_world(radii)

    def _check_sphere_world(self, radii: list[float]) -> None:
        """Dilated disks pairwise disjoint, inside the workspace, target free."""
        c = self._c
        for i in range(len(radii)):
            if math.hypot(c[i, 0], c[i, 1]) <= radii[i]:
                raise ParameterError(
                    "target", f"the target lies in the dilated {obstacle_label(i)}"
                )
            for j in range(i + 1, len(radii)):
                if math.hypot(c[i, 0] - c[j, 0], c[i, 1] - c[j, 1]) <= radii[i] + radii[j]:
                    raise ParameterError(
                        "obstacles",
                        f"the dilated {obstacle_label(i)} and {obstacle_label(j)} overlap: "
                        "not a sphere world",
                    )
            if self._ws is not None:
                c0x, c0y, r0 = self._ws
                if math.hypot(c[i, 0] - c0x, c[i, 1] - c0y) + radii[i] >= r0:
                    raise ParameterError(
                        "workspace_disk", f"the dilated {obstacle_label(i)} is not inside it"
                    )
        if self._ws is not None and math.hypot(self._ws[0], self._ws[1]) >= self._ws[2]:
            raise ParameterError("workspace_disk", "the target is not inside the workspace")

    def _betas(self, x1: float, x2: float) -> tuple[list[float], list[tuple[float, float]]]:
        """The factors β_j of β and their gradients (β0 first when bounded)."""
        betas: list[float] = []
        grads: list[tuple[float, float]] = []
        if self._ws is not None:
            c0x, c0y, r0 = self._ws
            dx = x1 - c0x
            dy = x2 - c0y
            betas.append(r0 * r0 - dx * dx - dy * dy)
            grads.append((-2.0 * dx, -2.0 * dy))
        for (cx, cy), r2 in zip(self._c.tolist(), self._r2.tolist(), strict=True):
            dx = x1 - cx
            dy = x2 - cy
            betas.append(dx * dx + dy * dy - r2)
            grads.append((2.0 * dx, 2.0 * dy))
        return betas, grads

    def phi(self, x: NDArray[np.float64]) -> float:
        """φ(x)."""
        x1 = float(x[0])
        x2 = float(x[1])
        betas, _ = self._betas(x1, x2)
        beta = math.prod(betas)
        g = x1 * x1 + x2 * x2
        return g / (g**self.kappa + beta) ** (1.0 / self.kappa)

    def gradient(self, x: NDArray[np.float64]) -> tuple[float, float]:
        """∇φ(x), analytic (module docstring)."""
        x1 = float(x[0])
        x2 = float(x[1])
        betas, grads = self._betas(x1, x2)
        beta = math.prod(betas)
        gb1 = 0.0
        gb2 = 0.0
        for i, (g1, g2) in enumerate(grads):
            others = math.prod(b for j, b in enumerate(betas) if j != i)
            gb1 += others * g1
            gb2 += others * g2
        k = self.kappa
        g = x1 * x1 + x2 * x2
        try:
            s = g**k + beta
            if not s > 0.0:
                return (0.0, 0.0)
            pre = s ** (-1.0 / k - 1.0)
            out = (
                pre * (beta * 2.0 * x1 - (g / k) * gb1),
                pre * (beta * 2.0 * x2 - (g / k) * gb2),
            )
        except OverflowError:  # g**k beyond the float range
            out = (math.nan, math.nan)
        if math.isfinite(out[0]) and math.isfinite(out[1]):
            return out
        return self._gradient_scaled(x1, x2, betas, grads)

    def _gradient_scaled(
        self, x1: float, x2: float, betas: list[float], grads: list[tuple[float, float]]
    ) -> tuple[float, float]:
        """∇φ where β or ‖x‖^{2κ} overflow (many obstacles, far points): with
        ∇β = β Σ_j ∇β_j/β_j, ∇φ = β (g^κ + β)^{−1/κ−1} (2x − (g/κ) Σ_j ∇β_j/β_j), the
        scalar factor taken in logarithms (and capped at 1e300)."""
        if any(b <= 0.0 for b in betas):  # outside the free space: no descent direction
            return (0.0, 0.0)
        k = self.kappa
        g = x1 * x1 + x2 * x2
        if g == 0.0:
            return (0.0, 0.0)
        s1 = sum(g1 / b for b, (g1, _) in zip(betas, grads, strict=True))
        s2 = sum(g2 / b for b, (_, g2) in zip(betas, grads, strict=True))
        log_beta = sum(math.log(b) for b in betas)
        log_gk = k * math.log(g)
        hi = max(log_beta, log_gk)
        log_s = hi + math.log(math.exp(log_beta - hi) + math.exp(log_gk - hi))
        log_f = log_beta - (1.0 / k + 1.0) * log_s
        f = math.exp(min(log_f, 500.0))
        return (f * (2.0 * x1 - (g / k) * s1), f * (2.0 * x2 - (g / k) * s2))

    def flow(self, x: NDArray[np.float64], q: Any, obs: Any) -> tuple[float, float]:
        """u = −k ∇φ(x), its norm capped at ``max_speed`` (the same direction, so the same
        paths and equilibria); the map is fixed at construction, ``obs`` is not needed."""
        g1, g2 = self.gradient(x)
        u1 = -self.gain * g1
        u2 = -self.gain * g2
        n = math.hypot(u1, u2)
        if n > self.max_speed:
            u1 *= self.max_speed / n
            u2 *= self.max_speed / n
        return (u1, u2)
