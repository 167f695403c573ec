"""``famhri scene``: print a scenario's scene JSON, optionally render both cameras.

    famhri scene S3 --seed 1                 # the DSL scene JSON on stdout
    famhri scene S3 --seed 1 --render OUT    # also OUT/S3_seed1_{robot,glasses}_{rgb,seg}.png

The scene holds ids, poses, sizes, robot-camera image boxes, the camera, the
flags, the workspace, the gripper and the TCP (see ``famhri_rt.dsl.scene``).
Exit 0 on success, 2 for bad arguments or an unwritable output folder.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any


def _head(text: str) -> tuple[float, float, float, float]:
    parts = [float(x) for x in text.split(",")]
    if len(parts) != 4:
        raise argparse.ArgumentTypeError("expected DISTANCE,HEIGHT,PITCH,YAW (m, m, deg, deg)")
    return parts[0], parts[1], parts[2], parts[3]


#: The paper's scenarios (``famhri_rt.sim.scenarios.SCENARIOS``; kept here so that
#: building the parser does not import MuJoCo).
SCENARIOS: tuple[str, ...] = ("S1", "S2", "S3", "S4")


def register(subparsers: Any) -> None:
    """Add the ``scene`` subcommand."""
    p = subparsers.add_parser("scene", help="print a simulated scenario's scene JSON; --render writes PNGs",
                              description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("scenario", choices=SCENARIOS, help="paper scenario")
    p.add_argument("--seed", type=int, default=0, help="layout seed (>= 0, default 0)")
    p.add_argument("--render", metavar="OUT_DIR", type=Path, help="write RGB and segmentation PNGs of both cameras")
    p.add_argument("--glasses", metavar="D,H,PITCH,YAW", type=_head, default=(0.45, 0.45, 55.0, 30.0),
                   help="glasses head pose: distance from the table centre (0.4-1.0 m), eye height above "
                        "the table (0.3-0.7 m), pitch down (30-60 deg), yaw from the robot camera (deg); "
                        "default 0.45,0.45,55,30")
    p.add_argument("--indent", type=int, default=2, help="JSON indent (default 2; 0 for one line)")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Build the world, print its scene, render if asked."""
    if args.seed < 0:
        print("famhri scene: --seed must be >= 0", file=sys.stderr)
        return 2
    from famhri_rt.sim.cameras import HeadPose

    head = HeadPose(*args.glasses)
    try:
        head.check()
    except ValueError as exc:
        print(f"famhri scene: {exc}", file=sys.stderr)
        return 2
    from famhri_rt.sim.perception import current_scene
    from famhri_rt.sim.world import build_world

    world = build_world(args.scenario, args.seed)
    scene = current_scene(world)
    print(scene.model_dump_json(indent=args.indent or None))
    if args.render is not None:
        try:
            for path in render_pngs(world, args.render, f"{args.scenario}_seed{args.seed}", head):
                print(f"wrote {path}", file=sys.stderr)
        except OSError as exc:
            print(f"famhri scene: {exc}", file=sys.stderr)
            return 2
    return 0


def render_pngs(world: Any, out_dir: Path, stem: str, head: Any) -> list[Path]:
    """Write ``{stem}_{camera}_{rgb,seg}.png`` for both cameras; returns the paths."""
    from famhri_rt.sim.overlay import overlay, write_png
    from famhri_rt.sim.perception import detect
    from famhri_rt.sim.render import Renderer, place_glasses

    place_glasses(world, head)
    paths = []
    with Renderer(world) as r:
        for cam in ("robot", "glasses"):
            rgb = r.rgb(cam)
            dets = detect(world, r.segmentation(cam))
            paths.append(write_png(out_dir / f"{stem}_{cam}_rgb.png", rgb))
            paths.append(write_png(out_dir / f"{stem}_{cam}_seg.png", overlay(rgb, dets)))
    return paths
