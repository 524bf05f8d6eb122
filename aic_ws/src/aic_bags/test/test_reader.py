"""A bag written as the recorder writes it reads back as the analysis and the rendering see it: schemas
and channels as rosbag2 stores them, series by stamp (a re-sent tick kept once, the last), columns by name,
a zero-stamped target at the sim time of its arrival, the metadata records; and a bag cut at the end."""

from pathlib import Path

import numpy as np
from cdr_encoders import Encoders
from mcap.reader import make_reader

from aic_bags.reader import Bag, NamedSeries, read_bag
from aic_bags.writer import McapBagWriter, qos_metadata_yaml

STATES, TARGET, CLOCK = '/muscle_states', '/target_posture', '/clock'
TYPES = {STATES: 'aic_interfaces/msg/MuscleState', TARGET: 'sensor_msgs/msg/JointState',
         CLOCK: 'rosgraph_msgs/msg/Clock'}


def _stamp(ns):
    return {'sec': ns // 1_000_000_000, 'nanosec': ns % 1_000_000_000}


def _state(ns, names, tension):
    return {'header': {'stamp': _stamp(ns), 'frame_id': ''}, 'name': names, 'length': [0.1] * len(names),
            'velocity': [0.0] * len(names), 'tension': tension, 'temperature': [25.0] * len(names),
            'current': [0.0] * len(names), 'status': [0] * len(names)}


def write_bag(path: Path) -> McapBagWriter:
    encoders = Encoders()
    bag = McapBagWriter(path)
    for topic, type_name in TYPES.items():
        bag.add_topic(topic, type_name, qos_metadata_yaml('reliable', 'volatile', 10) if topic == STATES else None)

    def write(topic, message, log_ns):
        bag.write(topic, encoders.encode(TYPES[topic], message), log_ns)

    write(CLOCK, {'clock': _stamp(0)}, 100)
    write(STATES, _state(0, ['a', 'b'], [1.0, 10.0]), 110)
    write(STATES, _state(0, ['a', 'b'], [2.0, 20.0]), 120)          # tick 0 re-sent: the last one counts
    write(CLOCK, {'clock': _stamp(2_000_000)}, 200)
    write(STATES, _state(2_000_000, ['b', 'a'], [30.0, 3.0]), 210)  # the names in another order
    write(TARGET, {'header': {'stamp': _stamp(0), 'frame_id': ''}, 'name': ['elbow_pitch'],
                   'position': [-0.5], 'velocity': [], 'effort': []}, 250)   # zero stamp: apply now
    bag.add_metadata('aic_recorder', {'lockstep': True, 'ticks /muscle_states': 2})
    bag.close()
    bag.close()                                                      # idempotent
    bag.write(CLOCK, b'', 300)                                       # after the close: nothing
    return bag


def test_a_written_bag_reads_back_by_stamp_and_name(tmp_path):
    path = tmp_path / 'run.mcap'
    writer = write_bag(path)
    assert writer.message_counts == {STATES: 3, TARGET: 1, CLOCK: 2}

    with open(path, 'rb') as f:
        reader = make_reader(f)
        assert reader.get_header().profile == 'ros2'
        summary = reader.get_summary()
    schemas = {s.name: s for s in summary.schemas.values()}
    assert set(schemas) == set(TYPES.values())
    assert schemas[TYPES[STATES]].encoding == 'ros2msg'
    assert 'MSG: std_msgs/Header' in schemas[TYPES[STATES]].data.decode()
    channels = {c.topic: c for c in summary.channels.values()}
    assert {t: c.message_encoding for t, c in channels.items()} == {t: 'cdr' for t in TYPES}
    assert 'depth: 10' in channels[STATES].metadata['offered_qos_profiles']
    assert channels[CLOCK].metadata == {}

    bag = read_bag(path)
    states = bag[STATES]
    assert states.t.tolist() == [0.0, 0.002]
    assert states.names == ['a', 'b']
    assert states.fields['tension'].tolist() == [[2.0, 20.0], [3.0, 30.0]]
    assert states.column('tension', 'b').tolist() == [20.0, 30.0]
    assert bag[TARGET].t.tolist() == [0.002]                        # the newest /clock before it
    assert bag[TARGET].column('position', 'elbow_pitch').tolist() == [-0.5]
    assert bag.clock.tolist() == [0.0, 0.002]
    assert bag.metadata == {'aic_recorder': {'lockstep': 'True', 'ticks /muscle_states': '2'}}
    assert bag.end_time == 0.002

    only_clock = read_bag(path, topics=[CLOCK])
    assert not only_clock.has(STATES) and only_clock.clock.tolist() == [0.0, 0.002]


def series(times, names=('a', 'b')):
    times = np.asarray(times, dtype=float)
    return NamedSeries(t=times, names=list(names), fields={'x': np.arange(2.0 * len(times)).reshape(-1, 2)})


def test_a_bag_cut_at_the_end_keeps_that_tick_and_nothing_after():
    bag = Bag(path=Path('run.mcap'), series={'/muscle_states': series([0.0, 0.002, 0.004, 0.006])},
              clock=np.array([0.0, 0.002, 0.004, 0.006]))
    cut = bag.until(0.004)
    assert cut['/muscle_states'].t.tolist() == [0.0, 0.002, 0.004]
    assert cut['/muscle_states'].fields['x'].tolist() == [[0.0, 1.0], [2.0, 3.0], [4.0, 5.0]]
    assert cut.end_time == 0.004 and bag.end_time == 0.006
