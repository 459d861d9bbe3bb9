"""The exceptions hybridnav raises for invalid input.

Everything a user can get wrong — a scenario file, a parameter value, a command-line
call — is reported as a :class:`HybridnavError`, so the command line can turn it into a
one-line message and exit status 2 without a traceback.  Genuine bugs are any other
exception and are left to propagate.
"""

from __future__ import annotations

__all__ = ["HybridnavError", "ParameterError", "ScenarioError"]


class HybridnavError(Exception):
    """Base class of every error caused by invalid input rather than by a bug."""


class ParameterError(HybridnavError):
    """A parameter (or the world it is derived from) breaks a rule of the thesis.

    ``key`` names the parameter in the thesis's notation as used in scenario files
    (``"gamma"``, ``"safety_margin"``, ``"s"``, ``"obstacles"``, ``"robot.start"``,
    ``"target"``, ...); ``rule`` says, in words, which rule it breaks and by how much.
    """

    def __init__(self, key: str, rule: str) -> None:
        super().__init__(key, rule)
        self.key = key
        self.rule = rule

    def __str__(self) -> str:
        return f"{self.key}: {self.rule}"


class ScenarioError(HybridnavError):
    """A scenario file is invalid.

    ``file`` is the file (or shipped scenario name) as the user gave it, ``key`` the
    dotted path of the offending entry (``obstacles[2].disk.radius``, ``robot.starts[1]``,
    ``controller.gamma``, ``simulation.dt``; ``"<file>"`` for the file as a whole), and
    ``rule`` the rule it breaks.  ``line`` (optional, 1-based) is where in the file the
    key is; when known, ``str()`` ends with `` (line N)``.
    """

    def __init__(self, file: str, key: str, rule: str, *, line: int | None = None) -> None:
        super().__init__(file, key, rule)
        self.file = file
        self.key = key
        self.rule = rule
        self.line = line

    def __str__(self) -> str:
        where = f" (line {self.line})" if self.line is not None else ""
        return f"{self.file}: {self.key}: {self.rule}{where}"
