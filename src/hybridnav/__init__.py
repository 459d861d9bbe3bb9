"""hybridnav: hybrid feedback robot navigation (move-to-target / obstacle-avoidance).

The controllers are those of the thesis "Hybrid feedback for autonomous navigation"
(chapters 3-5).  The core is pure: geometry, perception, control and the hybrid solver.
"""

__version__ = "0.1.0"
