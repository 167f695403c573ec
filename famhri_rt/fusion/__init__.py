"""Choosing the object: the gaze trajectory filter, its ablation baselines, conflict resolution.

Data flow: gaze points of one word window (px, time order, in the window's
reference image) + detections of the target category (:class:`Candidate`) ->
:func:`run_method` (the filter, by name) -> :class:`FilterResult` ->
:func:`resolve` -> a typed decision (:class:`Select`, :class:`Widen`,
:class:`AskEach`, :class:`GiveUp`). Lengths are pixels; thresholds are set in
centimetres in :class:`FusionParams` and scaled by ``px_per_cm``. See
``docs/fusion.md`` for the rules and the choices the paper leaves open.
"""

from famhri_rt.fusion.candidate import Candidate
from famhri_rt.fusion.conflict import resolve, usable_gaze
from famhri_rt.fusion.decision import AskEach, Decision, GiveUp, Select, Widen
from famhri_rt.fusion.errors import FusionError, InputError, UnknownMethodError
from famhri_rt.fusion.fixations import Fixation, choose_fixation, find_fixations
from famhri_rt.fusion.mec import Circle, min_enclosing_circle
from famhri_rt.fusion.methods import DEFAULT_METHOD, METHODS, method_names, run_method
from famhri_rt.fusion.params import PAPER_PX_PER_CM, FusionParams
from famhri_rt.fusion.place_point import PlacePoint, place_point
from famhri_rt.fusion.result import FilterResult
from famhri_rt.fusion.trajectory_filter import trajectory_filter

__all__ = [
    "AskEach",
    "Candidate",
    "Circle",
    "DEFAULT_METHOD",
    "Decision",
    "FilterResult",
    "Fixation",
    "FusionError",
    "FusionParams",
    "GiveUp",
    "InputError",
    "METHODS",
    "PAPER_PX_PER_CM",
    "PlacePoint",
    "Select",
    "UnknownMethodError",
    "Widen",
    "choose_fixation",
    "find_fixations",
    "method_names",
    "min_enclosing_circle",
    "place_point",
    "resolve",
    "run_method",
    "trajectory_filter",
    "usable_gaze",
]
