"""The display model without GL: the hanging body placed on its bar from its joint angles, cameras that keep
the moving parts in the image (MuJoCo's own projection), the view facing the motion, the tension scale."""

import math

import numpy as np
import pytest
from render_projection import project

from aic_common.constants import KGF
from aic_render.colours import TensionScale
from aic_render.scene import DisplayModel, fit_camera, geom_ends, moving_points, view_facing_motion
from kengoro_description import load_description
from kengoro_sim.simulation import MuscleRobotSim

PANEL = 320


def test_the_scale_runs_from_t_bias_blue_to_the_load_cell_limit_red():
    scale = TensionScale.of(load_description('elbow'))
    assert scale.low / KGF == pytest.approx(2.0)       # T_bias of the paper
    assert scale.high / KGF == pytest.approx(55.0, abs=0.01)     # Kengoro's load cell
    np.testing.assert_allclose(scale.rgb([scale.low, scale.high]), [[0.15, 0.40, 1.00], [1.0, 0.0, 0.0]])
    # Below T_bias and above the limit: the ends' colours.
    np.testing.assert_allclose(scale.rgb([0.0, 2 * scale.high]), [[0.15, 0.40, 1.00], [1.0, 0.0, 0.0]])
    # 30 kgf, the heat threshold: 52.8 % of the way from 2 to 55 kgf, 5.7 % from yellow (50 %) to red.
    f = (30.0 * KGF - scale.low) / (scale.high - scale.low)
    w = (f - 0.5) / 0.5
    np.testing.assert_allclose(scale.rgb(30.0 * KGF), [1.0, 0.85 * (1 - w), 0.0])
    assert scale.rgb8(scale.high).tolist() == [255, 0, 0]


def test_the_hanging_body_is_drawn_with_its_hands_on_the_bar_below_which_it_hangs():
    """From the joint angles alone (the recording has no pelvis), after 0.6 s of the sim hanging in safe
    hold: the hands on their bar points (the sim's grasps hold them within a few mm), the centre of mass
    straight below the bar, the pelvis within the sim's swing about the bar (+-2.5 cm) of the sim's."""
    description = load_description('body')
    sim = MuscleRobotSim(description)
    for _ in range(300):
        sim.step(None, 0.002)
    display = DisplayModel(description, 1.0)
    display.set_joints(description.joint_names, sim.joint_positions)
    model, data = display.model, display.data
    for hand in ('right_hand', 'left_hand'):
        gap = np.linalg.norm(data.site(f'grasp_{hand}').xpos - data.site(f'bar_{hand}').xpos)
        assert gap < 0.005, (hand, gap)
    body = np.flatnonzero(model.body_rootid == model.body('pelvis').id)
    com = model.body_mass[body] @ data.xipos[body] / model.body_mass[body].sum()
    bar = data.site('bar_right_hand').xpos
    assert abs(com[0] - bar[0]) < 1e-3 and com[2] < bar[2] - 0.5
    assert np.linalg.norm(data.body('pelvis').xpos - sim.data.body('pelvis').xpos) < 0.04


@pytest.mark.parametrize('model_name, joints, sweep_deg, view', [
    ('elbow', ['elbow_pitch'], [0.0, -120.0], 'side'),
    ('arm', ['shoulder_abduction', 'scapula_upward_rotation'], [0.0, 60.0], 'front'),
])
def test_the_camera_keeps_every_moving_part_in_the_image_and_faces_the_motion(model_name, joints, sweep_deg, view):
    """Over a flexion of the elbow and an abduction of the arm: the view faces the plane of the motion, and
    the ends of every geom that moves project inside the image at every posture, in both views."""
    description = load_description(model_name)
    display = DisplayModel(description, 1.0)
    postures = [(joints, [math.radians(a) * (2.0 if j == 'shoulder_abduction' else 1.0) for j in joints])
                for a in np.linspace(*sweep_deg, 13)]
    points = moving_points(display, postures)
    assert view_facing_motion(points) == view
    ends = []
    for names, angles in postures:
        display.set_joints(names, angles)
        ends.append(geom_ends(display.model, display.data))
    moving = np.ptp(np.array(ends), axis=0).max(axis=(1, 2)) > 0.01
    assert np.any(moving)
    for camera_view in ('front', 'side'):
        camera = fit_camera(display.model, points, camera_view)
        seen = []
        for (names, angles), posture_ends in zip(postures, ends):
            display.set_joints(names, angles)
            pixels = project(display.model, display.data, camera, PANEL, PANEL, posture_ends[moving].reshape(-1, 3))
            assert np.all((pixels >= 0) & (pixels <= PANEL)), (camera_view, angles, pixels)
            seen.append(pixels)
        if camera_view == view:
            # ... and seen in its plane, the motion fills the image, not a corner of it.
            assert np.ptp(np.concatenate(seen), axis=0).max() > 0.6 * PANEL
