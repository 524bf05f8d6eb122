"""Reading an MCAP bag of the graph into numpy time series. No rclpy: messages are decoded with
mcap_ros2 from the schema stored in the file.

Time base: the header stamp (sim time, s) of each message; messages without a header (/clock) use their
content; a /target_posture with a zero stamp ("apply now") takes the newest sim time seen before it."""

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from mcap.reader import make_reader
from mcap_ros2.decoder import DecoderFactory

NAMED_ARRAY_FIELDS = {
    '/muscle_states': ('length', 'velocity', 'tension', 'temperature', 'current', 'status'),
    '/ground_truth/joint_states': ('position', 'velocity', 'effort'),
    '/estimated_joint_states': ('position', 'velocity', 'effort'),
    '/target_posture': ('position',),
    '/muscle_stiffness': ('stiffness', 'target_length', 's'),
    '/muscle_tension_targets': ('tension',),
    '/muscle_commands': ('current',),
}
"""Per topic, the arrays that run parallel to ``name``."""


@dataclass
class NamedSeries:
    """A topic of named arrays: ``t`` (n,) sim time (s), ``names``, and per field an (n, len(names))
    array; NaN where a message did not name a column (targets name only some joints)."""

    t: np.ndarray
    names: list
    fields: dict

    def column(self, field: str, name: str) -> np.ndarray:
        return self.fields[field][:, self.names.index(name)]

    def __len__(self):
        return len(self.t)


def common_ticks(series: list, start: float = -np.inf, end: float = np.inf) -> tuple:
    """(stamps ns, per series the row of each stamp): the stamps within [start, end] s that every one of
    ``series`` (NamedSeries) holds, in order."""
    stamps = [np.round(s.t * 1e9).astype(np.int64) for s in series]
    common = stamps[0][(stamps[0] >= start * 1e9 - 0.5) & (stamps[0] <= end * 1e9 + 0.5)]
    for t in stamps[1:]:
        common = np.intersect1d(common, t)
    return common, [np.searchsorted(t, common) for t in stamps]


def columns(series: NamedSeries, field: str, names) -> np.ndarray:
    """``field`` of ``series`` with its columns in the order of ``names``."""
    return series.fields[field][:, [series.names.index(n) for n in names]]


def _stamp_seconds(stamp) -> float:
    return stamp.sec + stamp.nanosec * 1e-9


def read_messages(path, topics=None) -> dict:
    """topic -> list of (log_time_ns, decoded message), in log-time order; only ``topics`` if given."""
    result = {}
    with open(path, 'rb') as f:
        reader = make_reader(f, decoder_factories=[DecoderFactory()])
        for _, channel, message, decoded in reader.iter_decoded_messages(topics=topics, log_time_order=True):
            result.setdefault(channel.topic, []).append((message.log_time, decoded))
    return result


def read_metadata(path) -> dict:
    """The file's metadata records: name -> {key: value}."""
    with open(path, 'rb') as f:
        return {record.name: dict(record.metadata) for record in make_reader(f).iter_metadata()}


def named_series(messages, fields, times) -> NamedSeries:
    """Build a NamedSeries from decoded messages with ``name`` and the given array fields; ``times`` (s)
    per message. Columns follow the order in which names first appear."""
    names = []
    for m in messages:
        names += [n for n in m.name if n not in names]
    index = {n: i for i, n in enumerate(names)}
    arrays = {f: np.full((len(messages), len(names)), np.nan) for f in fields}
    for row, m in enumerate(messages):
        columns = [index[n] for n in m.name]
        for f in fields:
            values = list(getattr(m, f))
            if len(values) == len(columns):
                arrays[f][row, columns] = values
    return NamedSeries(t=np.asarray(times, dtype=float), names=names, fields=arrays)


@dataclass
class Bag:
    """Every topic of one recording."""

    path: Path
    series: dict
    """topic -> NamedSeries."""
    clock: np.ndarray
    """Sim times (s) of /clock, in order received."""
    metadata: dict = field(default_factory=dict)
    """The file's metadata records: name -> {key: value} (strings), e.g. the recorder's ``aic_recorder``."""

    def has(self, topic: str) -> bool:
        return topic in self.series and len(self.series[topic]) > 0

    def __getitem__(self, topic: str) -> NamedSeries:
        return self.series[topic]

    def until(self, t_end: float) -> 'Bag':
        """The recording up to sim time ``t_end`` (s), that included. A run's bag goes on for as long as
        the graph takes to stop after the experiment's end, which depends on wall time; the analysis cuts
        it at the end, so that two identical lockstep runs give identical summaries."""
        series = {topic: _select(s, s.t <= t_end) for topic, s in self.series.items()}
        return Bag(path=self.path, series=series, clock=self.clock[self.clock <= t_end], metadata=self.metadata)

    @property
    def end_time(self) -> float:
        """The newest sim time (s) of the recording."""
        ends = [s.t.max() for s in self.series.values() if len(s)]
        if len(self.clock):
            ends.append(self.clock.max())
        return max(ends) if ends else 0.0


def read_bag(path, topics=None) -> Bag:
    """The recording at ``path``; only ``topics`` if given (the video reads two topics of bags that may
    hold half a gigabyte)."""
    raw = read_messages(path, topics)
    clock = np.array([_stamp_seconds(m.clock) for _, m in raw.get('/clock', [])])
    clock_log = np.array([t for t, _ in raw.get('/clock', [])], dtype=np.int64)
    series = {}
    for topic, entries in raw.items():
        if topic not in NAMED_ARRAY_FIELDS:
            continue
        messages = [m for _, m in entries]
        times = []
        for log_time, m in entries:
            t = _stamp_seconds(m.header.stamp)
            if t == 0.0 and topic == '/target_posture':
                # "Apply now": the sim time the newest /clock received before it showed.
                k = np.searchsorted(clock_log, log_time, side='right') - 1
                t = float(clock[k]) if k >= 0 else 0.0
            times.append(t)
        order = np.argsort(np.asarray(times), kind='stable')
        s = named_series([messages[i] for i in order], NAMED_ARRAY_FIELDS[topic], np.asarray(times)[order])
        series[topic] = _drop_repeats(s) if topic != '/target_posture' else s
    return Bag(path=Path(path), series=series, clock=clock, metadata=read_metadata(path))


def _drop_repeats(s: NamedSeries) -> NamedSeries:
    """Keep the last message of each stamp: the sim re-sends a tick while it waits at start-up, and a
    node re-publishes its cached output for a repeated stamp."""
    if len(s) == 0:
        return s
    return _select(s, np.append(s.t[1:] != s.t[:-1], True))


def _select(s: NamedSeries, keep: np.ndarray) -> NamedSeries:
    """The messages of ``s`` where ``keep`` (a boolean per message) is true."""
    return NamedSeries(t=s.t[keep], names=s.names, fields={f: a[keep] for f, a in s.fields.items()})
