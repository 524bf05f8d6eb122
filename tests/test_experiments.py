"""Whole-graph runs in lockstep through run_experiment (in the launcher's layout, as in the demo)."""

import json
from pathlib import Path

import av
import numpy as np
import pytest
from graph_runs import (
    ROOT,
    assert_bags_equal_tick_by_tick,
    assert_every_tick_recorded,
    other_layout,
    run_experiment,
    write_experiment,
)

from aic_bags.reader import read_bag
from aic_common.constants import KGF
from kengoro_description import GeometricModel, load_description


@pytest.fixture(scope='module')
def short_runs(tmp_path_factory):
    """The short elbow flexion (0 to -90 deg), JAIC and MSC, with the nominal model error."""
    out = tmp_path_factory.mktemp('short_elbow')
    summary = run_experiment(ROOT / 'tests/experiments/short_elbow.yaml', out, video=True)
    return out, summary


def test_the_recorder_keeps_every_tick_of_every_topic(short_runs):
    """Lockstep: every per-tick topic's bag holds every tick the sim published (3.7 s at 500 Hz), counted
    from the bag's own messages, and the recorder's accounting agrees; the analysis finds no gap either."""
    out, summary = short_runs
    for controller in ('jaic', 'msc'):
        assert assert_every_tick_recorded(out / f'{controller}.mcap', summary['duration']) >= 1850, controller
        assert summary['controllers'][controller]['missing_ticks'] == {}, controller
        assert summary['controllers'][controller]['recorder']['lockstep'], controller


def test_the_run_renders_its_video_and_a_still_per_step(short_runs):
    """As a user's run does: after the analysis, the video of both controllers from the bags and the still
    at the end of the step, named as the summary names it."""
    out, summary = short_runs
    report = json.loads((out / 'video.json').read_text())
    with av.open(str(out / 'short_elbow.mp4')) as container:
        frames = sum(1 for _ in container.decode(video=0))
    assert frames == report['frames'] == 112      # 3.7 s of sim time, a frame every 1/30 s from 0
    assert report['controllers'] == ['jaic', 'msc'] and report['views'] == ['side']
    assert [s['label'] for s in report['stills']] == [step['label'] for step in summary['controllers']['jaic']['steps']]
    assert [Path(s['file']).name for s in report['stills']] == ['short_elbow_1_step-1.png']
    assert (out / 'stills' / 'short_elbow_1_step-1.png').is_file()


def test_jaic_inhibits_the_triceps_msc_keeps(short_runs):
    """MSC follows the geometric model's triceps length, which the wrapped real triceps cannot reach: both
    sides pull (the paper's state 13); JAIC inhibits the triceps. Since the model's triceps runs over its
    relay (issue 28) it follows the wire over the elbow cover down to -50.7 deg, and the wrap adds only
    3.58 mm at -90 deg (by hand, test_geometric_model.py; 11.6 mm before, when MSC's triceps pulled more
    than 8 kgf here). So MSC's triceps pulls more than JAIC's, but by at most k times that excess over
    T_bias: 2 kgf + 10 kgf/cm x 0.358 cm = 5.6 kgf. The paper's internal tension shows further into the
    flexion (docs/elbow_model.md, the elbow_far table)."""
    _, summary = short_runs
    jaic, msc = summary['controllers']['jaic'], summary['controllers']['msc']
    assert jaic['complete'] and msc['complete']
    jaic_triceps = jaic['peak_tension_per_muscle_kgf']['triceps_brachii']
    msc_triceps = msc['peak_tension_per_muscle_kgf']['triceps_brachii']
    assert jaic_triceps < msc_triceps < 2.0 + 10.0 * 0.358
    assert jaic['peak_cocontraction_kgf'] < msc['peak_cocontraction_kgf']
    # T_bias is 2 kgf; the inhibited triceps rises above it only while the flexors accelerate the forearm
    # (the current controller's velocity damping resists the wire being pulled out).
    assert jaic['peak_cocontraction_kgf'] < 5.0
    assert jaic_triceps < 5.0
    # The flexion's roles (the paper's rule for its direction) on most ticks of the move.
    assert min(jaic['steps'][0]['role_share'].values()) > 0.8
    # JAIC reaches the target within a few degrees.
    assert abs(jaic['tracking_error'][-1]['error_deg']['elbow_pitch']) < 5.0


def test_a_lockstep_run_in_the_other_layout_is_identical_tick_by_tick(short_runs, tmp_path):
    """A second JAIC run of the same experiment, with the controllers in one process if the first had each in
    its own or the other way round (launch_graph.sh --layout), gives bitwise the same bag, tick by tick: the
    same run twice, whichever nodes share a process."""
    first_dir, _ = short_runs
    run_experiment(ROOT / 'tests/experiments/short_elbow.yaml', tmp_path, controllers=['jaic'], layout=other_layout())
    assert_bags_equal_tick_by_tick(first_dir / 'jaic.mcap', tmp_path / 'jaic.mcap', min_ticks=1000)


def test_zero_model_error_builds_no_internal_tension(tmp_path):
    """With an actual robot equal to the geometric model, even MSC (every muscle stiff) does not make the
    antagonists fight: the co-contraction stays near T_bias."""
    experiment = write_experiment(tmp_path, 'short_elbow', 'zero_error', model_error_scale=0.0)
    summary = run_experiment(experiment, tmp_path / 'out', controllers=['msc', 'jaic'])
    for controller in ('msc', 'jaic'):
        result = summary['controllers'][controller]
        assert result['complete']
        # T_bias is 2 kgf; with the nominal model error MSC reaches about 10 kgf on this move.
        assert result['peak_cocontraction_kgf'] < 4.0, controller
        assert abs(result['tracking_error'][-1]['error_deg']['elbow_pitch']) < 5.0, controller


def test_jaic_roles_follow_an_extension(tmp_path):
    """The paper's rule on a flexion and then an extension: the flexors are the agonists of the first move
    and the triceps of the second (it was inhibited for the whole run while a 5 deg deadband froze the
    decision of the first move). The rule keeps its reversal when the forearm gets ahead of the falling
    target, so the extension's share is below the flexion's; a frozen decision would give 0 %."""
    summary = run_experiment(ROOT / 'tests/experiments/short_elbow_extend.yaml', tmp_path)
    flexion, extension = summary['controllers']['jaic']['steps']
    assert min(flexion['role_share'].values()) > 0.8, flexion
    assert extension['role_share']['triceps_brachii'] > 0.5, extension
    bag = read_bag(tmp_path / 'jaic.mcap')
    stiffness = bag['/muscle_stiffness']
    triceps = stiffness.column('stiffness', 'triceps_brachii')
    in_extension = (stiffness.t > 2.8) & (stiffness.t < 3.45)
    assert np.max(triceps[in_extension]) > 0.3 * 9806.65   # the triceps' K ramps up as an agonist
    assert np.max(triceps[(stiffness.t > 0.3) & (stiffness.t < 1.7)]) < 0.05 * 9806.65   # inhibited in the flexion
    assert abs(extension['final_error_deg']) < 5.0


def test_jaic_load_lowers_the_forearm_on_its_flexors(tmp_path):
    """A slow extension the way gravity pulls (-90 to -30 deg at 20 deg/s): the paper's rule inhibits the
    flexors that hold the forearm up and makes the triceps the agonist; jaic_load keeps the flexors as its
    agonists (the holding torque outweighs the small error), so they pay out along their target lengths and
    the forearm follows the target instead of falling ahead of it."""
    summary = run_experiment(ROOT / 'tests/experiments/short_elbow_lower.yaml', tmp_path)
    jaic, load = (summary['controllers'][c]['steps'][1] for c in ('jaic', 'jaic_load'))
    # The paper's rule makes the triceps the agonist until the forearm runs ahead of the falling target and
    # hands the flexors back: since the triceps' relay re-drew the flexors' attachment offsets (issue 28)
    # that happens after 0.7 s, so on 10 % of the lowering's ticks (measured); jaic_load never does.
    assert load['role_share']['triceps_brachii'] < min(0.2, jaic['role_share']['triceps_brachii'])
    assert load['peak_speed_deg_s'] < jaic['peak_speed_deg_s']
    # Both keep the triceps inhibited through the lowering now, so their co-contraction is the same T_bias-level
    # pull (2.297 kgf, equal to 1e-6 kgf: measured); jaic_load's must not be larger.
    assert load['cocontraction_kgf'] <= jaic['cocontraction_kgf'] + 0.01
    assert abs(load['final_error_deg']) < 5.0
    stiffness = read_bag(tmp_path / 'jaic_load.mcap')['/muscle_stiffness']
    lowering = (stiffness.t > 3.0) & (stiffness.t < 5.7)
    assert np.min(stiffness.column('stiffness', 'brachialis')[lowering]) > 0.9 * 9806.65   # agonist throughout
    assert np.max(stiffness.column('stiffness', 'triceps_brachii')[lowering]) < 0.1 * 9806.65   # inhibited


def test_myo_elbow_flexes_through_the_graph(tmp_path):
    """MyoSuite's myoElbow, imported (docs/myo_elbow_model.md), through the same graph: it reaches the
    flexion, its flexors carry the forearm, and as its triceps' wrap error is under 1 mm up to 90 deg
    (the report), neither controller stretches the triceps past T_bias."""
    summary = run_experiment(ROOT / 'tests/experiments/short_myo_elbow.yaml', tmp_path)
    bias_kgf = 2.0   # the module's T_bias (models/elbow.yaml, which myo_elbow's modules are)
    for controller in ('jaic', 'msc'):
        result = summary['controllers'][controller]
        assert result['complete'], controller
        peaks = result['peak_tension_per_muscle_kgf']
        assert set(peaks) == {'TRIlong', 'TRIlat', 'TRImed', 'BIClong', 'BICshort', 'BRA'}
        assert max(peaks[m] for m in ('TRIlong', 'TRIlat', 'TRImed')) < 1.5 * bias_kgf, controller
        assert max(peaks['BIClong'], peaks['BICshort']) > 2.0 * bias_kgf, controller
        assert abs(result['tracking_error'][-1]['error_deg']['r_elbow_flex']) < 10.0, controller


def test_jaic_ls_shares_the_flexion_between_the_flexors(short_runs, tmp_path):
    """jaic_ls on the short elbow flexion: the paper's decision (the triceps inhibited, at T_bias), and at
    the flexed rest the two flexors pull above T_bias in the ratio of their moment arms (the law's share for
    equal modules: x_i proportional to G_i), with no more co-contraction than JAIC's."""
    jaic = short_runs[1]['controllers']['jaic']
    summary = run_experiment(ROOT / 'tests/experiments/short_elbow.yaml', tmp_path, controllers=['jaic_ls'])
    shared = summary['controllers']['jaic_ls']
    assert shared['complete']
    assert abs(shared['tracking_error'][-1]['error_deg']['elbow_pitch']) < 5.0
    assert shared['peak_cocontraction_kgf'] <= jaic['peak_cocontraction_kgf'] + 0.5
    assert shared['peak_tension_per_muscle_kgf']['triceps_brachii'] < 5.0
    bag = read_bag(tmp_path / 'jaic_ls.mcap')
    states, stiffness = bag['/muscle_states'], bag['/muscle_stiffness']
    estimate = bag['/estimated_joint_states']
    rest = np.flatnonzero(stiffness.t > stiffness.t.max() - 0.5)
    rows = np.searchsorted(states.t, stiffness.t[rest])
    assert np.array_equal(states.t[rows], stiffness.t[rest])  # the stiffness of a tick is from its lengths
    pull = {m: stiffness.column('stiffness', m)[rest] * (states.column('length', m)[rows]
                                                        - stiffness.column('target_length', m)[rest])
            for m in ('brachialis', 'biceps_brachii')}
    assert np.min(pull['brachialis']) > 0.5 * KGF   # the forearm's load at -90 deg: 1-2 kgf above T_bias
    description = load_description('elbow')
    theta = estimate.column('position', 'elbow_pitch')[np.searchsorted(estimate.t, stiffness.t[rest])]
    arms = np.array([GeometricModel(description).muscle_jacobian(np.array([a]))[:, 0] for a in theta])
    names = description.muscle_names
    expected = arms[:, names.index('biceps_brachii')] / arms[:, names.index('brachialis')]
    np.testing.assert_allclose(pull['biceps_brachii'] / pull['brachialis'], expected, rtol=0.05)
