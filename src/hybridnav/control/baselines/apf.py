"""Artificial potential field (Khatib 1986), SPEC §4.

u = −∇(U_att + U_rep), U_att = ½ k_att ‖x‖², and for each obstacle (O_0 included) with
ρ_i = d(x, O_i) − ra < ρ0, U_rep,i = ½ k_rep (1/ρ_i − 1/ρ0)²; ∇ρ_i = (x − Π_i)/‖x − Π_i‖.
The field has stable equilibria other than the target (e.g. inside a U-shaped trap).
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

from hybridnav.control.baselines.base import MapObservation, SingleModeController, unit_normal
from hybridnav.control.common import finite_positive
from hybridnav.errors import ParameterError

RHO_MIN = 1e-9
"""ρ is clamped to at least RHO_MIN (the repulsion is unbounded as ρ → 0)."""


class ArtificialPotentialField(SingleModeController):
    """Khatib's attractive/repulsive potential field, map-based (:class:`MapQueries`)."""

    def __init__(self, k_att: float, k_rep: float, rho0: float, ra: float) -> None:
        self.k_att = finite_positive("k_att", k_att)
        self.k_rep = finite_positive("k_rep", k_rep)
        self.rho0 = finite_positive("rho0", rho0)
        ra = float(ra)
        if not (ra >= 0.0 and np.isfinite(ra)):
            raise ParameterError("ra", f"must be a finite number ≥ 0, got {ra!r}")
        self.ra = ra

    def flow(self, x: NDArray[np.float64], q: Any, obs: MapObservation) -> tuple[float, float]:
        """u = −k_att x + Σ_{ρ_i < ρ0} k_rep (1/ρ_i − 1/ρ0) ∇ρ_i / ρ_i²."""
        x1 = float(x[0])
        x2 = float(x[1])
        u1 = -self.k_att * x1
        u2 = -self.k_att * x2
        inv0 = 1.0 / self.rho0
        for d, px, py in zip(obs.d.tolist(), obs.px.tolist(), obs.py.tolist(), strict=True):
            rho = d - self.ra
            if rho >= self.rho0:
                continue
            rho = max(rho, RHO_MIN)
            n1, n2, _ = unit_normal(x1, x2, px, py)
            mag = self.k_rep * (1.0 / rho - inv0) / (rho * rho)
            u1 += mag * n1
            u2 += mag * n2
        return (u1, u2)

    def potential(self, x: NDArray[np.float64], obs: MapObservation) -> float:
        """U_att + U_rep at x (for tests and plots)."""
        u = 0.5 * self.k_att * float(x @ x)
        for d in obs.d.tolist():
            rho = d - self.ra
            if rho < self.rho0:
                rho = max(rho, RHO_MIN)
                u += 0.5 * self.k_rep * (1.0 / rho - 1.0 / self.rho0) ** 2
        return u
