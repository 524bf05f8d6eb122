"""Where MuJoCo puts a world point in an image: the tests' independent check of what the renderer drew.

The camera is the one MuJoCo's own scene update makes (``mjv_updateScene``: position, axes and frustum of
the OpenGL camera; a mono image is drawn from the average of the two eyes, ``mjv_averageCamera``, as
``mjr_render`` does), projected the way ``mjr_render`` sets up its frustum (the half-width from the
viewport's aspect). Occlusion by geoms is MuJoCo's ray cast (``mj_ray``, which sees geoms, not the wires)."""

import mujoco
import numpy as np


def camera_from_report(entry: dict) -> mujoco.MjvCamera:
    """The free camera a video.json ``cameras`` entry describes."""
    camera = mujoco.MjvCamera()
    camera.type = mujoco.mjtCamera.mjCAMERA_FREE
    camera.lookat[:] = entry['lookat']
    camera.distance, camera.azimuth, camera.elevation = entry['distance'], entry['azimuth'], entry['elevation']
    return camera


def project(model, data, camera, width: int, height: int, points) -> np.ndarray:
    """(n, 2) pixel (column, row) of world ``points`` (m), row 0 at the top; NaN behind the camera."""
    scene = mujoco.MjvScene(model, maxgeom=10000)
    mujoco.mjv_updateScene(model, data, mujoco.MjvOption(), None, camera, mujoco.mjtCatBit.mjCAT_ALL, scene)
    gl = mujoco.mjv_averageCamera(scene.camera[0], scene.camera[1])
    pos, forward, up = np.array(gl.pos), np.array(gl.forward), np.array(gl.up)
    right = np.cross(forward, up)
    half_height = 0.5 * (gl.frustum_top - gl.frustum_bottom)
    half_width = half_height * width / height
    relative = np.atleast_2d(points) - pos
    depth = relative @ forward
    x = gl.frustum_near * (relative @ right) / depth - gl.frustum_center
    y = gl.frustum_near * (relative @ up) / depth - 0.5 * (gl.frustum_top + gl.frustum_bottom)
    pixels = np.stack([(x / half_width + 1.0) * 0.5 * width, (1.0 - (y / half_height + 1.0) * 0.5) * height], 1)
    pixels[depth <= 0] = np.nan
    return pixels


def visible(model, data, camera, points) -> np.ndarray:
    """Per world point (m): no geom lies between the camera and it (MuJoCo's ray cast)."""
    scene = mujoco.MjvScene(model, maxgeom=10000)
    mujoco.mjv_updateScene(model, data, mujoco.MjvOption(), None, camera, mujoco.mjtCatBit.mjCAT_ALL, scene)
    eye = np.array(mujoco.mjv_averageCamera(scene.camera[0], scene.camera[1]).pos, dtype=float)
    result = []
    geom = np.zeros(1, dtype=np.int32)
    for point in np.atleast_2d(points):
        direction = point - eye
        distance = np.linalg.norm(direction)
        hit = mujoco.mj_ray(model, data, eye, direction / distance, None, 1, -1, geom)
        result.append(hit < 0 or hit > distance - 1e-4)
    return np.array(result)
