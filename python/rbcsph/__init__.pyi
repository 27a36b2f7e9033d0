"""rbcsph: red blood cells deforming in microvessels, 2D SPH + spring-network membrane.

The same library as the `rbcsph` program: run_case() is `rbcsph run`; Case and Simulation build
and step a case in this process, with the particles as numpy views; rbcsph.membrane is the ring
model alone. SI units throughout (docs/units.md). See docs/python.md.
"""

from os import PathLike
from pathlib import Path
from typing import Any, Callable, Mapping, Optional, Sequence, Union

import numpy as np
import numpy.typing as npt

from . import membrane as membrane

__version__: str
git_commit: str

StrPath = Union[str, PathLike[str]]
#: {"section.key": value} (values as in TOML: numbers, bools, strings) or ["section.key=value"].
Overrides = Union[Mapping[str, Any], Sequence[str], None]

class InputError(ValueError):
    """Bad input (a case file, key, value, override or path): the program's exit-code-2 error,
    with the same one-line message."""

class InstabilityError(RuntimeError):
    """The run left its validity domain (a guard tripped): the program's exit-code-3 error, with
    the same one-line message."""

    #: The guard that tripped, e.g. "density outside its band" (None if unknown).
    check: Optional[str]
    #: The step at which it tripped (None if unknown).
    step: Optional[int]
    #: The stable id of the particle named in the message (None if none).
    particle: Optional[int]

def set_threads(n: int) -> None:
    """OpenMP threads for the following steps and runs (process-wide, as --threads)."""

def threads() -> int:
    """OpenMP threads the next step will use."""

def simd_target() -> str:
    """The SIMD target the vector kernels run on (RBCSPH_SIMD chooses another)."""

def run_case(
    path: Optional[StrPath] = None,
    out: StrPath = ...,
    overrides: Overrides = None,
    threads: int = 0,
    overwrite: bool = False,
    plots: bool = True,
    resume: bool = False,
) -> Optional[dict[str, Any]]:
    """Run a case exactly as `rbcsph run PATH --out OUT [--set k=v ...] [--overwrite] [--threads N]`
    (resume=True: `rbcsph run --resume OUT`): the same run directory, byte for byte apart from
    timings. threads: OpenMP threads (0: leave as is). plots: make the PNG figures (matplotlib).

    Returns summary.json as a dict. Raises InputError (nothing written), InstabilityError (the
    failed state and the last good frame on disk); Ctrl-C writes a checkpoint and raises
    KeyboardInterrupt (continue with resume=True)."""

class Case:
    """A case file read and validated: every key checked, nothing built or written yet."""

    @staticmethod
    def from_file(path: StrPath, overrides: Overrides = None) -> Case:
        """Read a case file with overrides, as `--set` gives them. Raises InputError."""
    @staticmethod
    def from_string(text: str, overrides: Overrides = None, name: str = "<string>") -> Case:
        """Read a case from TOML text; `name` names it in messages. Raises InputError."""
    @property
    def kind(self) -> str:
        """case.kind: "channel" or "cell"."""
    @property
    def description(self) -> str: ...
    def resolved(self) -> dict[str, Any]:
        """Every key with the value used (defaults filled in), as a dict."""
    def resolved_toml(self) -> str:
        """The same as TOML text (config.resolved.toml)."""
    def build(self, threads: int = 0) -> Simulation:
        """Build the scene as `rbcsph run` builds it and initialise it: a Simulation at t = 0.
        Raises InputError (what only the build can tell) or InstabilityError (a given time.dt
        above its stability limit)."""

class Particles:
    """The particles of a Simulation as numpy views of its arrays (no copy), in the current
    order, which changes when the neighbour list is rebuilt: follow a particle by `id`, or
    index_of_id(). x, y, vx, vy, rho are writeable, and a write is seen by the next step; the
    rest is read-only (materials and kinds are cached per list build). A view keeps its
    Simulation alive."""

    #: position along x (m), wrapped into the periodic box
    x: npt.NDArray[np.float64]
    #: position along y (m)
    y: npt.NDArray[np.float64]
    #: velocity (m/s); walls: their prescribed velocity
    vx: npt.NDArray[np.float64]
    vy: npt.NDArray[np.float64]
    #: density (kg/m^3)
    rho: npt.NDArray[np.float64]
    #: pressure (Pa) from the EOS at the last step (read-only)
    p: npt.NDArray[np.float64]
    #: acceleration of the last step (m/s^2, read-only)
    ax: npt.NDArray[np.float64]
    ay: npt.NDArray[np.float64]
    #: mass per unit depth (kg/m, read-only)
    mass: npt.NDArray[np.float64]
    #: reference density and viscosity of the particle's material (read-only)
    rho0: npt.NDArray[np.float64]
    mu: npt.NDArray[np.float64]
    #: 0 plasma, 1 cytoplasm, 2 membrane, 3 wall (read-only)
    phase: npt.NDArray[np.int32]
    #: the cell of a cytoplasm or membrane particle, -1 otherwise (read-only)
    cell: npt.NDArray[np.int32]
    #: stable id 0..N-1 (read-only)
    id: npt.NDArray[np.int64]
    def __len__(self) -> int: ...
    def index_of_id(self) -> npt.NDArray[np.uint32]:
        """A copy of the map from stable id to current index: x[index_of_id()] is x in id order."""

class Simulation:
    """A case built in this process: step it, look at and change its particles, measure its
    cells, write frames and checkpoints."""

    def step(self, n: int = 1) -> None:
        """Advance n time steps. The GIL is released while stepping; Ctrl-C raises
        KeyboardInterrupt between two steps with the state intact. Raises InstabilityError when
        a guard trips, RuntimeError if another thread is stepping this simulation. The cell
        case's own guards (fluid on the wrong side, a self-crossing membrane) are run_case's, at
        each sample: here, look at cells[k]["wrong_side"]."""
    def run(
        self,
        until: float,
        every: Optional[float] = None,
        callback: Optional[Callable[[Simulation], Optional[bool]]] = None,
    ) -> None:
        """Step until simulated time `until` (s, from t = 0: ceil(until/dt) steps in all, as
        time.end counts them), calling callback(sim) every `every` s and at the end; a callback
        that returns False stops there."""
    @property
    def time(self) -> float:
        """Simulated time (s)."""
    @property
    def dt(self) -> float:
        """Time step (s)."""
    @property
    def step_count(self) -> int: ...
    @property
    def neighbour_builds(self) -> int:
        """Neighbour-list builds so far (each one may reorder the particles)."""
    @property
    def particles(self) -> Particles: ...
    @property
    def cells(self) -> list[dict[str, Any]]:
        """Each cell's metrics now, as the columns of cell.csv: centroid, velocity, area,
        perimeter, length, width, inclination, tagged_material_angle, tagged_polar_angle,
        deformation_index, rear_depth, front_depth, symmetry_error, wrong_side,
        cytoplasm_rotation, membrane_rotation; energies (dict, J/m); ring ((n, 2) array,
        unwrapped); first_id, membrane_particles, cytoplasm_particles."""
    @property
    def box(self) -> dict[str, Any]:
        """xlo, xhi, ylo, yhi (m), periodic."""
    @property
    def kind(self) -> str: ...
    @property
    def stable_time_step(self) -> float:
        """The smallest stability limit of the step (s)."""
    def resolved(self) -> dict[str, Any]: ...
    def resolved_toml(self) -> str: ...
    def describe(self) -> str:
        """The build's summary, as `rbcsph run` prints it."""
    def timers(self) -> dict[str, float]:
        """Seconds spent in each phase of the step so far."""
    def write_frame(self, dir: StrPath) -> Path:
        """Write DIR/frames/frame_NNNNNN.vtu (numbered per DIR from 0), listed in DIR/run.pvd."""
    def checkpoint(self, path: StrPath) -> None:
        """Write the whole state, with the resolved case, to a checkpoint file (an existing one
        becomes PATH.prev)."""
    @staticmethod
    def resume(path: StrPath) -> Simulation:
        """A Simulation from a checkpoint() file, or from a run directory of `rbcsph run` /
        run_case (its checkpoint.bin and config.resolved.toml): continues bit for bit."""
