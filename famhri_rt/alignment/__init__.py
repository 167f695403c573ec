"""Multi-view alignment: the referred object from the glasses view found again in the robot view.

Data flow: glasses RGB + the referred object's box (:class:`Target`) + robot
RGB + robot-view detections of its category (:class:`Candidate`) ->
:func:`align` -> :class:`AlignmentResult` (robot-view id, confidence in [0, 1],
deciding evidence, ``weak`` with a reason). Two witnesses: the paper's box
votes (:mod:`.box_votes`) and the table-plane homography (:mod:`.plane`),
combined in :mod:`.combine`. A gazed table point (a position, not an
object) maps through the local table plane with :func:`map_table_point`
(:mod:`.table_point`). Images only, no camera poses. See ``docs/alignment.md``.
"""

from famhri_rt.alignment.align import (
    RobotFeatures,
    align,
    robot_features,
    robot_windows,
)
from famhri_rt.alignment.affine_view import AffineView, view_features
from famhri_rt.alignment.backend import MatcherBackend, OrbBackend, SiftBackend
from famhri_rt.alignment.box_votes import BoxVotes, count_box_votes
from famhri_rt.alignment.combine import Combined, combine
from famhri_rt.alignment.errors import AlignmentError, BackendUnavailable, InputError
from famhri_rt.alignment.features import Features, detect_features, rootsift, to_gray
from famhri_rt.alignment.footprint import Footprint, footprint
from famhri_rt.alignment.geometry import (
    Rect,
    apply_homography,
    homography_jacobian,
    merge_windows,
    window_around,
)
from famhri_rt.alignment.inputs import Candidate, Target, mask_from_polygon
from famhri_rt.alignment.lightglue import LightGlueBackend
from famhri_rt.alignment.matching import Matches, match_features, ratio_test
from famhri_rt.alignment.params import DEFAULT_PASSES, AlignmentParams, MatchPass
from famhri_rt.alignment.plane import (
    PlaneEvidence,
    PlaneFit,
    fit_homography,
    fit_table_plane,
    plane_evidence,
)
from famhri_rt.alignment.result import AlignmentResult, Evidence
from famhri_rt.alignment.robot_view import PreparedRobotView, prepare_robot_view
from famhri_rt.alignment.table_point import TablePointResult, map_table_point

__all__ = [
    "DEFAULT_PASSES",
    "AffineView",
    "AlignmentError",
    "AlignmentParams",
    "AlignmentResult",
    "BackendUnavailable",
    "BoxVotes",
    "Candidate",
    "Combined",
    "Evidence",
    "Features",
    "Footprint",
    "InputError",
    "LightGlueBackend",
    "MatchPass",
    "MatcherBackend",
    "Matches",
    "OrbBackend",
    "PlaneEvidence",
    "PlaneFit",
    "PreparedRobotView",
    "Rect",
    "RobotFeatures",
    "SiftBackend",
    "TablePointResult",
    "Target",
    "align",
    "apply_homography",
    "combine",
    "count_box_votes",
    "detect_features",
    "fit_homography",
    "fit_table_plane",
    "footprint",
    "homography_jacobian",
    "mask_from_polygon",
    "map_table_point",
    "match_features",
    "merge_windows",
    "plane_evidence",
    "prepare_robot_view",
    "ratio_test",
    "robot_features",
    "robot_windows",
    "rootsift",
    "to_gray",
    "view_features",
    "window_around",
]
