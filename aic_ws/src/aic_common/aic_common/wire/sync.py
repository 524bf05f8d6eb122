"""Pairing of a node's inputs by stamp, and the once-per-tick rule. No rclpy: stamps are integers (ns).

In lockstep every message of tick k carries the stamp of the sim's state k. A node that needs a primary
input (the one that triggers its update) and a secondary input (say /muscle_states) must use the pair of
the same tick, whichever arrives first, or runs would depend on DDS delivery order. In real time it uses
the newest secondary input it has, as a controller on a real robot does.
"""

from collections import OrderedDict


class StampPairing:
    """Pairs a primary input with the secondary input of the same stamp (``exact=True``, lockstep), of the
    previous tick (``exact=True, previous_tick=True``, pipelined lockstep) or with the newest secondary input
    (``exact=False``, real time).

    ``push_primary`` and ``push_secondary`` return the pairs that became complete, as a list of
    ``(stamp_ns, primary, secondary)``, oldest first.

    Previous tick: the primary of tick k is paired with the secondary of tick k-1, the stamp of the primary
    that came before it; the first primary with the secondary of its own stamp. Deterministic like the
    same-stamp pairing (which secondary a tick uses never depends on delivery order), but the secondary's
    producers need not have finished tick k before tick k is answered: the muscle stiffness controller
    answers the sim's state k with the stiffness of state k-1, so the EKF and the antagonist inhibition of
    tick k run while the sim, the MSC and the current controller work on the loop of tick k.
    Why the first tick waits for its own: the sim re-sends tick 0 until it is answered, and every node
    re-publishes its answer to a re-sent tick, so an answer lost while the nodes were still discovering each
    other is sent again; only the answers of the tick being re-sent are. Had tick 0 gone ahead without the
    stiffness of tick 0, a stiffness lost to discovery would never come again and tick 1 would wait for
    ever. Once tick 0 is through, every link has delivered and reliable delivery does the rest. A primary
    repeated with its stamp asks for the same secondary again.
    """

    def __init__(self, exact: bool, history: int = 64, previous_tick: bool = False):
        if previous_tick and not exact:
            raise ValueError('previous_tick pairing is a lockstep (exact) pairing')
        self.exact = exact
        self.previous_tick = previous_tick
        self.history = history
        self._secondary = OrderedDict()
        self._pending = OrderedDict()
        """secondary stamp wanted -> (primary stamp, primary)."""
        self._wanted = OrderedDict()
        """previous_tick: primary stamp -> the secondary stamp it is paired with (its own for the first)."""
        self._newest_secondary = None

    def _bound(self, table: OrderedDict) -> None:
        while len(table) > self.history:
            table.popitem(last=False)

    def _wanted_stamp(self, stamp_ns: int) -> int:
        if not self.previous_tick:
            return stamp_ns
        if stamp_ns not in self._wanted:
            self._wanted[stamp_ns] = next(reversed(self._wanted)) if self._wanted else stamp_ns
            self._bound(self._wanted)
        return self._wanted[stamp_ns]

    def push_secondary(self, stamp_ns: int, message) -> list:
        self._secondary[stamp_ns] = message
        self._newest_secondary = message
        self._bound(self._secondary)
        waiting = self._pending.pop(stamp_ns, None) if self.exact else None
        return [] if waiting is None else [(waiting[0], waiting[1], message)]

    def push_primary(self, stamp_ns: int, message) -> list:
        if not self.exact:
            if self._newest_secondary is None:
                return []
            return [(stamp_ns, message, self._newest_secondary)]
        wanted = self._wanted_stamp(stamp_ns)
        secondary = self._secondary.get(wanted)
        if secondary is not None:
            return [(stamp_ns, message, secondary)]
        self._pending[wanted] = (stamp_ns, message)
        self._bound(self._pending)
        return []

    def newest_secondary(self):
        return self._newest_secondary


class TickGate:
    """Once-per-tick rule. ``check(stamp_ns)`` returns:

    - ``'new'`` for a stamp newer than any processed: process it;
    - ``'repeat'`` for the stamp processed last: re-publish the cached output, do not process again (the
      sim re-sends a tick while it waits at start-up; processing twice would change the result);
    - ``'old'`` for an older stamp: drop it (out of order).
    """

    def __init__(self):
        self.last_stamp_ns = None
        self.cached_output = None

    def check(self, stamp_ns: int) -> str:
        if self.last_stamp_ns is None or stamp_ns > self.last_stamp_ns:
            return 'new'
        if stamp_ns == self.last_stamp_ns:
            return 'repeat'
        return 'old'

    def admit(self, stamp_ns: int, republish) -> bool:
        """True when ``stamp_ns`` is new and must be processed. For the stamp processed last, the cached
        output goes to ``republish`` (a publisher's ``publish``) instead; an older stamp is dropped."""
        state = self.check(stamp_ns)
        if state == 'repeat' and self.cached_output is not None:
            republish(self.cached_output)
        return state == 'new'

    def done(self, stamp_ns: int, output) -> None:
        self.last_stamp_ns = stamp_ns
        self.cached_output = output
