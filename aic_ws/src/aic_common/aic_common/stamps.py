"""Stamps as integers: builtin_interfaces/Time to and from nanoseconds. No rclpy. The ground of aic_common's
parts: the checks (stamp order) and the pairing by stamp both count in nanoseconds."""


def stamp_to_ns(stamp) -> int:
    """builtin_interfaces/Time -> integer nanoseconds."""
    return int(stamp.sec) * 1_000_000_000 + int(stamp.nanosec)


def ns_to_stamp(ns: int, stamp) -> None:
    """Write integer nanoseconds into a builtin_interfaces/Time in place."""
    stamp.sec, stamp.nanosec = divmod(int(ns), 1_000_000_000)
