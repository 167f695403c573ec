"""The static set: table, robot mount, floor, light, cameras and render settings.

The table top is a textured box whose top face is the plane ``z = TABLE_HEIGHT``
(see :mod:`.table`); the mount under the robot and the floor 0.75 m below are
plain. One directional light casts shadows (1024 px shadow map: about 25 ms of
a 1280 x 720 frame; robot geoms cast none, their coarse meshes would shade
themselves in blotches). The offscreen buffer fits the larger camera image.

Cameras: ``robot_camera`` fixed on the world body; ``glasses_camera`` on the
mocap body ``glasses_head``, moved by writing ``data.mocap_pos/quat`` (a camera
on the static world body is not recomputed once sleeping is enabled).
"""

from __future__ import annotations

import mujoco

from . import cameras, textures
from .table import FLOOR_Z, MOUNT_X, MOUNT_Y, TABLE_HEIGHT, TABLE_THICKNESS, TABLE_X, TABLE_Y

ROBOT_CAMERA = "robot_camera"
GLASSES_CAMERA = "glasses_camera"
GLASSES_HEAD = "glasses_head"


def add_stage(spec: mujoco.MjSpec) -> None:
    """Add the table, the robot mount, the floor, the light and the render settings."""
    img = textures.table_texture()
    tex = spec.add_texture(name="table", type=mujoco.mjtTexture.mjTEXTURE_2D, width=img.shape[1],
                           height=img.shape[0], nchannel=3)
    tex.data = img.tobytes()
    mat = spec.add_material(name="table", specular=0.1, shininess=0.1)
    mat.textures[mujoco.mjtTextureRole.mjTEXROLE_RGB] = "table"
    fl = textures.floor_texture()
    ftex = spec.add_texture(name="floor", type=mujoco.mjtTexture.mjTEXTURE_2D, width=fl.shape[1],
                            height=fl.shape[0], nchannel=3)
    ftex.data = fl.tobytes()
    fmat = spec.add_material(name="floor", texrepeat=[8, 8], texuniform=True)
    fmat.textures[mujoco.mjtTextureRole.mjTEXROLE_RGB] = "floor"
    w = spec.worldbody
    hx, hy, ht = (TABLE_X[1] - TABLE_X[0]) / 2, (TABLE_Y[1] - TABLE_Y[0]) / 2, TABLE_THICKNESS / 2
    w.add_geom(name="table", type=mujoco.mjtGeom.mjGEOM_BOX, size=[hx, hy, ht], material="table",
               pos=[(TABLE_X[0] + TABLE_X[1]) / 2, (TABLE_Y[0] + TABLE_Y[1]) / 2, TABLE_HEIGHT - ht])
    mx, my = (MOUNT_X[1] - MOUNT_X[0]) / 2, (MOUNT_Y[1] - MOUNT_Y[0]) / 2
    mh = (TABLE_HEIGHT - FLOOR_Z) / 2
    w.add_geom(name="mount", type=mujoco.mjtGeom.mjGEOM_BOX, size=[mx, my, mh], rgba=[0.2, 0.2, 0.22, 1],
               pos=[(MOUNT_X[0] + MOUNT_X[1]) / 2, (MOUNT_Y[0] + MOUNT_Y[1]) / 2, TABLE_HEIGHT - mh])
    w.add_geom(name="floor", type=mujoco.mjtGeom.mjGEOM_PLANE, size=[4, 4, 0.1], pos=[0, 0, FLOOR_Z],
               material="floor")
    w.add_light(name="sun", pos=[0.9, 0.4, 2.0], dir=[-0.3, -0.15, -1.0],
                type=mujoco.mjtLightType.mjLIGHT_DIRECTIONAL, diffuse=[0.65, 0.65, 0.62],
                ambient=[0.25, 0.25, 0.25], specular=[0.1, 0.1, 0.1], castshadow=True)
    spec.visual.headlight.diffuse = [0.35, 0.35, 0.35]
    spec.visual.headlight.ambient = [0.15, 0.15, 0.15]
    spec.visual.global_.offwidth = max(cameras.ROBOT_INTRINSICS.width, cameras.GLASSES_INTRINSICS.width)
    spec.visual.global_.offheight = max(cameras.ROBOT_INTRINSICS.height, cameras.GLASSES_INTRINSICS.height)
    spec.visual.map.znear = 0.005
    spec.visual.map.zfar = 4.0
    spec.visual.quality.shadowsize = 1024


def add_cameras(spec: mujoco.MjSpec) -> None:
    """Add the fixed robot camera and the glasses camera on its mocap head."""
    T = cameras.robot_camera_pose()
    spec.worldbody.add_camera(name=ROBOT_CAMERA, pos=T[:3, 3].tolist(), quat=cameras.mujoco_camera_quat(T).tolist(),
                              fovy=cameras.ROBOT_INTRINSICS.fovy_deg)
    G = cameras.glasses_pose(cameras.HeadPose())
    head = spec.worldbody.add_body(name=GLASSES_HEAD, mocap=True, pos=G[:3, 3].tolist(),
                                   quat=cameras.mujoco_camera_quat(G).tolist())
    head.add_camera(name=GLASSES_CAMERA, fovy=cameras.GLASSES_INTRINSICS.fovy_deg)
