"""What happened to each gaze row: where its depth came from and why it has no pixel.

Nothing per row raises: readers and the reconstruction return one status code per
row (numpy ``int8`` arrays of these enums) so a caller can count, filter or print
reasons. :func:`reason` gives the human sentence printed by ``famhri gaze project``.
"""

from __future__ import annotations

from enum import IntEnum


class DepthSource(IntEnum):
    """Where a row's gaze depth came from."""

    FILE = 0  #: the file's ``depth_m`` column (positive)
    VERGENCE = 1  #: closest approach of the two eye rays (Gen2)
    DEFAULT = 2  #: no usable depth (empty, 0, invalid vergence): the configured default


class RowStatus(IntEnum):
    """Outcome of reconstructing and projecting one gaze row."""

    OK = 0
    NO_HEAD_POSE = 1  #: row time outside the trajectory's time range
    OUTSIDE_FIELD_OF_VIEW = 2  #: ray more than the camera's max angle off axis (or behind it)
    OUTSIDE_IMAGE = 3  #: pixel outside [-0.5, W - 0.5] x [-0.5, H - 0.5]
    OUTSIDE_VALID_RADIUS = 4  #: pixel outside the lens' valid circle (VRS calibrations give one)
    INVALID_GAZE = 5  #: yaw/pitch not finite or not forward (|angle| >= pi/2)


_REASONS: dict[RowStatus, str] = {
    RowStatus.OK: "projected",
    RowStatus.NO_HEAD_POSE: "no head pose: time outside the trajectory's time range",
    RowStatus.OUTSIDE_FIELD_OF_VIEW: "not projectable: the point is outside the camera's field of view",
    RowStatus.OUTSIDE_IMAGE: "not projectable: the pixel falls outside the image",
    RowStatus.OUTSIDE_VALID_RADIUS: "not projectable: the pixel is outside the lens' valid radius",
    RowStatus.INVALID_GAZE: "invalid gaze angles (not finite or not forward)",
}

_DEPTH_NOTES: dict[DepthSource, str] = {
    DepthSource.FILE: "depth from the file",
    DepthSource.VERGENCE: "depth from eye vergence",
    DepthSource.DEFAULT: "no depth in the row: default depth used",
}


def reason(status: int) -> str:
    """The sentence for a :class:`RowStatus` code."""
    return _REASONS[RowStatus(int(status))]


def depth_note(source: int) -> str:
    """The sentence for a :class:`DepthSource` code."""
    return _DEPTH_NOTES[DepthSource(int(source))]
