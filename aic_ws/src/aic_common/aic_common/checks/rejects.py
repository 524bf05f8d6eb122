"""Refused inputs: counted per topic and logged, throttled, with the reason."""


class RejectCounter:
    """Counts refused inputs per topic (``counts``), keeps the latest reason (``last_reason``) and logs an
    error at most once per ``period`` seconds per topic, with the count so far (so the log shows how many
    were dropped in between).

    rclpy throttles per logger and call site, and every topic is logged from the one line here: each topic
    gets its own child logger (``<node>.rejected.<topic>``), created once, so that a flood of bad messages on
    one topic does not hide the first bad message on another."""

    def __init__(self, node, period: float = 2.0):
        self._node = node
        self._period = period
        self._loggers = {}
        self.counts = {}
        self.last_reason = {}

    def reject(self, topic: str, reason: str) -> None:
        self.counts[topic] = self.counts.get(topic, 0) + 1
        self.last_reason[topic] = reason
        logger = self._loggers.get(topic)
        if logger is None:
            child = 'rejected.' + ('.'.join(part for part in topic.split('/') if part) or 'input')
            logger = self._loggers[topic] = self._node.get_logger().get_child(child)
        logger.error(f'rejected {topic}: {reason} ({self.counts[topic]} rejected so far)',
                     throttle_duration_sec=self._period)

    def admit(self, topic: str, error, order=None, stamp=None) -> bool:
        """Whether an input may be used: ``error`` (the result of its content check) is None and, with
        ``order`` (an ``aic_common.checks.validation.StampOrder`` of the topic), ``stamp`` is in order; the stamp is
        then recorded as accepted. Otherwise the input is rejected (counted, logged) and False returned."""
        if error is None and order is not None:
            error = order.check(stamp)
        if error is not None:
            self.reject(topic, error)
            return False
        if order is not None:
            order.accept(stamp)
        return True

    def total(self) -> int:
        """Inputs refused on every topic together."""
        return sum(self.counts.values())
