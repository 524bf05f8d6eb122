"""Writing MCAP files the way rosbag2's mcap storage does: profile 'ros2', one schema per type (encoding
'ros2msg', the full definition text), one channel per topic (message encoding 'cdr'), chunked and
compressed. No rclpy: messages arrive as serialized CDR bytes."""

from pathlib import Path

from mcap.writer import CompressionType, Writer

from .msg_definition import full_definition, split_type_name

COMPRESSION = {'zstd': CompressionType.ZSTD, 'lz4': CompressionType.LZ4, 'none': CompressionType.NONE}


def qos_metadata_yaml(reliability: str, durability: str, depth: int) -> str:
    """rosbag2's 'offered_qos_profiles' channel metadata (a YAML list with one profile)."""
    return ('- history: keep_last\n'
            f'  depth: {int(depth)}\n'
            f'  reliability: {reliability}\n'
            f'  durability: {durability}\n'
            '  deadline:\n    sec: 0\n    nsec: 0\n'
            '  lifespan:\n    sec: 0\n    nsec: 0\n'
            '  liveliness: automatic\n'
            '  liveliness_lease_duration:\n    sec: 0\n    nsec: 0\n'
            '  avoid_ros_namespace_conventions: false\n')


class McapBagWriter:
    """An open MCAP bag. ``add_topic`` before writing to a topic; ``close`` (idempotent) writes the
    summary so the file is complete."""

    def __init__(self, path, compression: str = 'zstd', chunk_size: int = 1024 * 1024, read_msg=None):
        self.path = Path(path)
        self.path.parent.mkdir(parents=True, exist_ok=True)
        self._file = open(self.path, 'wb')
        self._writer = Writer(self._file, chunk_size=chunk_size, compression=COMPRESSION[compression])
        self._writer.start(profile='ros2', library='aic_tools mcap_recorder')
        self._read_msg = read_msg
        self._schemas = {}
        self._channels = {}
        self._sequence = {}
        self.message_counts = {}
        self.closed = False

    def add_topic(self, topic: str, type_name: str, qos_metadata: str = None) -> int:
        """Register ``topic`` of ``type_name`` ('pkg/msg/Name'); returns its channel id."""
        if topic in self._channels:
            return self._channels[topic]
        package, name = split_type_name(type_name)
        ros_name = f'{package}/msg/{name}'
        if ros_name not in self._schemas:
            text = full_definition(package, name, self._read_msg)
            self._schemas[ros_name] = self._writer.register_schema(
                name=ros_name, encoding='ros2msg', data=text.encode())
        metadata = {} if qos_metadata is None else {'offered_qos_profiles': qos_metadata}
        channel = self._writer.register_channel(topic=topic, message_encoding='cdr',
                                                schema_id=self._schemas[ros_name], metadata=metadata)
        self._channels[topic] = channel
        self._sequence[topic] = 0
        self.message_counts[topic] = 0
        return channel

    def write(self, topic: str, data: bytes, receive_time_ns: int) -> None:
        """One serialized (CDR) message; log_time and publish_time are the receive time (ns)."""
        if self.closed:
            return
        self._writer.add_message(channel_id=self._channels[topic], log_time=int(receive_time_ns),
                                 data=bytes(data), publish_time=int(receive_time_ns),
                                 sequence=self._sequence[topic])
        self._sequence[topic] += 1
        self.message_counts[topic] += 1

    def add_metadata(self, name: str, record: dict) -> None:
        """A metadata record (name, str -> str), written to the file's summary section as it is finished."""
        if not self.closed:
            self._writer.add_metadata(name=name, data={str(k): str(v) for k, v in record.items()})

    def close(self) -> None:
        if self.closed:
            return
        self.closed = True
        try:
            self._writer.finish()
        finally:
            self._file.close()
