"""Type stubs of the native module cdpr._cdpr (use the package `cdpr`). SI units: m, rad, s, N."""
from typing import Any, Sequence, Union, overload

import numpy as np
import numpy.typing as npt

ArrayLike6 = Union[Sequence[float], npt.NDArray[np.float64]]
# One pose (6,) or a batch of poses over a leading axis (k, 6).
Poses = Union[Sequence[float], Sequence[Sequence[float]], npt.NDArray[np.float64]]
Array = npt.NDArray[np.float64]

__version__: str  # the CMake project version, as `cdpr --version`

class InputError(ValueError):
    """Bad input (file, field, value, expectation): the CLI's one-line message."""

class InputTypeError(InputError, TypeError):
    """A value of the wrong type (a string, a complex number, a bool where a number belongs)."""

class Robot:
    name: str
    num_cables: int
    mass: float  # kg
    gravity: float  # m/s²
    tension_min: Array  # N, (m,)
    tension_max: Array  # N, (m,)
    anchors: Array  # drawing points, world frame, m, (m, 3): one row per cable, as in the file
    attachments: Array  # attachment points, platform frame, m, (m, 3)
    def inspect(self, pose: ArrayLike6) -> dict:
        """`cdpr inspect` at pose [x y z roll pitch yaw] (m, rad); arrays as numpy arrays."""
    def inspect_json(self, pose: ArrayLike6) -> str: ...
    def lengths(self, pose: Poses) -> Array:
        """Cable lengths, m, (m,); of a (k, 6) batch of poses, (k, m)."""
    def unit_vectors(self, pose: Poses) -> Array:
        """Attachment → drawing point unit vectors, world frame, (3, m) (the top of W); batch (k, 3, m)."""
    def wrench_matrix(self, pose: Poses) -> Array:
        """W(x), (6, m): the platform wrench of tensions τ is W·τ (N, N·m); batch (k, 6, m)."""
    def mass_matrix(self, pose: Poses) -> Array:
        """M(x) about the reference point, world frame, (6, 6); batch (k, 6, 6)."""
    def coriolis_matrix(self, pose: ArrayLike6, twist: ArrayLike6) -> Array:
        """C(x, ẋ), (6, 6); twist [ṗ; ω] in m/s, rad/s."""
    def coriolis_wrench(self, pose: ArrayLike6, twist: ArrayLike6) -> Array:
        """C(x, ẋ)·ẋ, N and N·m, (6,)."""
    def gravity_wrench(self, pose: Poses) -> Array:
        """g(x), N and N·m, (6,); batch (k, 6)."""
    def static_tensions(self, pose: ArrayLike6) -> tuple[Array, str]:
        """Tensions (N, (m,)) holding the platform at rest, and the distributor's case."""

class Scenario:
    path: str
    robot_path: str
    robot: Robot
    controllers: list[str]
    has_plant: bool
    control_period: float  # s
    duration: float  # s, editable (at most 1e6 control samples, as in a file)
    substeps: int  # editable, 1 to 1000000
    start: Array  # pose, editable
    goal: Array  # pose, editable
    hold: float  # s, editable
    mpc_horizon: int | None  # editable when the scenario has an MPC, within the file's limits
    def copy(self) -> Scenario: ...

class State:
    """Measured state: pose [x y z roll pitch yaw] (m, rad), twist [ṗ; ω] (m/s, rad/s)."""
    def __init__(self, pose: ArrayLike6, twist: ArrayLike6 = ...) -> None: ...
    pose: Array
    twist: Array
    cable_length_changes: Array  # m, empty without winches
    cable_length_change_rates: Array  # m/s

class Trajectory:
    duration: float  # s
    def sample(self, t: float) -> dict:
        """{'pose', 'velocity', 'acceleration'} at t (s)."""

class Controller:
    name: str
    control_period: float  # s
    diagnostics: dict
    def reset(self, t0: float, state: State, reference: Trajectory) -> None: ...
    def step(self, t: float, state: State, reference: Trajectory) -> Array:
        """Tensions (N, (m,)) to hold over [t, t + T)."""

class Plant:
    pose: Array  # true pose, m and rad
    twist: Array  # true twist, m/s and rad/s
    cable_tensions: Array  # N at the platform (elastic cables), else empty
    control_period: float  # s
    substeps: int
    def reset(self) -> State:
        """At rest at the trajectory's start; the first measured state."""
    def measure(self, t: float) -> State:
        """The state the controller gets at tick t (s); once per tick."""
    def advance(self, t: float, tensions: ArrayLike6) -> None:
        """Holds the tension command (N, (m,)) over [t, t + T)."""

def load_robot(path: str) -> Robot: ...
def parse_robot(text: str, name: str = ...) -> Robot: ...
def load_scenario(path: str) -> Scenario: ...
def parse_scenario(text: str, name: str = ..., base_dir: str = ...) -> Scenario: ...
def make_trajectory(scenario: Scenario) -> Trajectory: ...
def make_controller(scenario: Scenario, name: str) -> Controller: ...
def make_plant(scenario: Scenario) -> Plant: ...
def run_scenario(scenario: Scenario, controller: str) -> tuple[str, str]: ...
def preflight(scenario: Scenario) -> dict:
    """{'refused', 'refusal', 'warnings', 'summary'}: the pre-flight check of every entry point."""
@overload
def plausibility_warnings(scenario: Scenario) -> list[tuple[str, str]]: ...
@overload
def plausibility_warnings(robot: Robot, file: str) -> list[tuple[str, str]]: ...
def controller_names() -> list[str]: ...

def capacity_margin(robot: Robot, pose: npt.ArrayLike, moment_length: float = 1.0,
                    external_wrench_min: npt.ArrayLike | None = None,
                    external_wrench_max: npt.ArrayLike | None = None) -> dict[str, Any]:
    """Capacity margin (N) at a pose (hyperplane shifting), as `cdpr workspace`: keys
    capacity_margin, feasible, facets, nearest_facet_cables (1-based)."""
def workspace(robot: Robot, box: npt.ArrayLike, step: float,
              orientation: npt.ArrayLike | None = None, threads: int = 0) -> dict[str, Any]:
    """The workspace grid of `cdpr workspace`: pose (n, 6), feasible, capacity_margin (N),
    min_static_tension, max_static_tension (N) in workspace.csv's order; poses, feasible_count,
    volume (m^3)."""
def forward_kinematics(robot: Robot, lengths: npt.ArrayLike,
                       guess: npt.ArrayLike | None = None) -> dict[str, Any]:
    """The pose from measured cable lengths (m), as `cdpr fk`: pose (6,), residual (m),
    converged, iterations, covariance (6, 6) per 1 m^2 of length variance, status,
    condition_number, residuals (m,)."""
def import_caspr(bodies: str, cables: str, cable_set: str = "",
                 tension_min: float | None = None) -> tuple[Robot, list[str]]:
    """(robot, warnings) from a CASPR model (BODIES.xml, CABLES.xml), as `cdpr import caspr`."""
def catenary(anchor: npt.ArrayLike, attachment: npt.ArrayLike, unstrained_length: float,
             mass_per_length: float, stiffness: float, gravity: float = 9.81) -> dict[str, Any]:
    """One sagging cable, Irvine's elastic catenary (m, kg/m, N; stiffness inf: inextensible):
    force_on_attachment, force_on_anchor (3-vectors, N, world frame, z up), tension_attachment,
    tension_anchor (N), sag (m, the largest distance from the chord), horizontal_force (N),
    status ("converged" or "slack"), iterations. ValueError for an inextensible cable shorter
    than its chord."""
