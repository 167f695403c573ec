"""Per-tick distances between the arm's capsules and the world (coal; python-fcl for the plan-time objects).

Pairs: every capsule against every obstacle (the table only against bodies
above ``panda_link1``, which stands on it), and the self pairs of
:func:`self_collision_pairs`. Each tick FCL computes the distance of every pair
whose *lower bound* ``L`` is below the influence distance ``d_i``; the bounds
are exact (never above the true distance), so no pair within ``d_i`` is
missed, and every reported distance is FCL's.

The bounds are kept per pair and advanced conservatively, all pairs at once in
numpy. A capsule whose segment end points move by ``da``, ``db`` moves every
one of its points by at most ``m = max(|da|, |db|)`` (the displacement is
affine along the segment), so between two ticks a pair's distance drops by at
most ``m_a + m_b`` (``m = 0`` for an obstacle, which is fixed until the next
scene):

    L_{k+1} = L_k - m_a - m_b,

and after an FCL call ``L = d - 5 mm``: FCL's GJK distances are not exact,
and for capsules run up to 1.4 mm above the true distance (measured on 14,000
random capsule pairs against the exact segment distance; 0.3 mm for
capsule-box), so FCL's value itself is not a lower bound. The same margin is
taken off the numpy bounds. "FCL" below is the pair distance of the per-tick
path, which runs on coal (Pinocchio's fork of FCL, installed with ``pin``):
``coal.distance`` on a capsule and a box costs about 1 us from Python where
python-fcl's costs 2-4 us, plus 2.5 us to set an FCL object's rotation, and
python-fcl's signed distance of overlapping shapes (EPA) takes 75 us. coal's
capsule-capsule distance is exact and its GJK runs to 1e-6; its capsule-box
distances agree with python-fcl's within 0.4 mm (2,000 random pairs, python-fcl's
GJK error), so the 5 mm margin is kept as it was. The obstacles carry their
coal shapes and placements (:class:`~.obstacles.Obstacle`); python-fcl stays
for the exact-mesh sweeps of :mod:`~.swept` and the tests' brute force. A pair whose FCL distance is within 5 mm above
``d_i`` is therefore asked again each tick. When the
obstacle list is refreshed (a new scene), an obstacle of the same id and shape
keeps its pairs' bounds, less how far it moved
(:meth:`~.obstacles.Obstacle.displacement_to`; zero for an obstacle the new
list reuses, see :func:`~.obstacles.scene_obstacles`); when the refreshed list
has the same obstacles in the same order (the common case), the pairs
themselves are kept and only those bounds change. Any other obstacle's pairs
start from cheap exact bounds at the current pose: for an object, the distance from its bounding-sphere
centre to the capsule's axis segment minus both radii
(:func:`~.segments.point_segment_distance_sq`); for the table, the capsule's
lowest point ``min(a_z, b_z) - r`` above its top. Self pairs start from the
distance of the two axis segments minus both radii
(:func:`~.segments.segment_distance`, their exact capsule distance). FCL runs
with signed distance enabled, so penetration gives ``d < 0`` instead of FCL's
default ``-1``.

Each result carries the witness points (base frame, m) and the unit normal
``n`` pointing from the other body to the robot point, ``n = sign(d) (p_r - p_o)
/ |p_r - p_o|`` (the centres' difference when the points coincide). The
per-tick path (:meth:`DistanceField.measure`) fills preallocated arrays
(:class:`WitnessArrays`) with no per-pair objects besides FCL's own result;
:meth:`DistanceField.damper_rows` turns the closest of them into the rows
``J_n = n^T (J_a - J_b)`` the QP uses, all at once from the world-frame joint
Jacobian (:meth:`PandaKinematics.world_jacobian`): for a point ``p`` on the
body of joint ``j``, column ``i <= j`` of ``n^T J_p`` is ``n.v_i + (p x n).w_i``.
:meth:`DistanceField.witnesses` and :meth:`DistanceField.rows` give the same
results as :class:`Witness` and :class:`CollisionRow` objects.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass

import coal
import fcl
import numpy as np

from famhri_rt.collision.obstacles import Obstacle
from famhri_rt.collision.posed import CapsulePoser, PosedCapsules
from famhri_rt.collision.proxies import LinkProxy, srdf_disabled_pairs
from famhri_rt.collision.pose_kernel import PoseKernel, build_pose_function
from famhri_rt.collision.row_kernel import RowKernel
from famhri_rt.collision.segments import point_segment_distance_sq, segment_distance
from famhri_rt.collision.witnesses import WitnessArrays, unit_normals
from famhri_rt.ik.dampers import CollisionRow, DamperRows
from famhri_rt.kinematics.panda import PandaKinematics
from famhri_rt.kinematics.so3 import cross

ON_TABLE = frozenset({"panda_link0", "panda_link1"})
FCL_TOLERANCE = 5e-3  # m: FCL's GJK capsule distances run up to 1.4 mm above the exact ones (module doc)


@dataclass(frozen=True)
class Witness:
    """One pair's signed distance (m), witness points and normal (base frame)."""

    robot: str
    other: str
    distance: float
    p_robot: np.ndarray
    p_other: np.ndarray
    normal: np.ndarray
    robot_frame: int
    other_frame: int | None


def self_collision_pairs(poser: CapsulePoser, posed_ready: PosedCapsules) -> list[tuple[int, int]]:
    """Index pairs not disabled by the SRDF and not already touching at the ready pose."""
    disabled = srdf_disabled_pairs()
    out = []
    for i, j in itertools.combinations(range(len(poser.names)), 2):
        if frozenset((poser.names[i], poser.names[j])) in disabled:
            continue
        if _capsule_distance(posed_ready, i, j) <= 0.0:
            continue
        out.append((i, j))
    return out


def _capsule_distance(pc: PosedCapsules, i: int, j: int) -> float:
    return _fcl_pair(_capsule_object(pc, i), _capsule_object(pc, j))[0]


def _capsule_transform(a: np.ndarray, b: np.ndarray) -> fcl.Transform:
    """FCL capsules are centred with their axis along z: rotate z onto ``b - a``."""
    d = b - a
    L = float(np.linalg.norm(d))
    z = d / L if L > 1e-12 else np.array([0.0, 0.0, 1.0])
    h = np.array([1.0, 0.0, 0.0]) if abs(z[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
    x = cross(h, z)
    x /= math.sqrt(float(x @ x))
    R = np.empty((3, 3))
    R[:, 0], R[:, 1], R[:, 2] = x, cross(z, x), z
    return fcl.Transform(R, 0.5 * (a + b))


def _capsule_object(pc: PosedCapsules, i: int) -> fcl.CollisionObject:
    L = float(np.linalg.norm(pc.b[i] - pc.a[i]))
    return fcl.CollisionObject(fcl.Capsule(float(pc.radius[i]), L), _capsule_transform(pc.a[i], pc.b[i]))


_REQUEST = fcl.DistanceRequest(enable_nearest_points=True, enable_signed_distance=True)


def _fcl_pair(o1: fcl.CollisionObject, o2: fcl.CollisionObject) -> tuple[float, np.ndarray, np.ndarray]:
    res = fcl.DistanceResult()
    d = fcl.distance(o1, o2, _REQUEST, res)
    return float(d), np.asarray(res.nearest_points[0]), np.asarray(res.nearest_points[1])


def capsule_shape(pc: PosedCapsules, i: int) -> tuple[coal.Capsule, coal.Transform3s]:
    """Capsule ``i`` of ``pc`` as a coal shape and pose (FCL's frame: centred, axis along z)."""
    L = float(np.linalg.norm(pc.b[i] - pc.a[i]))
    T = _capsule_transform(pc.a[i], pc.b[i])
    return coal.Capsule(float(pc.radius[i]), L), coal.Transform3s(T.getRotation(), T.getTranslation())


def coal_pair(s1: coal.ShapeBase, T1: coal.Transform3s, s2: coal.ShapeBase,
              T2: coal.Transform3s) -> tuple[float, np.ndarray, np.ndarray]:
    """Signed distance (m) and witness points (base frame) of two coal shapes, as the per-tick path computes them."""
    req, res = coal.DistanceRequest(), coal.DistanceResult()
    req.enable_signed_distance = True
    d = coal.distance(s1, T1, s2, T2, req, res)
    return float(d), res.getNearestPoint1(), res.getNearestPoint2()


@dataclass
class _Pairs:
    """Every pair of one obstacle list and ``exclude``: capsule-object, capsule-table, then self pairs.

    The obstacle pairs come in one block per kept obstacle (objects in list order, then the
    table), ``sizes[b]`` pairs each; ``layout`` (id and geometry per block) is what a refreshed
    list must match for :meth:`DistanceField._refresh_pairs` to keep the blocks."""

    source: list[Obstacle]
    exclude: frozenset[str]
    kept: list[Obstacle]
    layout: list[tuple]
    sizes: list[int]
    robot: np.ndarray  # (n_pairs,) robot capsule of each pair
    other: np.ndarray  # (n_pairs,) other capsule, -1 for an obstacle
    robot_list: list[int]
    other_list: list[int]
    obstacles: list[Obstacle | None]  # the obstacle of each pair (None for a self pair)
    bound: np.ndarray  # (n_pairs,) lower bounds L (m)
    n_obstacle_pairs: int


class DistanceField:
    """Distances of the posed capsules to obstacles and between links, each tick."""

    def __init__(self, kin: PandaKinematics, proxies: tuple[LinkProxy, ...], influence: float = 0.10,
                 ready_q: np.ndarray | None = None) -> None:
        from famhri_rt.robot import READY_Q

        self.kin, self.influence = kin, influence
        self.poser = CapsulePoser(kin, proxies)
        kin.update(READY_Q if ready_q is None else ready_q)
        self.self_pairs = self_collision_pairs(self.poser, self.poser.pose())
        self._pi = np.array([i for i, _ in self.self_pairs], dtype=int)
        self._pj = np.array([j for _, j in self.self_pairs], dtype=int)
        pc = self.poser.pose()
        n = len(pc.names)
        # coal capsules (centred, axis along z, as FCL's) and their poses, set before each pair distance
        self._shapes = [coal.Capsule(float(pc.radius[i]), float(np.linalg.norm(pc.b[i] - pc.a[i]))) for i in range(n)]
        self._T = [coal.Transform3s() for _ in range(n)]
        self._inv_len2 = 1.0 / np.maximum(np.einsum("ij,ij->i", pc.b - pc.a, pc.b - pc.a), 1e-18)
        self._above_table = np.array([nm not in ON_TABLE for nm in pc.names])
        self._self_radii = (self.poser.radius[self._pi] + self.poser.radius[self._pj]).tolist()
        self._self_bound = np.zeros(len(self.self_pairs))
        self._prev_ends = np.zeros((n, 2, 3))
        self._motion = np.zeros(n + 1)  # per capsule, and 0 for the static obstacles (index n)
        self._delta = np.zeros((n, 2, 3))
        self._delta_rows = self._delta.reshape(2 * n, 3)
        self._ones3 = np.ones(3)
        self._d2 = np.zeros((n, 2))  # |da|^2, |db|^2 per capsule
        self._d2_rows = self._d2.reshape(2 * n)
        self._d2_a, self._d2_b = self._d2[:, 0], self._d2[:, 1]
        self._m_caps = self._motion[:-1]
        self._fresh = True
        # Jacobian column masks: row k keeps the joints that move body k; row n (static obstacles) keeps none
        self._mask = np.zeros((n + 1, kin.nq))
        for k, j in enumerate(self.poser.joint):
            self._mask[k, :j] = 1.0
        # M_a - M_b for every robot capsule a and other body b (b = -1: a static obstacle, mask 0)
        self._mask_diff = self._mask[:n, None, :] - self._mask[None, :, :]
        self.arrays = WitnessArrays.empty(n * 8 + len(self.self_pairs))
        self._pairs: _Pairs | None = None
        self._res = coal.DistanceResult()
        self._req = coal.DistanceRequest()  # signed distances (coal's default)
        self._req.enable_signed_distance = True
        self._xbuf = np.zeros((0, 6))
        self._row_kernel: RowKernel | None = None
        self._pose_kernel = self._make_pose_kernel()
        # per capsule, live views of its FCL frame's rotation and origin in the poser's buffer
        self._rot_views = [self.poser._frames_T[i].T for i in range(n)]
        self._centre_views = [self.poser.centre[i] for i in range(n)]
        self._joint_of = np.append(self.poser.joint, 0).astype(float)  # index -1 (a static obstacle): 0 joints

    def _make_pose_kernel(self) -> PoseKernel | None:
        """The compiled poses and motions (:mod:`~.pose_kernel`) on ``data.oMi`` in place, when its layout allows."""
        poser = self.poser
        G = poser._G
        if G is None:
            return None
        flat = G.reshape(-1)
        if not np.shares_memory(flat, G):
            return None
        fn = build_pose_function(poser._P0, poser.joint, poser._sign, poser._ey, len(self.kin.data.oMi))
        return PoseKernel(fn, flat, self._prev_ends, poser._points, self._m_caps)

    def use_row_kernel(self, out: DamperRows) -> None:
        """Compute :meth:`damper_rows` into ``out`` (the QP's buffer) with the compiled
        :class:`~.row_kernel.RowKernel` from now on (same rows; the numpy path stays the fallback)."""
        self._row_kernel = RowKernel(self.kin.data.J, out)

    # -- the per-tick path ------------------------------------------------------------------

    def _build_pairs(self, obstacles: list[Obstacle], exclude: frozenset[str]) -> _Pairs:
        """New pairs: obstacle bounds carried over or fresh, self bounds carried over (module doc)."""
        poser, n = self.poser, len(self.poser.names)
        old = self._pairs
        kept = [ob for ob in obstacles if ob.id not in exclude and not ob.is_table]
        kept += [ob for ob in obstacles if ob.is_table and ob.id not in exclude]
        layout = [(ob.id, ob.geometry) for ob in kept]
        if old is not None and old.exclude == exclude and old.layout == layout:
            refreshed = self._refresh_pairs(old, obstacles, kept)
            if refreshed is not None:
                return refreshed
        blocks_old = {}
        if old is not None:
            start = 0
            for ob, size in zip(old.kept, old.sizes):
                blocks_old[ob.id] = (ob, start, start + size)
                start += size
        above = np.flatnonzero(self._above_table)
        caps: list[int] = []
        others: list[Obstacle | None] = []
        bounds: list[np.ndarray] = []
        sizes: list[int] = []
        fresh_objs = []
        for ob in kept:
            idx = above if ob.is_table else np.arange(n)
            prev = blocks_old.get(ob.id)
            if prev is not None and prev[2] - prev[1] == len(idx):
                moved = prev[0].displacement_to(ob)
                if math.isfinite(moved):
                    bounds.append(old.bound[prev[1]:prev[2]] - moved)  # type: ignore[union-attr]
                elif ob.is_table:
                    bounds.append(self._table_bounds(ob, idx))
                else:
                    fresh_objs.append((len(bounds), ob))
                    bounds.append(np.empty(0))
            elif ob.is_table:
                bounds.append(self._table_bounds(ob, idx))
            else:
                fresh_objs.append((len(bounds), ob))
                bounds.append(np.empty(0))
            sizes.append(len(idx))
            caps.extend(idx.tolist())
            others.extend([ob] * len(idx))
        if fresh_objs:
            centres = np.array([ob.centre for _, ob in fresh_objs])
            radii = np.array([ob.radius for _, ob in fresh_objs])
            axis = np.sqrt(point_segment_distance_sq(centres, poser.a, poser.axis, self._inv_len2))
            fresh = axis - radii[:, None] - poser.radius[None, :] - FCL_TOLERANCE
            for (slot, _), row in zip(fresh_objs, fresh):
                bounds[slot] = row
        n_obs = len(caps)
        bounds.append(old.bound[old.n_obstacle_pairs:] if old is not None else self._self_bound)
        robot = caps + self._pi.tolist()
        other = [-1] * n_obs + self._pj.tolist()
        self._pairs = _Pairs(obstacles, exclude, kept, layout, sizes, np.array(robot), np.array(other), robot, other,
                             others + [None] * len(self.self_pairs), np.concatenate(bounds), n_obs)
        self.arrays.reserve(len(robot))
        return self._pairs

    def _refresh_pairs(self, old: _Pairs, obstacles: list[Obstacle], kept: list[Obstacle]) -> _Pairs | None:
        """``old`` updated in place for a refreshed list of the same layout: each block's bounds
        less how far its obstacle moved (``None``, ``old`` untouched, when a displacement is not finite)."""
        moved = [0.0 if a is b else a.displacement_to(b) for a, b in zip(old.kept, kept)]
        if not math.isfinite(sum(moved)):
            return None
        per_pair: list[Obstacle | None] = []
        bound, start = old.bound, 0
        for ob, size, m in zip(kept, old.sizes, moved):
            if m:
                bound[start:start + size] -= m
            start += size
            per_pair += [ob] * size
        per_pair += [None] * len(self.self_pairs)
        old.source, old.kept, old.obstacles = obstacles, kept, per_pair
        return old

    def _table_bounds(self, ob: Obstacle, idx: np.ndarray) -> np.ndarray:
        """Lowest point of each capsule ``idx`` above the table's top, less the margin (m)."""
        poser = self.poser
        low = np.minimum(poser.a[idx, 2], poser.b[idx, 2]) - poser.radius[idx]
        return low - (float(ob.centre[2]) + 0.01) - FCL_TOLERANCE

    def measure(self, obstacles: list[Obstacle], gripper_width: float = 0.08,
                exclude: frozenset[str] = frozenset()) -> WitnessArrays:
        """All pairs within the influence distance at the configuration of the last
        ``kin.update``, into :attr:`arrays` (overwritten by the next call); obstacles whose
        id is in ``exclude`` (held object, target on the final approach) are skipped."""
        poser, infl, shapes, T = self.poser, self.influence, self._shapes, self._T
        pk = self._pose_kernel
        if pk is not None:
            pk(gripper_width)  # the poses, and each capsule's motion m since the last call
        else:
            poser.pose_into(gripper_width)
        ends, motion = poser._ends, self._motion
        pairs = self._pairs
        if self._fresh:
            A, B = poser.a.tolist(), poser.b.tolist()
            self._self_bound[:] = [segment_distance(A[i], B[i], A[j], B[j]) - r - FCL_TOLERANCE
                                   for (i, j), r in zip(self.self_pairs, self._self_radii)]
            self._fresh = False
            pairs = None
        else:
            # m = max(|da|, |db|) per capsule, then L -= m_a + m_b per pair (module doc)
            if pk is None:
                delta = np.subtract(ends, self._prev_ends, out=self._delta)
                np.square(delta, out=delta)
                np.dot(self._delta_rows, self._ones3, out=self._d2_rows)  # |da|^2, |db|^2: the row sums
                np.maximum(self._d2_a, self._d2_b, out=self._m_caps)
                np.sqrt(self._m_caps, out=self._m_caps)
            if pairs is not None:
                pairs.bound -= motion.take(pairs.robot) + motion.take(pairs.other)
        self._prev_ends[:] = ends
        if pairs is None or pairs.source is not obstacles or pairs.exclude != exclude:
            pairs = self._build_pairs(obstacles, exclude)  # fresh obstacle bounds, self bounds already advanced
        out = self.arrays
        out.clear()
        res, req, dist, tol = self._res, self._req, coal.distance, FCL_TOLERANCE
        placed = 0
        centre, bound, names = poser.centre, pairs.bound, poser.names
        rot, ctr, stage = self._rot_views, self._centre_views, out._staged.append
        for k in (bound < infl).nonzero()[0].tolist():
            i, j, ob = pairs.robot_list[k], pairs.other_list[k], pairs.obstacles[k]
            if not placed >> i & 1:  # CapsulePoser.place_transform, on views made once
                T[i].setRotation(rot[i])
                T[i].setTranslation(ctr[i])
                placed |= 1 << i
            if j >= 0 and not placed >> j & 1:
                T[j].setRotation(rot[j])
                T[j].setTranslation(ctr[j])
                placed |= 1 << j
            res.clear()
            if ob is None:
                d = dist(shapes[i], T[i], shapes[j], T[j], req, res)
            else:
                d = dist(shapes[i], T[i], ob.shape, ob.placement, req, res)
            bound[k] = d - tol
            if d < infl:
                p_robot, p_other = res.getNearestPoint1(), res.getNearestPoint2()
                if ob is None:  # WitnessArrays.add
                    stage((d, p_robot, p_other, i, j, names[j], centre[j].copy()))
                else:
                    stage((d, p_robot, p_other, i, -1, ob.id, ob.centre))
        out.flush()
        return out

    def prepare(self, obstacles: list[Obstacle], exclude: frozenset[str] = frozenset()) -> None:
        """Build the pairs of a new obstacle list now (between ticks: the scene poll) instead of in the next
        :meth:`measure`, from the capsule poses of the last one, whose motion that measure then subtracts as
        usual; nothing before the first measure or when the pairs are already these."""
        pairs = self._pairs
        if self._fresh or pairs is None or (pairs.source is obstacles and pairs.exclude == exclude):
            return
        self._build_pairs(obstacles, exclude)

    def damper_rows(self, w: WitnessArrays, max_rows: int, out: DamperRows) -> DamperRows:
        """The damper rows of the ``max_rows`` closest witnesses into ``out`` (closest first).

        ``J_n = n^T (J_a(p_a) - J_b(p_b))`` for all of them at once. With the
        world-frame joint Jacobian ``[v; w]`` (6x7), column ``c`` of ``n^T J_p``
        is ``n.v_c + (p x n).w_c`` when joint ``c`` moves the point's body, else
        0. For a joint that moves both bodies of a self pair the two terms differ
        by ``((p_a - p_b) x n).w_c = 0``, since ``n`` is parallel to
        ``p_a - p_b``; so ``J_n = (n.v_c + (p_a x n).w_c) (M_a - M_b)_c`` with
        the 0/1 masks ``M`` of the joints that move each body (``M_b = 0`` for a
        static obstacle): one cross product per row. The normals are computed
        here, for the rows taken, as in :func:`~.witnesses.unit_normals`. The
        per-row 3-vector algebra (normal, cross product) runs on Python floats:
        for the few rows of a tick it costs less than a dozen small numpy calls;
        the rows then meet the Jacobian in one product.
        """
        k = min(w.count, max_rows, out.capacity)
        out.count = k
        rk = self._row_kernel
        if k == 0:  # (rows past ``count`` are never read)
            return out
        if rk is not None and out is rk.out and w.capacity >= rk.m:
            if w.p_robot is not rk.bound_to:
                rk.bind(w.p_robot, w.p_other, w.distance)
            m = rk.m
            np.take(self._joint_of, w.robot[:m], out=rk.j_robot)
            np.take(self._joint_of, w.other[:m], out=rk.j_other)
            if rk(k):
                return out
        if self._xbuf.shape[0] < k:
            self._xbuf = np.zeros((k, 6))
        # the witnesses are sorted, closest first
        P, Q, D = w.p_robot[:k].tolist(), w.p_other[:k].tolist(), w.distance[:k].tolist()
        N = []
        for p, o, d in zip(P, Q, D):
            nx, ny, nz = p[0] - o[0], p[1] - o[1], p[2] - o[2]
            s = math.sqrt(nx * nx + ny * ny + nz * nz)
            if s < 1e-9:  # touching: the normals from the centres (unit_normals)
                unit_normals(w, self.poser.centre)
                N = w.normal[:k].tolist()
                break
            s = math.copysign(s, d)  # n = sign(d) (p_a - p_b) / |p_a - p_b|
            N.append((nx / s, ny / s, nz / s))
        X = self._xbuf[:k]
        # rows [n, p_a x n]
        X[:] = [(nx, ny, nz, p[1] * nz - p[2] * ny, p[2] * nx - p[0] * nz, p[0] * ny - p[1] * nx)
                for (nx, ny, nz), p in zip(N, P)]
        np.multiply(X.dot(self.kin.world_jacobian()), self._mask_diff[w.robot[:k], w.other[:k]], out=out.rate[:k])
        out.distance[:k] = D
        return out

    # -- object views (tests, diagnostics) --------------------------------------------------

    def witnesses(self, obstacles: list[Obstacle], gripper_width: float = 0.08,
                  exclude: frozenset[str] = frozenset()) -> list[Witness]:
        """:meth:`measure` as a list of :class:`Witness`, closest first."""
        w = self.measure(obstacles, gripper_width, exclude)
        unit_normals(w, self.poser.centre)
        names, fids = self.poser.names, self.poser.frame_ids
        return [Witness(names[w.robot[k]], w.other_id[k], float(w.distance[k]), w.p_robot[k].copy(),
                        w.p_other[k].copy(), w.normal[k].copy(), fids[w.robot[k]],
                        None if w.other[k] < 0 else fids[w.other[k]]) for k in range(w.count)]

    def rows(self, witnesses: list[Witness]) -> list[CollisionRow]:
        """Damper rows (distance, normal, point Jacobians) of the witnesses."""
        rows = []
        for w in witnesses:
            Ja = self.kin.point_jacobian(w.robot_frame, w.p_robot)
            Jb = None if w.other_frame is None else self.kin.point_jacobian(w.other_frame, w.p_other)
            rows.append(CollisionRow(w.distance, w.normal, Ja, Jb))
        return rows


def minimum_distance(witnesses: list[Witness] | WitnessArrays) -> float:
    """Smallest distance (m) among the witnesses, ``inf`` when none is near."""
    if isinstance(witnesses, WitnessArrays):
        return witnesses.minimum()
    return min((w.distance for w in witnesses), default=float("inf"))
