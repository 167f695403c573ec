"""``famhri gaze project``: MPS eye gaze -> RGB pixels, one CSV row per gaze row.

Output on stdout: ``tracking_timestamp_us,u,v`` with u, v to 6 decimals, empty
where the row has no pixel; the reason for each empty row goes to stderr
(``line L, t=T us: reason``). Without ``--reference-time-us`` each row is
projected into the RGB camera at its own time; with it (``--trajectory``
required) every row is re-expressed into the camera pose at T, with the
calibration record closest to T. Exit 0 when the files were read (empty rows
included), 2 for usage errors and unreadable or malformed files.
"""

from __future__ import annotations

import argparse
import sys
from typing import Any

import numpy as np

from famhri_rt.gaze.cad import DEVICE_SUBTYPES, t_device_cpf, t_device_sensor_cad
from famhri_rt.gaze.errors import GazeError
from famhri_rt.gaze.eyegaze_csv import GazeSchema, read_eyegaze
from famhri_rt.gaze.gaze_points import gaze_points
from famhri_rt.gaze.online_calibration import RGB_LABEL, read_online_calibration
from famhri_rt.gaze.reconstruct import project_rows
from famhri_rt.gaze.status import DepthSource, RowStatus, reason
from famhri_rt.gaze.trajectory import pose_at, read_trajectory

PROG = "famhri gaze project"


def register(subparsers: Any) -> None:
    """Add ``gaze`` (with its ``project`` subcommand) to the ``famhri`` parser."""
    gaze = subparsers.add_parser("gaze", help="Aria eye gaze: readers and projection",
                                 description="Aria eye-gaze tools.")
    sub = gaze.add_subparsers(dest="gaze_command", required=True, metavar="SUBCOMMAND")
    p = sub.add_parser("project", help="project MPS eye gaze into the RGB camera (CSV out)",
                       description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--eyegaze", required=True, metavar="CSV", help="MPS eye-gaze CSV (any generation)")
    p.add_argument("--calibration", required=True, metavar="JSONL", help="MPS online_calibration*.jsonl")
    p.add_argument("--trajectory", metavar="CSV", help="MPS closed_loop_trajectory.csv (needed by --reference-time-us)")
    p.add_argument("--device-subtype", choices=DEVICE_SUBTYPES, default="DVT-S",
                   help="Gen1 frame size, sets the CAD CPF (default DVT-S, as the MPS sample)")
    p.add_argument("--depth", type=float, default=1.0, metavar="M",
                   help="depth in metres for rows without one (default 1.0)")
    p.add_argument("--reference-time-us", type=int, metavar="T",
                   help="re-express every row into the RGB camera pose at time T (us)")
    p.add_argument("--extrinsics", choices=("calibrated", "cad"), default="calibrated",
                   help="RGB extrinsics: calibrated per record (default) or the CAD pose of the subtype")
    p.add_argument("--image-size", type=int, choices=(1408, 2880), default=1408,
                   help="RGB image size the pixels are for (default 1408; 2880 calibrations are rescaled)")
    p.add_argument("--vrs", metavar="VRS", help="take T_device_cpf from this recording's device calibration "
                   "(needed for Gen2 gaze; requires projectaria-tools)")
    p.set_defaults(func=run_project, _parser=p)


def _usage(args: argparse.Namespace, message: str) -> int:
    args._parser.print_usage(sys.stderr)
    print(f"{PROG}: error: {message}", file=sys.stderr)
    return 2


def run_project(args: argparse.Namespace) -> int:
    """Run ``famhri gaze project``; returns the exit code."""
    if args.reference_time_us is not None and args.trajectory is None:
        return _usage(args, "--reference-time-us needs --trajectory")
    if not args.depth > 0:
        return _usage(args, f"--depth must be positive, got {args.depth}")
    try:
        gaze = read_eyegaze(args.eyegaze)
        records = read_online_calibration(args.calibration)
        trajectory = read_trajectory(args.trajectory) if args.trajectory else None
        if args.vrs:
            from famhri_rt.gaze.vrs import read_device_calibration

            T_cpf = read_device_calibration(args.vrs).T_device_cpf
        elif gaze.schema is GazeSchema.GEN2:
            return _usage(args, "Gen2 eye gaze has no CAD CPF here: pass --vrs with the recording's VRS file")
        else:
            T_cpf = t_device_cpf(args.device_subtype)
        T_cam = t_device_sensor_cad(RGB_LABEL, args.device_subtype) if args.extrinsics == "cad" else None
        if args.reference_time_us is not None and pose_at(trajectory, args.reference_time_us) is None:
            lo, hi = trajectory.time_range_us
            return _usage(args, f"--reference-time-us {args.reference_time_us} has no head pose: "
                                f"the trajectory covers {lo}..{hi} us")
        points = gaze_points(gaze, default_depth_m=args.depth)
        result = project_rows(points.t_us, points.points_cpf, records, T_cpf,
                              image_size=(args.image_size, args.image_size), T_device_camera=T_cam,
                              trajectory=trajectory, reference_time_us=args.reference_time_us)
    except GazeError as exc:
        print(f"{PROG}: error: {exc}", file=sys.stderr)
        return 2
    status = np.where(points.valid, result.status, RowStatus.INVALID_GAZE)
    out = ["tracking_timestamp_us,u,v"]
    for i, t in enumerate(result.t_us):
        if status[i] == RowStatus.OK:
            out.append(f"{int(t)},{result.uv[i, 0]:.6f},{result.uv[i, 1]:.6f}")
        else:
            out.append(f"{int(t)},,")
            print(f"{args.eyegaze}:{int(gaze.lines[i])}: t={int(t)} us: {reason(int(status[i]))}", file=sys.stderr)
    sys.stdout.write("\n".join(out) + "\n")
    defaulted = int(np.sum(points.depth_source == DepthSource.DEFAULT))
    if defaulted:
        print(f"{PROG}: {defaulted} of {len(gaze)} rows had no depth: used {args.depth} m", file=sys.stderr)
    return 0
