"""The ROS parameters of the hybridnav node, each declared once (plain Python, no rclpy).

**The controller's parameters** are the chapter-4 family's scenario keys
(:data:`hybridnav.control.nonconvex2d.KEYS`) and the velocity mapping's
(:data:`hybridnav.control.unicycle.KEYS`), plus the robot's radius ``r``: each key's
declaration gives the parameter its name, its type (from the key's kind) and its
``ros2 param describe`` text (the thesis's symbol, the meaning, the unit, the rule), and
the node adds only its default value and, where it matters, what the node checks
without a map.  Their values are checked by the family's own rules:
:func:`hybridnav.control.nonconvex2d.params_from_keys`, the map-free part of what a
scenario's loader runs (:func:`~hybridnav.control.nonconvex2d.params_for_start`), and
:class:`~hybridnav.control.unicycle.UnicycleParams`.  Two names differ from the
scenario's: ``r`` is ``robot.radius`` and ``rs`` is ``controller.safety_margin``.

**The node's own settings** (goal, timeouts, frames, ...) are the fields of
:class:`NavigatorSettings`, each declared with its default and its description.

The parameter table of docs/ros2.md is generated from both
(``python tests/ros/test_parameters.py --update``; the test holds the table to them).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field, fields
from typing import Any, cast

from hybridnav.control import nonconvex2d, unicycle
from hybridnav.control.keys import SAFETY_MARGIN, Key
from hybridnav.errors import ParameterError
from hybridnav.ros.messages import BELOW_RANGE_MIN

__all__ = [
    "CONTROLLER_PARAMETERS",
    "CONTROLLER_TYPE",
    "KEYS_NOT_TAKEN",
    "NavigatorSettings",
    "NodeParameter",
    "markdown_table",
    "node_parameters",
]

CONTROLLER_TYPE = "hybrid_nonconvex_2d"
"""The controller the node runs: chapter 4 from a LiDAR (the thesis's Turtlebot3 run)."""

ParameterValue = bool | int | float | str
"""What a ROS parameter of the node holds (its default's type is its type)."""


@dataclass(frozen=True)
class NodeParameter:
    """One ROS parameter of the node: its name, default (whose type is the parameter's)
    and ``ros2 param describe`` text."""

    name: str
    default: ParameterValue
    description: str
    key: str = ""
    """The controller key the parameter sets (``safety_margin`` for ``rs``); "" for the
    robot's radius and the node's own settings."""
    zero_derives: bool = False
    """0 stands for the key's default rule (γ = (α − ra)/2, γs = γ/2): the key is then not
    given, and the family derives it."""


_ROS_TYPES: dict[str, type] = {
    "positive": float,
    "nonnegative": float,
    "count": int,
    "flag": bool,
}


def _ros_type(k: Key) -> type:
    """The ROS parameter type of a key of kind ``k.kind`` (a choice: its choices')."""
    if k.kind == "choice":
        return type(k.choices[0])
    if k.kind not in _ROS_TYPES:
        raise ValueError(f"key {k.name}: a {k.kind} key is no ROS parameter of the node")
    return _ROS_TYPES[k.kind]


def key_description(k: Key, *, zero_derives: bool = False, note: str = "") -> str:
    """The ``ros2 param describe`` text of a key: symbol, meaning, unit, rule (and the
    default rule that 0 stands for, and the node's note)."""
    head = f"{k.symbol}: {k.meaning}" if k.meaning else k.symbol
    if k.unit:
        head += f" ({k.unit})"
    parts = [head, k.rule]
    if zero_derives:
        parts.append(f"0: {k.default}")
    if note:
        parts.append(note)
    return "; ".join(parts)


def from_key(
    keys: Sequence[Key],
    key: str,
    default: ParameterValue,
    *,
    name: str | None = None,
    zero_derives: bool = False,
    note: str = "",
) -> NodeParameter:
    """The node parameter of the declared key ``key`` of ``keys`` (ROS name ``name``,
    else the key's), with the node's default (of the key's type)."""
    k = next((k for k in keys if k.name == key), None)
    if k is None:
        raise ValueError(f"no key {key!r} is declared")
    want = _ros_type(k)
    if type(default) is not want:
        raise ValueError(
            f"parameter {name or key}: default {default!r} is not a {want.__name__}, the "
            "key's type"
        )
    return NodeParameter(
        name or key,
        default,
        key_description(k, zero_derives=zero_derives, note=note),
        key=key,
        zero_derives=zero_derives,
    )


_NO_MAP = "without a map the node checks"

CHAPTER4_PARAMETERS: tuple[NodeParameter, ...] = (
    NodeParameter(
        "r",
        unicycle.TURTLEBOT3_BURGER_RADIUS,
        "r: the robot's radius (m), the scenario's robot.radius; ≥ 0 (the Turtlebot3 "
        "Burger's footprint)",
    ),
    from_key(nonconvex2d.KEYS, SAFETY_MARGIN, 0.03, name="rs"),
    from_key(
        nonconvex2d.KEYS,
        "alpha",
        0.3,
        note=f"{_NO_MAP} α > ra only (`hybridnav check` gives the admissible α of a map)",
    ),
    from_key(nonconvex2d.KEYS, "gamma", 0.16, zero_derives=True),
    from_key(
        nonconvex2d.KEYS,
        "gamma_s",
        0.12,
        zero_derives=True,
        note="the node takes no `beta`: Algorithm 4's β is ra + γs",
    ),
    from_key(
        nonconvex2d.KEYS,
        "epsilon",
        0.12,
        note=f"{_NO_MAP} ε < ra only (Lemma 4.5: ε_h < ra in every world; `hybridnav check` "
        "gives ε_h of a map)",
    ),
    from_key(nonconvex2d.KEYS, "delta", 0.05, note=f"{_NO_MAP} δ > 0 only"),
    from_key(nonconvex2d.KEYS, "kappa_s", 1.0),
    from_key(nonconvex2d.KEYS, "kappa_r", 1.0),
    from_key(nonconvex2d.KEYS, "direction", 1),
)
"""The robot's radius and the chapter-4 keys the node takes, with the node's defaults:
the Turtlebot3 Burger run of §4.7.1 (rs = 0.03, α = 0.3, gains 1) with the layers and ε
of the shipped ``fig4-20`` scenario (NavigatorSettings)."""

KEYS_NOT_TAKEN: Mapping[str, str] = {
    "beta": "γs sets the same landing layer (β = ra + γs)",
    "require_assumption_4_2": "a rule of the map, which the node has not; from a scan the "
    "virtual ring of §4.6.2 keeps the projection unique",
    "band_exit": "the family's default for a LiDAR, `alpha` (Algorithm 4)",
    "dwell_time": "a setting of the simulations' solver; the node jumps at most once a scan",
    "max_jumps": "a bound that ends a simulated run; the node runs until it is stopped",
}
"""The chapter-4 keys that are no parameter of the node, and why (a test holds every key
of :data:`hybridnav.control.nonconvex2d.KEYS` to be a parameter or listed here)."""

_UNICYCLE_DEFAULTS = unicycle.UnicycleParams()

UNICYCLE_PARAMETERS: tuple[NodeParameter, ...] = tuple(
    from_key(unicycle.KEYS, k.name, getattr(_UNICYCLE_DEFAULTS, k.name)) for k in unicycle.KEYS
)
"""The velocity mapping's keys (4.47)–(4.48), with UnicycleParams' defaults (the Burger's
limits, the thesis's gains)."""

CONTROLLER_PARAMETERS: tuple[NodeParameter, ...] = CHAPTER4_PARAMETERS + UNICYCLE_PARAMETERS
"""Every controller parameter of the node, in the order the node declares them."""

_NODE_NAMES = {SAFETY_MARGIN: "rs", "robot.radius": "r"}
"""The family's names of the two parameters the node names otherwise."""


def _setting(default: ParameterValue, description: str) -> Any:
    """A field of :class:`NavigatorSettings`: a node setting with its default and its
    ``ros2 param describe`` text."""
    return field(default=default, metadata={"description": description})


def _controller_defaults() -> dict[str, ParameterValue]:
    return {p.name: p.default for p in CONTROLLER_PARAMETERS}


@dataclass(frozen=True)
class NavigatorSettings:
    """The node's ROS parameters: the controller's values by parameter name
    (``controller``, see :data:`CONTROLLER_PARAMETERS`) and the node's own settings.

    Defaults: the Turtlebot3 Burger run of §4.7.1 (rs = 0.03, α = 0.3, gains 1, 5 Hz) with
    the two changes of the shipped ``fig4-20`` scenario: ε = 0.12, because Lemma 4.5
    bounds ε by ε_h = √(d(0, O^M)² − ra²) − (d(0, O^M) − ra) < ra = 0.135 whatever the
    world (the thesis's 0.15 is never admissible), and the layers γ = 0.16, γs = 0.12,
    which the unicycle's turn at 5 Hz needs (γ = (α − ra)/2 fails the check).
    ``control_rate`` is the LiDAR's rate (Hz) the band is checked for
    (:func:`~hybridnav.control.unicycle.unicycle_check`: the landing overshoot of a
    unicycle at that rate must stay within rs).  ``max_invalid_fraction`` is a global
    cap; the controller's own rule on invalid beams is :class:`~hybridnav.ros.navigator.
    ScanRules`' widest invalid sector.  ``scan_frame`` is the LiDAR's, assumed at the
    robot's centre with its zero bearing along the heading; ``cmd_vel_stamped`` is
    Turtlebot3's ``enable_stamped_cmd_vel`` (Nav2's default from Jazzy on).

    Build it with :meth:`from_mapping` (parameter name → value); :meth:`as_dict` gives
    the mapping back.
    """

    controller: Mapping[str, ParameterValue] = field(default_factory=_controller_defaults)
    """The values of :data:`CONTROLLER_PARAMETERS`, by parameter name."""
    smoothing_beams: int = _setting(
        1, "odd moving-median window on the ranges (5 for a noisy LiDAR)"
    )
    control_rate: float = _setting(
        5.0, "the LiDAR's rate (Hz) the unicycle's band is checked for; Burger 5"
    )
    goal_x: float = _setting(0.0, "goal x in odom_frame (m); settable at run time")
    goal_y: float = _setting(0.0, "goal y in odom_frame (m); settable at run time")
    goal_tolerance: float = _setting(0.05, "stop within this distance of the goal (m)")
    scan_timeout: float = _setting(
        0.5, "stop when no usable scan for this long (s); older scans are refused"
    )
    odom_timeout: float = _setting(0.5, "stop when no odometry for this long (s)")
    max_invalid_fraction: float = _setting(
        0.5,
        "global cap: refuse a scan with a larger fraction of NaN beams (the controller's "
        "rule is the widest invalid sector, derived from r, rs, gamma)",
    )
    max_future_stamp: float = _setting(
        0.1,
        "refuse scans and odometry stamped more than this ahead of the node's clock (s); "
        "in [0, scan_timeout)",
    )
    below_range_min: str = _setting(
        "obstacle",
        "a finite range below range_min is an 'obstacle' at range_min (default) or "
        "'invalid' (NaN; drivers that write 0 for no echo); -inf is always an obstacle at "
        "range_min",
    )
    history: float = _setting(
        2.0, "seconds of odometry kept to pair scans with poses (≥ scan_timeout)"
    )
    watchdog_rate: float = _setting(10.0, "rate (Hz) of the stale-input check")
    odom_frame: str = _setting("odom", "frame of odometry and goals")
    scan_frame: str = _setting(
        "base_scan", "frame of the scans (the LiDAR at the robot's centre, zero bearing ahead)"
    )
    base_frame: str = _setting("base_link", "the robot's frame (header of a stamped command)")
    cmd_vel_stamped: bool = _setting(
        False, "publish geometry_msgs/TwistStamped on cmd_vel instead of Twist"
    )
    mcap_file: str = _setting(
        "", "record the run to this MCAP file ('' = no log; the 'log' extra)"
    )

    @classmethod
    def from_mapping(cls, values: Mapping[str, Any]) -> NavigatorSettings:
        """Settings from a name → value mapping, the rest at their defaults
        (ParameterError naming the key for an unknown name or a value of the wrong type;
        an integer is taken for a float)."""
        declared = {p.name: p for p in node_parameters()}
        unknown = set(values) - set(declared)
        if unknown:
            raise ParameterError(
                sorted(unknown)[0], f"unknown parameter; known: {sorted(declared)}"
            )
        typed: dict[str, Any] = {}
        for key, v in values.items():
            want = type(declared[key].default)
            if want is float and isinstance(v, int) and not isinstance(v, bool):
                v = float(v)
            if type(v) is not want:
                raise ParameterError(
                    key, f"must be of type {want.__name__}, got {v!r} ({type(v).__name__})"
                )
            typed[key] = v
        controller = {p.name: typed.pop(p.name, p.default) for p in CONTROLLER_PARAMETERS}
        return cls(controller=controller, **typed)

    def as_dict(self) -> dict[str, Any]:
        """Every parameter's value by name, in the node's order."""
        return {
            p.name: self.controller[p.name] if p.name in self.controller else getattr(self, p.name)
            for p in node_parameters()
        }

    def controller_params(self) -> nonconvex2d.Nonconvex2DParams:
        """The chapter-4 parameters by the family's map-free rules
        (:func:`~hybridnav.control.nonconvex2d.params_from_keys`), with the family's
        defaults for a LiDAR (``band_exit: alpha``, Algorithm 4); ParameterError names
        the node's parameter."""
        from hybridnav.control.registry import family

        c = self.controller
        given = {
            p.key: c[p.name]
            for p in CHAPTER4_PARAMETERS
            if p.key and p.key != SAFETY_MARGIN and not (p.zero_derives and c[p.name] == 0)
        }
        overrides = family(CONTROLLER_TYPE).overrides_for(given, "lidar")
        try:
            return nonconvex2d.params_from_keys(
                _number("r", c["r"]), _number("rs", c["rs"]), overrides
            )
        except ParameterError as e:
            raise ParameterError(_NODE_NAMES.get(e.key, e.key), e.rule) from None

    def unicycle_params(self) -> unicycle.UnicycleParams:
        """The velocity mapping's parameters (ParameterError names the key)."""
        values: dict[str, Any] = {p.key: self.controller[p.name] for p in UNICYCLE_PARAMETERS}
        return unicycle.UnicycleParams(**values)

    def check(self) -> None:
        """Check the settings that are not the controller's (ParameterError)."""
        for key in ("goal_x", "goal_y"):
            if not math.isfinite(getattr(self, key)):
                raise ParameterError(key, f"must be finite, got {getattr(self, key)!r}")
        for key in ("goal_tolerance", "scan_timeout", "odom_timeout", "history", "watchdog_rate",
                    "control_rate"):
            v = getattr(self, key)
            if not (math.isfinite(v) and v > 0.0):
                raise ParameterError(key, f"must be a finite number > 0, got {v!r}")
        if not 0.0 <= self.max_invalid_fraction <= 1.0:
            raise ParameterError(
                "max_invalid_fraction", f"must lie in [0, 1], got {self.max_invalid_fraction!r}"
            )
        f = self.max_future_stamp
        if not (math.isfinite(f) and 0.0 <= f < self.scan_timeout):
            raise ParameterError(
                "max_future_stamp",
                f"must lie in [0, scan_timeout = {self.scan_timeout:g}) s, got {f!r}",
            )
        if self.below_range_min not in BELOW_RANGE_MIN:
            raise ParameterError(
                "below_range_min",
                f"must be one of {', '.join(BELOW_RANGE_MIN)}, got {self.below_range_min!r}",
            )
        if self.history < self.scan_timeout:
            raise ParameterError(
                "history", f"must be at least scan_timeout = {self.scan_timeout:g} s"
            )


def _number(name: str, value: Any) -> float:
    """A parameter that must be a number (the family then checks its range)."""
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise ParameterError(name, f"must be a number, got {value!r}")
    return float(value)


def node_parameters() -> tuple[NodeParameter, ...]:
    """Every ROS parameter of the node, in the order it declares them: the controller's
    (:data:`CONTROLLER_PARAMETERS`), then the node's settings (NavigatorSettings' fields)."""
    own = tuple(
        NodeParameter(f.name, cast(ParameterValue, f.default), f.metadata["description"])
        for f in fields(NavigatorSettings)
        if f.name != "controller"
    )
    return CONTROLLER_PARAMETERS + own


def _cell(value: ParameterValue) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, str):
        return f"`{value}`" if value else '""'
    return repr(value)


def markdown_table() -> str:
    """The parameter table of docs/ros2.md."""
    lines = ["| parameter | default | meaning (thesis) |", "|---|---|---|"]
    for p in node_parameters():
        meaning = p.description.replace("|", "\\|")
        lines.append(f"| `{p.name}` | {_cell(p.default)} | {meaning} |")
    return "\n".join(lines)
