"""spheredrive: friction rollers driving a sphere — forward kinematics with slip, slip-aware
drive, and arrangement design (ball holders, ballbots).

The same library as the ``spheredrive`` command line, with the same names as its problem files
(docs/problem-files.md) and JSON documents (docs/json.md). Units are SI, angles in degrees
(docs/conventions.md). Every computation releases the GIL.

The model: contact i touches the sphere of radius r at q_i = r q̂_i with

    q̂ = [cos θ2 cos θ1, cos θ2 sin θ1, sin θ2]          (θ1 azimuth, θ2 elevation)
    X = [−sin θ1, cos θ1, 0],  Y = [−sin θ2 cos θ1, −sin θ2 sin θ1, cos θ2]
    η = X cos ψ + Y sin ψ      (roller axis, ψ tilt),   e = q̂ × η   (surface direction)

A roller at peripheral speed v_i slips by ζ_i = ω × r q̂_i − v_i e_i. Under the least-squares
(viscous, the paper's) law the sphere turns at ω = argmin Σ c_i ‖Π_i ζ_i‖², which is ω = K v
with K = −r G⁺ [c_1 η_1 … c_N η_N], G = Σ c_i r² (η_i η_iᵀ + e_i e_iᵀ) (omni: η_i η_iᵀ only).
"""

from os import PathLike
from typing import Any, Dict, Iterator, List, Literal, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

__version__: str

ArrayLike = npt.ArrayLike
FloatArray = npt.NDArray[np.float64]
Kind = Literal["roller", "omni", "support"]

class ProblemError(ValueError):
    """A bad problem file: the same error, at the same place, as the command line's.

    ``str(e)`` is the one-line message (the command line prints ``FILE:LINE:COLUMN: message``).
    """

    line: int
    """1-based line."""
    column: int
    """1-based column."""
    field: Optional[str]
    """The dotted path of the field the message is about, e.g. ``layout.rollers[0].elevation``
    (for an unknown key, the key as written); ``None`` when it is about no one field."""

class Problem:
    """A validated problem file: model, command set, and layouts (``layout:`` or
    ``candidates:``) or a design (``design:``)."""

    @staticmethod
    def from_file(path: Union[str, PathLike[str]]) -> "Problem":
        """Reads and validates a problem file (YAML). Raises ``ProblemError`` for a bad file
        (also for bytes that are not UTF-8), ``OSError`` when it cannot be read."""
    @staticmethod
    def from_yaml(text: str) -> "Problem":
        """Parses and validates the text of a problem file. Raises ``ProblemError``."""
    @property
    def name(self) -> str:
        """The file's ``name``."""
    @property
    def layouts(self) -> "Layouts":
        """The file's layouts by name, in file order (empty for a design-only file);
        ``layouts["IV"]`` or by position, ``layouts[3]``."""
    @property
    def command_count(self) -> int:
        """Number of commands of the file's command set."""
    def simulate(self) -> Dict[str, Any]:
        """Forward kinematics of every layout over the file's commands under its model: the
        ``spheredrive simulate --json`` document as a dict (``{"candidates": [...]}`` for a
        ``candidates:`` file).

        ``commands`` is a dict of NumPy arrays over the n commands (N contacts):
        ``omega`` (n, 3) rad/s; ``velocity`` (n, 2) = r (ω_y, −ω_x) m/s; ``speed`` (n,);
        ``direction`` (n,) degrees, NaN where the JSON has null; ``roller_speeds`` (n, N);
        ``slip`` (n, N, 3) = Π_i ζ_i, ζ_i = ω × r q̂_i − v_i e_i; ``slip_speed`` (n, N) = ‖Π_i ζ_i‖;
        for wanted motions ``heading`` (n,) and ``wanted_omega`` (n, 3);
        under ``coulomb`` and ``creep`` ``friction_force`` (n, N, 3) and ``sticking`` (n, N) bool;
        under the ``exact`` drive ``feasible`` (n,) bool and, when a command is infeasible,
        ``reason`` (list of str or None). A column is present when any command has the field.
        Everything else is as in the JSON (dicts, lists, floats, ints, None).

        Raises ``ValueError`` for a design-only file.
        """
    def inverse(self) -> Dict[str, Any]:
        """``simulate()`` under the ``exact`` drive whatever the file says (``spheredrive inverse
        --json``): the roller speeds whose equilibrium is the wanted rotation ω_d, under least
        squares v_i = −r⟨η_i, (I + D⁺E) ω_d⟩ with D = Σ c_i η_i η_iᵀ, E = Σ c_i e_i e_iᵀ, and
        ``feasible`` per command. Raises ``ValueError`` for ``commands.roller_speeds``."""
    def optimize(
        self, seed: Optional[int] = None, progress: bool = False, sweep: Optional[str] = None
    ) -> Dict[str, Any]:
        """Runs the file's ``design:`` search (``spheredrive optimize --json``): particle swarm
        and Nelder-Mead over the free angles, minimising the objective under the constraints.
        ``seed`` overrides ``design.solver.seed`` (same seed, same result but ``elapsed_s``);
        ``progress`` writes the evaluation count to ``sys.stderr``. Without a feasible layout
        the closest one is returned with ``feasible`` False. Raises ``ValueError`` without a
        ``design:`` section.

        ``sweep="NAME=FROM:TO:STEP"`` (e.g. ``"holding.min=25:50:5"``; NAME one of
        ``holding.min``, ``holding.max``, ``min_separation``, ``min_transmission``) re-solves
        for each value instead, each point also started from its neighbours' optima, and
        returns the ``optimize --sweep --json`` document (``points``, ``warnings``). Raises
        ``ValueError`` for a bad specification."""

    def tolerance(self, samples: int = 1000, seed: int = 1, progress: bool = False) -> Dict[str, Any]:
        """The tolerance analysis of every layout under its ``tolerances:`` box (``spheredrive
        tolerance --json``): the nominal summary, the spread of the slip over ``samples``
        seeded deviation samples (mean, p50, p95, p99, max), the worst case over the box with
        its deviations, and the sensitivities ∂(peak slip)/∂x ranked by |∂P/∂x| × tolerance.
        The same ``seed`` gives the same document (but ``elapsed_s``). Raises ``ValueError``
        without layouts or tolerances."""

class Layouts:
    """A problem file's layouts by name, in file order: a read-only mapping whose values can
    also be taken by position (``layouts[0]``, ``layouts[-1]``); iterates over the names."""

    def __len__(self) -> int: ...
    def __getitem__(self, key: Union[str, int]) -> "Layout": ...
    def __contains__(self, key: object) -> bool: ...
    def __iter__(self) -> Iterator[str]: ...
    def keys(self) -> List[str]: ...
    def values(self) -> List["Layout"]: ...
    def items(self) -> List[Tuple[str, "Layout"]]: ...

class Layout:
    """A sphere of radius r (m) and its contacts, angles in degrees.

    ``rollers`` are dicts with the keys of a problem file's ``layout.rollers[]``: ``azimuth``
    θ1, ``elevation`` θ2 (the holding angle, in [-90, 90]), and optionally ``tilt`` ψ (0),
    ``kind`` (``"roller"``: friction along e_i and η_i; ``"omni"``: along e_i only;
    ``"support"``: none) and ``weight`` c_i = μ_i N_i (≥ 0, default 1).
    """

    def __init__(self, radius: float, rollers: Sequence[Dict[str, Any]]) -> None: ...
    @staticmethod
    def symmetric(
        radius: float,
        count: int,
        azimuth: float,
        elevation: float,
        tilt: float = 0.0,
        kind: Kind = "roller",
        weight: float = 1.0,
    ) -> "Layout":
        """N-fold rotational symmetry (``symmetric:``): ``count`` contacts at azimuths
        θ1 + 360°·j/N, j = 0..N, every other angle shared."""
    @property
    def radius(self) -> float:
        """Sphere radius r (m)."""
    @property
    def rollers(self) -> List[Dict[str, Any]]:
        """The contacts as dicts (``kind``, ``azimuth``, ``elevation``, ``tilt`` in degrees,
        ``weight``), in the order of the roller speeds, as in the JSON ``layout.rollers``."""
    def __len__(self) -> int: ...

class Kinematics:
    """A layout prepared for the least-squares slip law: the layout matrix K of
    ω = argmin Σ c_i ‖Π_i ζ_i‖² = K v, K = −r G⁺ [c_i η_i], and batched forward and inverse
    kinematics, vectorised in Rust over rows (no Python loop)."""

    def __init__(self, layout: Layout) -> None: ...
    @property
    def radius(self) -> float:
        """Sphere radius r (m)."""
    def matrix(self) -> FloatArray:
        """K as a (3, N) array: column i is the ω (rad/s) of unit speed of roller i; ω = K v."""
    def undetermined_directions(self) -> FloatArray:
        """Unit directions of ω that no contact's friction determines, (k, 3), k = 0 for a
        regular layout; ω = K v is the minimum-norm solution along them."""
    def forward(
        self, v: ArrayLike, out: Optional[Tuple[FloatArray, FloatArray]] = None
    ) -> Tuple[FloatArray, FloatArray]:
        """Forward kinematics for roller speeds ``v`` (m/s), shape (N,) or (n, N): returns
        ``(omega, slip)`` with ω = K v, shape (3,) or (n, 3), and the slips Π_i ζ_i,
        ζ_i = ω × r q̂_i − v_i e_i, shape (N, 3) or (n, N, 3). ``out=(omega, slip)``: two
        C-contiguous float64 arrays of those shapes to write into (and return) instead of
        allocating new ones, e.g. in a control loop."""
    def exact_speeds(self, omega: ArrayLike) -> FloatArray:
        """The slip-aware inverse under least squares: v_i = −r⟨η_i, (I + D⁺E) ω_d⟩, the speeds
        with K v = ω_d and the least Σ c_i ‖Π_i ζ_i‖² (for ω_d in the range of K).
        ``omega`` (3,) or (n, 3) rad/s; returns (N,) or (n, N) m/s."""
    def tangent_speeds(self, omega: ArrayLike) -> FloatArray:
        """The tangent drive (the paper's inputs): v_i = −r⟨η_i, ω_d⟩. Shapes as in
        ``exact_speeds``."""
    def __len__(self) -> int: ...

def export_mjcf(
    problem: Problem,
    command: int = 0,
    candidate: Optional[str] = None,
    regime: Literal["dry", "viscous"] = "dry",
    speed_scale: float = 1.0,
) -> str:
    """A MuJoCo model (MJCF XML) of the problem's layout (``candidate`` by name, else the first)
    driven at the roller speeds of command ``command`` (0-based) times ``speed_scale``, for
    ``mujoco.MjModel.from_xml_string``: the sphere on a ball joint, each roller a capsule pressed
    against it by a constant force and spun by a velocity actuator. ``regime`` ``"dry"``: hard
    contacts, close to Coulomb friction; ``"viscous"``: MuJoCo's default soft contacts, close to
    least squares. The same document as ``spheredrive export mjcf``. Raises ``IndexError`` for
    a command past the end, ``ValueError`` for an unknown candidate or regime or an omniwheel."""
