"""CAD extrinsics of Aria Gen1 glasses: the CPF and the nominal sensor poses.

The device frame of Aria Gen1 is anchored to ``camera-slam-left``. The CAD model
gives every sensor's pose in the CPF, ``T_cpf_sensor``, and the CPF itself is
defined only by CAD, so

    T_device_cpf       = (T_cpf_slamleft)^-1
    T_device_sensor_cad = T_device_cpf @ T_cpf_sensor

The nominal poses depend on the frame size, DVT-S (small) or DVT-L (large): MPS
files do not record it, so the caller chooses (the shared MPS sample is DVT-S;
a VRS file's device calibration says it). Each table row is
``translation (m), unit y axis, unit z axis`` of the sensor in the CPF (the x axis
is y cross z), the values the official ``projectaria_tools`` carries in its
``DeviceCadExtrinsics``; rotations are projected onto SO(3) (nearest rotation by
SVD) as that package does, which reproduces its ``T_device_cpf`` to 1e-12.
"""

from __future__ import annotations

from typing import Literal

import numpy as np
from numpy.typing import NDArray

from .errors import CalibrationError
from .se3 import inverse, make_pose

DeviceSubtype = Literal["DVT-S", "DVT-L"]
DEVICE_SUBTYPES: tuple[str, ...] = ("DVT-S", "DVT-L")
ORIGIN_LABEL = "camera-slam-left"

# label: (tx, ty, tz, y_x, y_y, y_z, z_x, z_y, z_z) of T_cpf_sensor
_CAD: dict[str, dict[str, tuple[float, ...]]] = {
    "DVT-S": {
        "camera-slam-left": (0.069051, 0.002372, 0.009254, 0.793353, 0.0, -0.608761, 0.607927, -0.052336, 0.792266),
        "camera-slam-right": (-0.069051, 0.002372, 0.009254, 0.793353, 0.0, 0.608761, -0.607927, -0.052336, 0.792266),
        "camera-rgb": (0.056, 0.007121, 0.012883, 1.0, 0.0, 0.0, 0.0, -0.130526, 0.991445),
        "camera-et-left": (0.054298, -0.0185, 0.00621, 0.034478, -0.508118, -0.860597, -0.674245, 0.623794, -0.395316),
        "camera-et-right": (-0.054298, -0.0185, 0.00621, -0.034478, -0.508118, -0.860597, 0.674245, 0.623794, -0.395316),
    },
    "DVT-L": {
        "camera-slam-left": (0.071351, 0.002372, 0.008454, 0.793353, 0.0, -0.608761, 0.607927, -0.052336, 0.792266),
        "camera-slam-right": (-0.071351, 0.002372, 0.008454, 0.793353, 0.0, 0.608761, -0.607927, -0.052336, 0.792266),
        "camera-rgb": (0.05825, 0.007186, 0.012096, 1.0, 0.0, 0.0, 0.0, -0.130526, 0.991445),
        "camera-et-left": (0.055753, -0.019589, 0.004786, 0.034096, -0.508436, -0.860424, -0.674299, 0.623745, -0.3953),
        "camera-et-right": (-0.055753, -0.019589, 0.004786, -0.034096, -0.508436, -0.860424, 0.674299, 0.623745, -0.3953),
    },
}


def _nearest_rotation(M: NDArray[np.float64]) -> NDArray[np.float64]:
    """The rotation closest to ``M`` in Frobenius norm, ``U diag(1, 1, det(U V^T)) V^T``."""
    U, _, Vt = np.linalg.svd(M)
    D = np.diag([1.0, 1.0, np.sign(np.linalg.det(U @ Vt))])
    return U @ D @ Vt


def _t_cpf_sensor(subtype: str, label: str) -> NDArray[np.float64]:
    table = _CAD.get(subtype)
    if table is None:
        raise CalibrationError(f"unknown device subtype {subtype!r}; expected one of {', '.join(DEVICE_SUBTYPES)}")
    row = table.get(label)
    if row is None:
        raise CalibrationError(f"no CAD pose for sensor {label!r}; known: {', '.join(sorted(table))}")
    t = np.array(row[:3])
    y = np.array(row[3:6]) / np.linalg.norm(row[3:6])
    z = np.array(row[6:9]) / np.linalg.norm(row[6:9])
    return make_pose(_nearest_rotation(np.column_stack([np.cross(y, z), y, z])), t)


def t_device_cpf(subtype: str = "DVT-S") -> NDArray[np.float64]:
    """``T_device_cpf`` (4x4) of Gen1 glasses of the given frame size."""
    return inverse(_t_cpf_sensor(subtype, ORIGIN_LABEL))


def t_device_sensor_cad(label: str, subtype: str = "DVT-S") -> NDArray[np.float64]:
    """Nominal (CAD) ``T_device_sensor`` (4x4) of a Gen1 sensor, e.g. ``camera-rgb``."""
    return t_device_cpf(subtype) @ _t_cpf_sensor(subtype, label)
