"""Messages serialized to CDR without rclpy, from the definitions the writer stores as schemas: for writing
bags in tests (aic_bags, the analysis' synthetic bags, the rendering's)."""

from mcap_ros2._dynamic import serialize_dynamic

from aic_bags.msg_definition import full_definition, split_type_name


class Encoders:
    def __init__(self):
        self._encoders = {}

    def encode(self, type_name, message: dict) -> bytes:
        package, name = split_type_name(type_name)
        ros_name = f'{package}/msg/{name}'
        if ros_name not in self._encoders:
            self._encoders[ros_name] = serialize_dynamic(ros_name, full_definition(package, name))[ros_name]
        return self._encoders[ros_name](message)
