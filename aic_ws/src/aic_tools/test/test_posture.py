"""send_posture argument parsing (no rclpy)."""

import math

import pytest

from aic_tools.posture import parse_posture_args


def test_degrees_to_radians_and_stamp():
    request = parse_posture_args(['elbow_pitch=-45', 'shoulder_roll=10.5', '--at', '3.25'])
    assert request.positions == pytest.approx({'elbow_pitch': math.radians(-45.0),
                                               'shoulder_roll': math.radians(10.5)})
    assert list(request.positions) == ['elbow_pitch', 'shoulder_roll']
    assert request.at == 3.25


def test_default_is_now():
    request = parse_posture_args(['elbow_pitch=0'])
    assert request.at == 0.0 and request.positions == {'elbow_pitch': 0.0}
    assert request.timeout == 10.0


@pytest.mark.parametrize('argv', [[], ['elbow_pitch'], ['elbow_pitch=abc'], ['=3'], ['elbow_pitch=nan'],
                                  ['elbow_pitch=1', 'elbow_pitch=2'], ['elbow_pitch=1', '--at', '-1'],
                                  ['elbow_pitch=1', '--timeout', '0']])
def test_bad_arguments_exit_with_usage_error(argv, capsys):
    with pytest.raises(SystemExit) as exit_info:
        parse_posture_args(argv)
    assert exit_info.value.code == 2
    assert 'send_posture' in capsys.readouterr().err
