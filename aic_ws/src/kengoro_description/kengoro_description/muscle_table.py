"""The muscle table of a description (number, region, name, joints crossed, origin and insertion) as
Markdown, for docs/body_model.md. The document's table is this output; a test keeps them equal.

    python -m kengoro_description.muscle_table --model body
"""

import argparse

from .description import RobotDescription, load_description

SIDES = ('right_', 'left_')
LIMB_JOINTS = {'scapula': 'arm', 'shoulder': 'arm', 'elbow': 'arm', 'hip': 'leg', 'knee': 'leg', 'ankle': 'leg',
               'lumbar': 'trunk', 'neck': 'neck'}


def region(muscle_name: str, joints) -> str:
    """'right arm', 'left leg', 'trunk', 'neck', ...: the side from the muscle's name, the part from its
    first joint."""
    side = next((s.rstrip('_') for s in SIDES if muscle_name.startswith(s)), '')
    joint = joints[0]
    for s in SIDES:
        joint = joint[len(s):] if joint.startswith(s) else joint
    part = LIMB_JOINTS.get(joint.split('_')[0], 'other')
    return part if part in ('trunk', 'neck') else f'{side} {part}'.strip()


def _point(point) -> str:
    return f'{point.body} ({", ".join(f"{v:.3f}" for v in point.pos)})'


def muscle_table(description: RobotDescription) -> str:
    lines = ['| # | region | muscle | joints crossed | origin: body (x, y, z m) | insertion: body (x, y, z m) |',
             '|---|---|---|---|---|---|']
    for number, m in enumerate(description.muscles, start=1):
        lines.append(f'| {number} | {region(m.name, m.joints)} | {m.name} | {", ".join(m.joints)} | '
                     f'{_point(m.route[0])} | {_point(m.route[-1])} |')
    return '\n'.join(lines)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('--model', default='body')
    print(muscle_table(load_description(parser.parse_args(argv).model)))


if __name__ == '__main__':
    main()
