"""The MJCF importer (mjcf_import.py) against MuJoCo itself: the imported geometric model's lengths and moment
arms are MuJoCo's of the MJCF's via-point route (its tendons through their sites only), the imported actual
robot's are MuJoCo's of the original wrapped model, and its dynamics (mass matrix, gravity) are the
original's. Every element the description cannot represent is refused by name, nothing half-imported."""

import re
from pathlib import Path

import mujoco
import myo_sim
import numpy as np
import pytest
from tendon_probe import mujoco_lengths

from kengoro_description import GeometricModel, build_mjcf, load_description, mjcf_import
from kengoro_description.description import parse_description
from kengoro_description.mjcf_import import ImportRefused, import_model

MYO_ELBOW = myo_sim.MODELS_DIR / 'legacy' / 'elbow' / 'myoelbow_1dof6muscles.xml'


@pytest.fixture(scope='module')
def original():
    return mujoco.MjModel.from_xml_path(str(MYO_ELBOW))


@pytest.fixture(scope='module')
def imported():
    return load_description('myo_elbow')


def sweep(description, n=91):
    return np.linspace(description.joint_lower, description.joint_upper, n)


def original_lengths(model, joint_names, postures):
    """MuJoCo's tendon lengths (m) and moment arms (m/rad) of ``model`` over the postures."""
    data = mujoco.MjData(model)
    address = [model.joint(n).qposadr[0] for n in joint_names]
    lengths, moments = [], []
    dense = np.zeros((model.ntendon, model.nv))
    for q in postures:
        data.qpos[:] = model.qpos0
        data.qpos[address] = q
        mujoco.mj_kinematics(model, data)
        mujoco.mj_comPos(model, data)
        mujoco.mj_tendon(model, data)
        mujoco.mju_sparse2dense(dense, data.ten_J, model.ten_J_rownnz, model.ten_J_rowadr, model.ten_J_colind)
        lengths.append(data.ten_length.copy())
        moments.append(dense[:, [model.joint(n).dofadr[0] for n in joint_names]].copy())
    return np.array(lengths), np.array(moments)


def via_point_model(original):
    """The original MJCF with every tendon replaced by one through its sites only (the wraps left out), built
    by MuJoCo's own spec from the site names of the compiled original."""
    spec = mujoco.MjSpec.from_file(str(MYO_ELBOW))
    for t in range(original.ntendon):
        tendon = spec.add_tendon(name=f'via_{original.tendon(t).name}')
        for w in range(original.tendon_adr[t], original.tendon_adr[t] + original.tendon_num[t]):
            if original.wrap_type[w] == mujoco.mjtWrap.mjWRAP_SITE:
                tendon.wrap_site(original.site(int(original.wrap_objid[w])).name)
    model = spec.compile()
    return model, [model.tendon(f'via_{original.tendon(t).name}').id for t in range(original.ntendon)]


def test_myo_elbow_imports_its_hinge_and_six_muscles(imported, original):
    assert imported.joint_names == [original.joint(0).name]
    assert imported.joint_lower[0] == pytest.approx(original.jnt_range[0, 0])
    assert imported.joint_upper[0] == pytest.approx(original.jnt_range[0, 1])
    assert len(imported.muscles) == original.nu == 6
    sites = [sum(original.wrap_type[original.tendon_adr[t]:original.tendon_adr[t] + original.tendon_num[t]] ==
                 mujoco.mjtWrap.mjWRAP_SITE) for t in range(original.ntendon)]
    assert [len(m.route) for m in imported.muscles] == sites
    assert len(imported.actual_robot.wraps) == original.nwrap - sum(sites)


def test_geometric_model_is_mujocos_via_point_route(imported, original):
    model, tendons = via_point_model(original)
    postures = sweep(imported)
    lengths, moments = original_lengths(model, imported.joint_names, postures)
    gm = GeometricModel(imported)
    ours = np.array([gm.muscle_lengths(q) for q in postures])
    jacobian = np.array([gm.muscle_jacobian(q) for q in postures])
    # The imported frames are rotated and written with 9 significant digits: 1e-9 m is that precision.
    assert np.max(np.abs(ours - lengths[:, tendons])) < 1e-9
    assert np.max(np.abs(jacobian - moments[:, tendons])) < 1e-8
    # ... and the generated geometric MJCF agrees with both.
    generated, _ = mujoco_lengths(build_mjcf(imported, 'geometric'), postures)
    assert np.max(np.abs(generated - ours)) < 1e-9


def test_actual_robot_lengths_are_the_original_wrapped_tendons(imported, original):
    postures = sweep(imported)
    lengths, moments = original_lengths(original, imported.joint_names, postures)
    actual = mujoco.MjModel.from_xml_string(build_mjcf(imported, 'actual', 1.0))
    ours, our_moments = original_lengths(actual, imported.joint_names, postures)
    assert np.max(np.abs(ours - lengths)) < 1e-9
    assert np.max(np.abs(our_moments - moments)) < 1e-8
    # The wraps matter: the via-point route differs from the wrapped path by millimetres somewhere.
    via = np.array([GeometricModel(imported).muscle_lengths(q) for q in postures])
    assert np.max(np.abs(via - lengths)) > 1e-3


def test_imported_dynamics_are_the_originals(imported, original):
    # Mass matrix (inertia about the hinge plus armature) and gravity torque at zero velocity, over the range.
    actual = mujoco.MjModel.from_xml_string(build_mjcf(imported, 'actual', 1.0))
    for model in (original, actual):
        assert model.nv == 1
    for q in sweep(imported, 7):
        out = []
        for model in (original, actual):
            data = mujoco.MjData(model)
            data.qpos[:] = q
            mujoco.mj_forward(model, data)
            inertia = np.zeros((1, 1))
            mujoco.mj_fullM(model, data, inertia)
            out.append((inertia[0, 0], data.qfrc_bias[0]))
        assert out[1] == pytest.approx(out[0], rel=1e-7, abs=1e-9)
    joint = imported.joints[0]
    assert (joint.damping, joint.armature) == (original.dof_damping[0], original.dof_armature[0])


def test_importer_knows_no_names_of_myo_elbow(original):
    source = Path(mjcf_import.__file__).read_text()
    names = set()
    for kind, count in (('body', original.nbody), ('joint', original.njnt), ('tendon', original.ntendon),
                        ('actuator', original.nu), ('site', original.nsite), ('geom', original.ngeom)):
        names |= {getattr(original, kind)(i).name for i in range(count)}
    names = {n for n in names if len(n) > 3 and n != 'world'}
    found = sorted(n for n in names if re.search(re.escape(n), source, re.IGNORECASE))
    assert not found


# --- Refusals: a small valid model, and one unsupported element added to it per case ------------------------

def mini(body_extra='', lower_joint='<joint name="hinge" type="hinge" axis="0 1 0" range="-2 0.1"/>',
         tendon_extra='', sites='<site site="origin"/><site site="insertion"/>', top='', extra='', world_extra='',
         actuator='muscle'):
    return f"""<mujoco>
  {top}
  <worldbody>
    <body name="upper" pos="0 0 1">
      <inertial pos="0 0 -0.1" mass="1" diaginertia="0.01 0.01 0.001"/>
      <site name="origin" pos="0.02 0 -0.1"/>
      <site name="anchor" pos="0.02 0 -0.15"/>
      <geom name="cover" type="cylinder" size="0.02 0.03" pos="0 0 -0.3" zaxis="0 1 0" contype="0" conaffinity="0"/>
      <site name="side" pos="0.05 0 -0.3"/>
      <body name="lower" pos="0 0 -0.3">
        {lower_joint}
        <inertial pos="0 0 -0.1" mass="1" diaginertia="0.01 0.01 0.001"/>
        <site name="insertion" pos="0.02 0 -0.05"/>
        <site name="insertion2" pos="-0.02 0 -0.05"/>
      </body>
      {body_extra}
    </body>
    {world_extra}
  </worldbody>
  <tendon>
    <spatial name="wire" {tendon_extra}>{sites}</spatial>
  </tendon>
  <actuator><{actuator} name="flexor" tendon="wire"/></actuator>
  {extra}
</mujoco>"""


def import_xml(xml):
    return import_model(mujoco.MjModel.from_xml_string(xml), 'test')


def test_the_mini_model_imports_and_keeps_its_wrap():
    raw = import_xml(mini(sites='<site site="origin"/><geom geom="cover" sidesite="side"/><site site="insertion"/>'))
    description = parse_description({'name': 'mini', **raw, 'module': load_description('elbow').module.__dict__})
    assert description.muscle_names == ['flexor']
    assert [w.obstacle for w in description.actual_robot.wraps] == ['cover']


REFUSED = {
    'ball joint': (dict(body_extra='<body name="loose"><joint name="shoulder" type="ball"/><geom size="0.01" '
                                   'contype="0" conaffinity="0"/></body>'), 'joint shoulder: a ball joint'),
    'slide joint': (dict(body_extra='<body name="loose"><joint name="slider" type="slide" axis="0 0 1" '
                                    'range="0 0.1"/><geom size="0.01" contype="0" conaffinity="0"/></body>'),
                    'joint slider: a slide joint'),
    'free joint': (dict(world_extra='<body name="loose"><freejoint name="floating"/><geom size="0.01" '
                                    'contype="0" conaffinity="0"/></body>'), 'joint floating: a free joint'),
    'unlimited hinge': (dict(lower_joint='<joint name="hinge" type="hinge" axis="0 1 0" limited="false"/>'),
                        'joint hinge: a hinge without a range'),
    'joint spring': (dict(lower_joint='<joint name="hinge" axis="0 1 0" range="-2 0.1" stiffness="3"/>'),
                     'joint hinge: a joint spring'),
    'joint friction': (dict(lower_joint='<joint name="hinge" axis="0 1 0" range="-2 0.1" frictionloss="0.2"/>'),
                       'joint hinge: joint friction'),
    'reference angle': (dict(lower_joint='<joint name="hinge" axis="0 1 0" range="-2 0.1" ref="0.3"/>'),
                        'joint hinge: reference angle'),
    'two hinge anchors': (dict(lower_joint='<joint name="a" axis="0 1 0" range="-2 0.1"/><joint name="b" '
                                           'axis="1 0 0" range="-1 1" pos="0 0 -0.1"/>'),
                          'body lower: hinges at different anchors'),
    'equality': (dict(lower_joint='<joint name="a" axis="0 1 0" range="-2 0.1"/><joint name="b" axis="1 0 0" '
                                  'range="-1 1"/>', extra='<equality><joint name="coupling" joint1="a" joint2="b"/>'
                                                          '</equality>'),
                 'equality coupling: a joint constraint'),
    'fixed tendon': (dict(extra='<tendon><fixed name="sum"><joint joint="hinge" coef="1"/></fixed></tendon>'),
                     'tendon sum: a fixed tendon'),
    'pulley': (dict(sites='<site site="origin"/><site site="insertion"/><pulley divisor="2"/><site site="origin"/>'
                          '<site site="insertion2"/>'), 'tendon wire: a pulley'),
    'tendon spring': (dict(tendon_extra='stiffness="100"'), 'tendon wire: a tendon spring'),
    'tendon limit': (dict(tendon_extra='limited="true" range="0 0.5"'), 'tendon wire: a tendon length limit'),
    'tendon over no joint': (dict(sites='<site site="origin"/><site site="anchor"/>', actuator='general'),
                             'tendon wire: crosses no joint'),
    'joint motor': (dict(extra='<actuator><motor name="torque" joint="hinge"/></actuator>'),
                    'actuator torque: acts on a joint, site or body'),
    'contact': (dict(body_extra='<geom name="bone" size="0.02" pos="0 0 -0.5"/><body name="hand" pos="0 0 -0.5">'
                                '<joint name="wrist" axis="0 1 0" range="-1 1"/><geom name="palm" size="0.02"/>'
                                '</body>'), 'geom bone: can collide with geom palm'),
    'gravity': (dict(top='<option gravity="0 0 -1.6"/>'), 'option gravity'),
}


def test_a_model_without_wires_is_refused():
    with pytest.raises(ImportRefused, match='no spatial tendon across a joint'):
        import_xml('<mujoco><worldbody><body name="arm"><joint name="hinge" axis="0 1 0" range="-1 1"/>'
                   '<geom size="0.1" contype="0" conaffinity="0"/></body></worldbody></mujoco>')


@pytest.mark.parametrize('case', sorted(REFUSED))
def test_unsupported_element_is_refused_by_name(case):
    arguments, message = REFUSED[case]
    xml = mini(**arguments)
    mujoco.MjModel.from_xml_string(xml)   # MuJoCo itself accepts the model
    with pytest.raises(ImportRefused) as refused:
        import_xml(xml)
    assert len(refused.value.elements) == 1, refused.value.elements
    assert refused.value.elements[0].startswith(message), refused.value.elements


def test_every_unsupported_element_is_named_at_once():
    xml = mini(lower_joint='<joint name="shoulder" type="ball"/>', tendon_extra='stiffness="100"', actuator='general')
    with pytest.raises(ImportRefused) as refused:
        import_xml(xml)
    assert [e.split(':')[0] for e in refused.value.elements] == ['joint shoulder', 'tendon wire', 'tendon wire']


@pytest.mark.parametrize('case', ['tendon spring', 'contact'])
def test_a_description_file_of_a_refused_model_loads_nothing(tmp_path, case):
    # Through the file path, which compiles the MJCF without the geoms the import does not need.
    arguments, message = REFUSED[case]
    mjcf = tmp_path / 'refused.xml'
    mjcf.write_text(mini(**arguments))
    robot = tmp_path / 'refused.yaml'
    robot.write_text(f'name: refused\nmjcf_import: {{path: {mjcf}, module_from: elbow}}\n')
    with pytest.raises(ImportRefused, match=message):
        load_description(str(robot))
