"""Settings of the executor (SI units: m, s, rad, N)."""

from __future__ import annotations

from dataclasses import dataclass, field, replace

from famhri_rt.ik.config import DiffIKConfig
from famhri_rt.ik.dampers import DamperParams
from famhri_rt.motion.joint_limits import ScaledJointLimits
from famhri_rt.motion.limits import MotionLimits
from famhri_rt.safety.limits import PANDA_ARM, ArmModel
from famhri_rt.safety.monitors import JointMonitor
from famhri_rt.safety.lost_object import OFFSET_MARGIN, WIDTH_MARGIN
from famhri_rt.safety.stale_scene import SCENE_MAX_AGE
from famhri_rt.safety.stale_sensor import MOTION_SPEED, STALE_TICKS
from famhri_rt.safety.tracking import TRACKING_BOUND, TRACKING_TAU
from famhri_rt.skills.config import SkillConfig


@dataclass(frozen=True)
class ExecutorConfig:
    """How the loop runs and when it stops.

    - ``motion``: Cartesian limits of the reference (default 0.25 m/s);
    - ``influence`` (m): proxy distances below it become damper rows;
      ``min_distance`` (m): a proxy closer than this is a fault (FLT507);
    - ``speed_factor``: the commanded TCP speed may exceed ``motion.v_max`` by
      this factor (feedback on top of the reference) before FLT505;
    - ``workspace_margin`` (m): how far outside the scene's workspace the TCP may go;
    - ``position_tolerance`` (m), ``rotation_tolerance`` (rad): a move segment
      ends when the reference is done and the commanded TCP is this close;
    - ``gripper_settle`` (s): the fingers count as stopped after this long
      below ``gripper_still`` (m/s of width change); ``gripper_timeout`` (s);
    - ``segment_slack`` (s): extra time a move may take over its planned duration;
    - ``scene_period``, ``contact_period`` (ticks): perception and contact rates;
    - ``paced``: run on the wall clock (else simulated time, as fast as possible);
      ``max_consecutive_misses`` and ``hard_bound`` (s) are the paced deadline rule;
    - ``cpu_time``: a tick's compute time is the loop thread's CPU time
      (``CLOCK_THREAD_CPUTIME_ID``) instead of wall time, so time the CPU is
      taken away (the hypervisor's steal, the kernel) is not counted as the
      controller's work; it shows as the next wake-up's lateness (the daemon);
    - ``settle_time`` (s): hold still at the end before judging the outcome;
    - ``blocked_distance``, ``blocked_lag`` (m): a move is blocked (FLT520) when a
      proxy is within ``d_safe + blocked_distance`` while the commanded TCP lags
      the reference by more than ``blocked_lag``;
    - ``tracking_bound`` (rad), ``tracking_tau`` (s): FLT522 when the measured
      joints differ from the command, low-passed with that time constant, by
      more than the bound (:mod:`famhri_rt.safety.tracking`);
    - ``stale_ticks``, ``stale_motion_speed`` (rad/s): FLT523 when the measured
      ``q`` repeats exactly for that many ticks while a commanded joint speed
      exceeds the threshold (:mod:`famhri_rt.safety.stale_sensor`);
    - ``scene_max_age`` (s): FLT525 when no new scene arrived for longer while a
      move runs or a step is compiled (:mod:`famhri_rt.safety.stale_scene`);
    - ``grasp_width_margin`` (m): FLT516 when the fingers settle at a grasp
      wider than the object's widest horizontal extent plus this (they did
      not close onto it);
    - ``lost_width_margin``, ``lost_offset_margin`` (m): FLT524 when the fingers
      close that much further than at the grasp, or the perceived held object
      sits that much further from the TCP (:mod:`famhri_rt.safety.lost_object`);
    - ``arm``: the arm model (``--arm panda|fr3``) whose limits bound the QP, the
      jerk filter, the monitors, the safe stop and the pre-segment IK;
      ``diffik.limits`` and ``diffik.envelope`` follow it;
    - ``rest_speed`` (rad/s): after the robot aborted a motion (FLT526) it brakes by
      itself; the arm is at rest once every measured joint speed stays below this.
    """

    dt: float = 0.001
    motion: MotionLimits = field(default_factory=MotionLimits)
    diffik: DiffIKConfig = field(default_factory=lambda: DiffIKConfig(dampers=DamperParams(d_influence=0.10, d_safe=0.005, xi=0.5)))
    skills: SkillConfig = field(default_factory=SkillConfig)
    influence: float = 0.10
    min_distance: float = 0.002
    speed_factor: float = 1.5
    workspace_margin: float = 0.05
    position_tolerance: float = 1e-3
    rotation_tolerance: float = 0.01
    gripper_settle: float = 0.15
    gripper_still: float = 0.005
    gripper_timeout: float = 3.0
    segment_slack: float = 3.0
    scene_period: int = 50
    contact_period: int = 5
    contact_force: float = 1.0
    paced: bool = False
    max_consecutive_misses: int = 20
    hard_bound: float = 0.005
    cpu_time: bool = False
    settle_time: float = 1.5
    blocked_distance: float = 0.003
    blocked_lag: float = 0.005
    tracking_bound: float = TRACKING_BOUND
    tracking_tau: float = TRACKING_TAU
    stale_ticks: int = STALE_TICKS
    stale_motion_speed: float = MOTION_SPEED
    scene_max_age: float = SCENE_MAX_AGE
    grasp_width_margin: float = 0.005
    lost_width_margin: float = WIDTH_MARGIN
    lost_offset_margin: float = OFFSET_MARGIN
    arm: ArmModel = PANDA_ARM
    rest_speed: float = 0.01

    def __post_init__(self) -> None:
        if self.diffik.limits is not self.arm.joints or self.diffik.envelope is not self.arm.envelope:
            object.__setattr__(self, "diffik", replace(self.diffik, limits=self.arm.joints, envelope=self.arm.envelope))

    @property
    def joint_limits(self) -> ScaledJointLimits:
        """The jerk filter's bounds: its default factors on the arm's table."""
        return ScaledJointLimits(table=self.arm.joints)

    def monitor(self) -> JointMonitor:
        """A joint monitor of the commanded stream against the arm's table and envelope."""
        return JointMonitor(self.dt, self.arm.joints, envelope=self.arm.envelope)
