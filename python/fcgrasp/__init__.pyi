"""Type stubs of fcgrasp (the compiled fcgrasp._fcgrasp, re-exported)."""
import os
from typing import Any, Dict, Iterator, List, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

__version__: str

_Path = Union[str, "os.PathLike[str]"]
_Vector3 = Union[Sequence[float], npt.NDArray[np.float64]]
_Float64Rows = npt.NDArray[np.float64]  # N x 3, C or Fortran order
_Indices = npt.NDArray[np.integer[Any]]

class PlanResult:
    """The grasps plan() found, K of them, with n contacts and m cone edges each."""
    contacts: npt.NDArray[np.int64]  # K x n point indices; the last is the nth finger
    edges: npt.NDArray[np.float64]  # K x n x m x 3 edge forces of the linearised cones
    wrenches: npt.NDArray[np.float64]  # K x 6 x (n m) primitive wrenches (section III-B)
    basis_quality: npt.NDArray[np.float64]  # K, eq. 4 quality of the first n-1 fingers' basis
    epsilon: npt.NDArray[np.float64]  # K, exact epsilon with verify=True, NaN otherwise
    test_margin: npt.NDArray[np.float64]  # K, depth of the acceptance
    search_ms: npt.NDArray[np.float64]  # K, wall time of each grasp's search
    normal_tolerance_deg: npt.NDArray[np.float64]  # K, normal error withstood at every contact
    min_mu: npt.NDArray[np.float64]  # K, smallest mu at which the grasp is force closure
    observed: npt.NDArray[np.bool_]  # K x n, each contact seen (not predicted by a completion)
    tests: List[str]  # K, "basis", "cone", "cone-full" or "classic"
    stop_reason: str  # found_all, iteration_limit, time_limit, one_sided_forces, too_few_contacts,
    # no_closing_set
    message: str  # the stop reason as one line
    stats: Dict[str, Union[int, float]]  # iterations, rejections, candidates_tested, elapsed_ms
    one_sided_direction: Optional[npt.NDArray[np.float64]]
    torque_reference: npt.NDArray[np.float64]  # c, shape (3,)
    torque_scale: float  # rho
    palm_pose: npt.NDArray[np.float64]  # with hand=: K x 7, x y z then quaternion x y z w
    hand_joints: npt.NDArray[np.float64]  # with hand=: K x J, Hand.joint_names' order
    pre_grasp_joints: npt.NDArray[np.float64]  # with hand=: K x J, each tip 2 cm back
    finger_contacts: npt.NDArray[np.int64]  # with hand=: K x n, each finger's contact
    hand_summary: str  # with hand=: the hand's tries and misses; "" without
    def __len__(self) -> int: ...

class Hand:
    """A multi-finger hand from its URDF (a path, or the document), for plan(hand=...)."""
    def __init__(self, urdf: str, tips: Optional[List[str]] = None,
                 tip_radii: Optional[List[float]] = None) -> None: ...
    name: str
    root_link: str
    fingers: int
    tips: List[str]
    tip_radii: List[float]
    joint_names: List[str]
    lower: npt.NDArray[np.float64]
    upper: npt.NDArray[np.float64]
    def tip_centres(self, joints: npt.ArrayLike) -> npt.NDArray[np.float64]: ...

class CheckResult:
    """check()'s exact verdicts, one per contact set."""
    force_closure: npt.NDArray[np.bool_]  # K
    epsilon: npt.NDArray[np.float64]  # K, 0 when not force closure
    rank: npt.NDArray[np.int32]  # K, exact rank of each wrench set
    def __len__(self) -> int: ...

class LoadedObject:
    """What load() returns: plan(obj) and check(obj, contacts) take it as it is; it unpacks as
    the tuple (points, normals, report) that load() used to return."""
    points: _Float64Rows  # N x 3
    normals: _Float64Rows  # N x 3, outward unit normals
    report: Dict[str, Any]  # what each front-end step did
    torque_reference: npt.NDArray[np.float64]  # report["torque_reference"], (3,)
    torque_scale: float  # report["torque_scale"]
    normal_error_deg: npt.NDArray[np.float64]  # report["normal_error_deg"], N
    orientation_confidence: npt.NDArray[np.float64]  # report["orientation_confidence"], N
    observed: npt.NDArray[np.bool_]  # report["observed"], N
    table: Optional[npt.NDArray[np.float64]]  # report["table"], (4,) or None
    full_object: Optional[_Float64Rows]  # report["full_object"] with full_object=True, or None
    def __len__(self) -> int: ...
    def __getitem__(self, index: int) -> Any: ...
    def __iter__(self) -> Iterator[Any]: ...

def load(
    path: Union[_Path, Sequence[_Path]],
    *,
    normals: str = "auto",
    orientation: str = "auto",
    viewpoint: Optional[_Vector3] = None,
    normal_k: int = 100,
    normal_radius: float = 0.0,
    keep_outliers: bool = False,
    remove_plane: bool = False,
    plane_distance: float = 0.0,
    cluster: str = "none",
    cluster_near: Optional[_Vector3] = None,
    cluster_tolerance: float = 0.0,
    mesh_samples: int = 0,
    crop_box: Optional[npt.ArrayLike] = None,
    crop_sphere: Optional[Tuple[_Vector3, float]] = None,
    crop_indices: Optional[_Indices] = None,
    flat_fraction: float = 1.0,
    points: int = 3000,
    seed: int = 1,
    threads: int = 0,
    normal_confidence: bool = True,
    noise: float = 0.0,
    complete: str = "default",
    up: Optional[_Vector3] = None,
    table_clearance: float = 0.01,
    full_object: bool = False,
) -> LoadedObject:
    """Read a mesh or point cloud and prepare the planner's points, as `fcgrasp plan FILE` does.

    Returns a LoadedObject (it unpacks as points, normals, report); plan(obj) and check(obj, ...)
    use its report's wrench frame (torque_reference, torque_scale), and plan(obj) narrows each
    contact's cone by report["normal_error_deg"] and report["orientation_confidence"], as the
    tool does.
    complete="default" completes a single view that has a support (remove_plane=True or up)
    and nothing else, as the tool does; report["completion_reason"] says which and why, and
    report["observed"] tells plan() the predicted points, report["stage_ms"] each step's time
    in milliseconds (in the order they ran), report["table"] the removed plane (nx, ny, nz, d)
    or None; full_object=True adds report["full_object"], the object at full resolution,
    for plan(hand=..., obstacles=...). FileNotFoundError for a missing file,
    ValueError for a malformed one or a bad option, RuntimeError for a view that an asked-for
    completion cannot explain or an object too flat to grasp.
    """

def builtin_object(name: str = "sphere") -> Tuple[_Float64Rows, _Float64Rows]:
    """A built-in object ("sphere", "box", "cylinder") as (points, normals)."""

def plan(
    points: Union[_Float64Rows, LoadedObject],
    normals: Optional[_Float64Rows] = None,
    *,
    fingers: int = 4,
    mu: float = 0.5,
    edges: int = 3,
    grasps: int = 1,
    test: str = "basis",
    seed: int = 1,
    threads: int = 1,
    threshold: float = 0.0,
    alpha: float = 0.5,
    nbpoints: int = 100,
    min_distance: float = 0.0,
    max_iterations: int = 1000000,
    time_limit: float = 10.0,
    allow_closing_first: bool = False,
    deepest: bool = False,
    region: Optional[_Indices] = None,
    torque_reference: Optional[_Vector3] = None,
    torque_scale: Optional[float] = None,
    verify: bool = False,
    normal_error_deg: Optional[npt.ArrayLike] = None,
    orientation_confidence: Optional[npt.ArrayLike] = None,
    normal_margin_deg: float = 0.0,
    observed: Optional[npt.ArrayLike] = None,
    max_predicted: int = 2,
    hand: Optional[Hand] = None,
    hand_clearance: float = 0.002,
    table: Optional[npt.ArrayLike] = None,
    obstacles: Optional[_Float64Rows] = None,
) -> PlanResult:
    """Plan n-finger force-closure grasps (section VI; prop. 7's test, eq. 4's quality).

    points, normals: N x 3 arrays, or the object load() returned alone (its report fills the
    frame, normal bounds, observed flags and, with hand=, table and obstacles left None). The
    same seed and options give the same grasps as `fcgrasp plan`, to the bit, whatever
    `threads` is. With hand=, table (nx, ny, nz, d) is a plane no link goes below and
    obstacles (M x 3) the points the links keep clear of (default: points). ValueError on bad
    input.
    """

def check(
    points: Union[_Float64Rows, LoadedObject],
    normals: Optional[Union[_Float64Rows, _Indices]] = None,
    contacts: Optional[_Indices] = None,
    *,
    mu: float = 0.5,
    edges: int = 3,
    torque_reference: Optional[_Vector3] = None,
    torque_scale: Optional[float] = None,
    threads: int = 1,
    epsilon: bool = True,
    exact_epsilon: bool = False,
) -> CheckResult:
    """Exact force-closure verdict and epsilon for each row of a K x n contact array.

    check(points, normals, contacts), or check(obj, contacts) on the object load() returned (in
    its report's wrench frame).
    epsilon is the double-precision minimum over the hull's facets (within about 1e-10 relative
    of the exact one); exact_epsilon=True gives `fcgrasp check`'s exactly rounded minimum.
    """

def epsilon(
    wrenches: npt.NDArray[np.float64], *, threads: int = 1, exact: bool = False
) -> Union[float, npt.NDArray[np.float64]]:
    """Exact Ferrari-Canny epsilon of a 6 x k wrench matrix (a float) or a B x 6 x k batch.

    ValueError names a NaN or infinite entry."""

def is_force_closure(
    wrenches: npt.NDArray[np.float64], *, exact: bool = True, threads: int = 1
) -> Union[bool, npt.NDArray[np.bool_]]:
    """Do the wrenches positively span R^6? A bool for 6 x k, an array for B x 6 x k.

    ValueError names a NaN or infinite entry."""
