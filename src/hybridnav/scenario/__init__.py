"""The scenario file format of INTERFACE.md: YAML in, a checked :class:`Scenario` out.

A scenario file is validated here, once, at the edge: everything past
:func:`load_scenario` works with plain, already-checked values.  Validation runs in
stages, and the first violation found is raised as a
:class:`~hybridnav.errors.ScenarioError` naming the file, the dotted key
(``obstacles[2].disk.radius``, ``robot.starts[1]``, ``controller.gamma``) and the rule
(:mod:`.messages`):

1. YAML syntax (with line and column) and duplicate keys, read as YAML 1.2 reads
   numbers (``1e-3`` is a number, ``1:30`` is not), the file's size, nesting depth and
   number of values bounded (:mod:`.yaml_io`: :data:`MAX_FILE_CHARS`,
   :data:`MAX_DEPTH`, :data:`MAX_NODES`);
2. the schema (:mod:`.model`: pydantic models with ``extra="forbid"`` and strict
   types — a string where a number belongs is refused, so is ``.inf``; each controller
   type's keys generated from its family's declaration);
3. rules between keys (:mod:`.rules`): the dimension and the length of every coordinate
   vector, one shape key per obstacle, ``start`` xor ``starts``, keys that only apply
   to another model, sensor or controller;
4. bounds on magnitudes and work (:mod:`.limits`): every number at most 10⁶, every
   length at least 10⁻⁶ of the world's extent, the integration steps, gains against
   dt, LiDAR beams and rays, the chapter-4 boundary samples;
5. the geometry (:mod:`.build`): each shape is built (a polygon's degeneracy and
   self-crossings are reported in our words, with its vertices' indices), the world is
   translated so the target is the origin, and no start and no target may lie inside
   an obstacle or outside the workspace;
6. the controller's own rules, for every start (:mod:`.load`, ``params_for_start`` of
   the controller's family: Assumption 3.1, the admissible ranges of rs, γ, γs, γa,
   starts in W_ra), then the LiDAR's beam spacing against ra = r + rs
   (:func:`beam_gap_check`).

Every input ends in a :class:`Scenario` (:mod:`.spec`) or a
:class:`~hybridnav.errors.ScenarioError`: no other exception, and no load that does not
end (``tests/test_scenario_fuzz.py``).

Shipped scenarios live in the package (``hybridnav/scenarios/*.yaml``, :mod:`.files`)
and are loaded by name: ``load_scenario("fig3-7")``.
"""

from hybridnav.scenario.files import shipped_yaml_files
from hybridnav.scenario.limits import (
    GAP_PROBABILITY_PER_SCAN,
    MAX_BEAMS,
    MAX_STEPS,
    MEASURED_DROPOUT,
    beam_gap_check,
    dropout_gap_check,
)
from hybridnav.scenario.load import (
    check_scenario,
    checked_scenario,
    list_scenarios,
    load_scenario,
    parameter_error_to_scenario_error,
    parse_scenario,
    shipped_scenario_path,
)
from hybridnav.scenario.messages import dotted
from hybridnav.scenario.model import (
    TOP_LEVEL_KEYS,
    BoxModel,
    ControllerModel,
    DiskModel,
    EllipseModel,
    EllipsoidModel,
    ObstacleModel,
    PolytopeModel,
    RobotModel,
    ScenarioFile,
    SensingModel,
    SimulationModel,
    SphereModel,
    WorkspaceModel,
    controller_key_model,
    controller_keys,
    controller_types,
    unicycle_controllers,
)
from hybridnav.scenario.rules import sensing_key_rules
from hybridnav.scenario.spec import FrozenMapping, Scenario, SensingSpec, SimulationSpec
from hybridnav.scenario.yaml_io import MAX_DEPTH, MAX_FILE_CHARS, MAX_NODES

__all__ = [
    "GAP_PROBABILITY_PER_SCAN",
    "MAX_BEAMS",
    "MAX_DEPTH",
    "MAX_FILE_CHARS",
    "MAX_NODES",
    "MAX_STEPS",
    "MEASURED_DROPOUT",
    "TOP_LEVEL_KEYS",
    "BoxModel",
    "ControllerModel",
    "DiskModel",
    "EllipseModel",
    "EllipsoidModel",
    "FrozenMapping",
    "ObstacleModel",
    "PolytopeModel",
    "RobotModel",
    "Scenario",
    "ScenarioFile",
    "SensingModel",
    "SensingSpec",
    "SimulationModel",
    "SimulationSpec",
    "SphereModel",
    "WorkspaceModel",
    "beam_gap_check",
    "check_scenario",
    "checked_scenario",
    "controller_key_model",
    "controller_keys",
    "controller_types",
    "dotted",
    "dropout_gap_check",
    "list_scenarios",
    "load_scenario",
    "parameter_error_to_scenario_error",
    "parse_scenario",
    "sensing_key_rules",
    "shipped_scenario_path",
    "shipped_yaml_files",
    "unicycle_controllers",
]
