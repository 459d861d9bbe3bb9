"""Hybrid arcs and the hybrid-system solver (§2.4)."""

from hybridnav.hybrid.arc import HybridArc, JumpEvent
from hybridnav.hybrid.solver import HybridSystem, Solution, SolverConfig, simulate

__all__ = ["HybridArc", "HybridSystem", "JumpEvent", "Solution", "SolverConfig", "simulate"]
