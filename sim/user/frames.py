"""The simulation's FrameSource: glasses frames rendered at the head pose of a trajectory, and robot frames.

Frames and units:

* ``trajectory`` (:class:`famhri_rt.gaze.trajectory.Trajectory`) gives
  ``T_world_device(t)`` (4x4, metres) with *world = the robot base frame*;
  ``camera.T_device_camera`` places the glasses RGB camera (OpenCV axes: x
  right, y down, z forward) in the device frame, so the camera pose in the
  base frame is ``T_base_camera(t) = T_world_device(t) @ T_device_camera``.
  The head pose at ``t`` is interpolated on SE(3) (:func:`pose_at`); a time
  outside the trajectory is clamped to its nearest end (the frame nearest to
  ``t``), and with ``fps`` set it is first snapped to the nearest frame time
  ``t_first + k 1e6 / fps`` (us), as a 10 FPS glasses stream would deliver.
* Images: RGB ``(H, W, 3)`` uint8, row 0 at the top; ``segmentation`` is the
  renderer's ``(H, W)`` int32 *geom id* per pixel, -1 for the background (what
  :func:`famhri_rt.sim.perception.detect` and :class:`~famhri_rt.sim.user.detector.SimDetector`
  read; ``world.geom_object`` maps a geom to its object).
* Intrinsics: the renderer draws the glasses with ``cameras.GLASSES_INTRINSICS``
  (1408 x 1408, 110 deg, principal point ``(W/2, H/2)`` in the pixel-edge
  convention). ``camera`` must be that pinhole: same size and focal lengths
  (1e-6 relative); its principal point may be ``(W/2, H/2)`` or the gaze
  package's pixel-centre ``((W-1)/2, (H-1)/2)`` (the same camera, pixel centres
  at integers: a gaze pixel ``(u, v)`` is the box-convention ``(u + 0.5, v + 0.5)``).
  Anything else raises ``ValueError`` at construction.

Glasses frames show the world as it was when the user spoke: the source keeps
a copy of ``world.data`` taken at construction (``at_speech=True``, the
default), as a real recording's frames show the table of their own time, so
an arm hovering for a confirmation later never hides what the user looked at.
Robot frames show the world now.

Rendering never touches the world's state: each frame copies that state
into a private ``MjData`` (about 20 us), moves the glasses mocap body there,
recomputes the kinematics and renders it. Frames are cached by (snapped)
time, least recently used out past ``cache_size``; call :meth:`clear` when
the world has moved. The GL contexts are created on the first render, in the
calling thread; use a source from one thread.

``LP_NUM_THREADS=1`` is set (``setdefault``) when this module is imported, so
Mesa's CPU rasteriser, loaded with the first GL context, leaves a core free
for the control loop. It has no effect when a context already exists.
"""

from __future__ import annotations

import os

os.environ.setdefault("LP_NUM_THREADS", "1")
os.environ.setdefault("MUJOCO_GL", "egl")

import dataclasses  # noqa: E402
from collections import OrderedDict  # noqa: E402

import mujoco  # noqa: E402
import numpy as np  # noqa: E402

from famhri_rt.gaze.camera import CameraCalibration  # noqa: E402
from famhri_rt.gaze.trajectory import Trajectory, pose_at  # noqa: E402
from famhri_rt.interaction.interfaces import Frame  # noqa: E402

from .. import cameras  # noqa: E402
from ..render import CameraName, Renderer, set_glasses_pose  # noqa: E402
from ..world import World  # noqa: E402

__all__ = ["SimFrameSource", "check_glasses_camera", "robot_frame"]

#: Frames kept by a :class:`SimFrameSource` (a 1408 x 1408 frame holds about 14 MB).
DEFAULT_CACHE_SIZE: int = 32


def check_glasses_camera(camera: CameraCalibration) -> None:
    """Raise ``ValueError`` unless ``camera`` is the pinhole the renderer draws (see the module docstring)."""
    K = cameras.GLASSES_INTRINSICS
    if camera.model != "pinhole":
        raise ValueError(f"the simulated glasses are a pinhole camera, got model {camera.model!r}")
    if (camera.width, camera.height) != (K.width, K.height):
        raise ValueError(f"the simulated glasses render {K.width}x{K.height}, the calibration is "
                         f"{camera.width}x{camera.height}")
    fx, fy, cx, cy = (float(p) for p in camera.params)
    if abs(fx - K.fx) > 1e-6 * K.fx or abs(fy - K.fy) > 1e-6 * K.fy:
        raise ValueError(f"focal lengths ({fx:.3f}, {fy:.3f}) px differ from the renderer's ({K.fx:.3f}, {K.fy:.3f})")
    if not any(abs(cx - x) <= 1e-6 and abs(cy - y) <= 1e-6 for x, y in ((K.cx, K.cy), (K.cx - 0.5, K.cy - 0.5))):
        raise ValueError(f"principal point ({cx}, {cy}) is neither ({K.cx}, {K.cy}) nor ({K.cx - 0.5}, {K.cy - 0.5})")


class _PrivateView:
    """A renderer over a private copy of a world's ``MjData`` (the world itself is only read)."""

    def __init__(self, world: World) -> None:
        self.world = world
        self._scratch = dataclasses.replace(world, data=mujoco.MjData(world.model))
        self._renderer: Renderer | None = None

    def sync(self, source: mujoco.MjData | None = None) -> World:
        """Copy ``source`` (the world's current state by default) into the private data (kinematics recomputed);
        return the private world."""
        m, d = self.world.model, self._scratch.data
        mujoco.mj_copyData(d, m, self.world.data if source is None else source)
        mujoco.mj_kinematics(m, d)
        mujoco.mj_camlight(m, d)
        return self._scratch

    def render(self, camera: CameraName) -> tuple[np.ndarray, np.ndarray]:
        """RGB and geom-id segmentation of ``camera`` ("robot" or "glasses") in the private data."""
        if self._renderer is None:
            self._renderer = Renderer(self._scratch)
        return self._renderer.rgb(camera), self._renderer.segmentation(camera)

    def close(self) -> None:
        if self._renderer is not None:
            self._renderer.close()
            self._renderer = None



class SimFrameSource:
    """:class:`~famhri_rt.interaction.interfaces.FrameSource` of the simulated glasses (see the module docstring).

    Args:
        world: the simulated world (read, never changed).
        trajectory: ``T_world_device`` over time, world = robot base frame.
        camera: the glasses RGB pinhole calibration (``T_device_camera`` used).
        fps: snap query times to frames of this rate (``None``: render at ``t`` itself).
        cache_size: frames kept (least recently used dropped first).
        at_speech: render the glasses frames from the world's state now, at construction (the user speaks before
            the interaction runs), rather than from the state at each call.
    """

    def __init__(self, world: World, trajectory: Trajectory, camera: CameraCalibration, fps: float | None = None,
                 cache_size: int = DEFAULT_CACHE_SIZE, at_speech: bool = True) -> None:
        check_glasses_camera(camera)
        if len(trajectory) == 0:
            raise ValueError("the trajectory has no pose")
        if fps is not None and not fps > 0:
            raise ValueError(f"fps must be > 0, got {fps}")
        self.world, self.trajectory, self.camera, self.fps = world, trajectory, camera, fps
        self.cache_size = max(0, int(cache_size))
        self.renders = 0  # frames rendered (cache misses), for tests and diagnostics
        self._view = _PrivateView(world)
        self._speech: mujoco.MjData | None = None
        if at_speech:
            self._speech = mujoco.MjData(world.model)
            mujoco.mj_copyData(self._speech, world.model, world.data)
        self._cache: OrderedDict[int, Frame] = OrderedDict()

    def frame_time(self, t_us: int) -> int:
        """The time (us) of the frame :meth:`frame_at` returns for ``t_us``: snapped to ``fps``, clamped."""
        t0, t1 = self.trajectory.time_range_us
        t = int(t_us)
        if self.fps is not None:
            period = 1e6 / self.fps
            t = t0 + int(round(round((t - t0) / period) * period))
        return min(max(t, t0), t1)

    def camera_pose(self, t_us: int) -> np.ndarray:
        """``T_base_camera`` (4x4, OpenCV axes) of the glasses at the frame time of ``t_us``."""
        T_world_device = pose_at(self.trajectory, self.frame_time(t_us))
        assert T_world_device is not None  # frame_time clamps into the trajectory's range
        return T_world_device @ np.asarray(self.camera.T_device_camera, dtype=float)

    def frame_at(self, t_us: int) -> Frame:
        """The glasses RGB and segmentation at the head pose of the frame nearest to ``t_us``."""
        t = self.frame_time(t_us)
        hit = self._cache.get(t)
        if hit is not None:
            self._cache.move_to_end(t)
            return hit
        scratch = self._view.sync(self._speech)
        set_glasses_pose(scratch, self.camera_pose(t))
        rgb, seg = self._view.render("glasses")
        self.renders += 1
        frame = Frame(t_us=t, rgb=rgb, camera=self.camera, segmentation=seg)
        if self.cache_size:
            self._cache[t] = frame
            while len(self._cache) > self.cache_size:
                self._cache.popitem(last=False)
        return frame

    def robot_frame(self, t_us: int | None = None) -> Frame:
        """The fixed robot camera's frame of the world now (not cached), see :func:`robot_frame`."""
        return _robot_frame(self._view, t_us)

    def clear(self) -> None:
        """Forget the cached frames (after the world has moved)."""
        self._cache.clear()

    def close(self) -> None:
        """Free the GL contexts and the cache."""
        self._view.close()
        self._cache.clear()

    def __enter__(self) -> SimFrameSource:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


def _robot_frame(view: _PrivateView, t_us: int | None) -> Frame:
    view.sync()
    rgb, seg = view.render("robot")
    t = int(round(view.world.time * 1e6)) if t_us is None else int(t_us)
    return Frame(t_us=t, rgb=rgb, camera=None, segmentation=seg)


def robot_frame(world: World, t_us: int | None = None) -> Frame:
    """The fixed robot camera's RGB and segmentation of ``world`` now (``camera=None``).

    ``t_us`` defaults to the simulated time (us). Opens and closes its own GL
    context (about a render's cost again); a :class:`SimFrameSource` reuses
    its own through :meth:`SimFrameSource.robot_frame`.
    """
    view = _PrivateView(world)
    try:
        return _robot_frame(view, t_us)
    finally:
        view.close()
