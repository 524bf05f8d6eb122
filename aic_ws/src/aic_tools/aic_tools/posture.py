"""Command-line parsing of send_posture: ``joint=deg ... [--at SIM_SECONDS] [--timeout S]``. No rclpy."""

import argparse
import math
from dataclasses import dataclass


@dataclass(frozen=True)
class PostureRequest:
    positions: dict
    """Joint name -> angle (rad)."""
    at: float
    """Sim time (s) from which the target applies; 0 = now."""
    timeout: float
    """Wall time (s) to wait for a subscriber."""
    linger: float
    """Wall time (s) to stay after matching so the latched message is delivered."""


def _assignment(text: str):
    name, sep, value = text.partition('=')
    name = name.strip()
    if not sep or not name:
        raise argparse.ArgumentTypeError(f'{text!r} is not joint=degrees')
    try:
        degrees = float(value)
    except ValueError:
        raise argparse.ArgumentTypeError(f'{text!r}: {value!r} is not a number') from None
    if not math.isfinite(degrees):
        raise argparse.ArgumentTypeError(f'{text!r}: angle must be finite')
    return name, degrees


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog='send_posture', description='Publish one target posture on /target_posture (degrees).')
    parser.add_argument('joints', nargs='+', type=_assignment, metavar='joint=deg',
                        help='target angle per joint in degrees, e.g. elbow_pitch=-45')
    parser.add_argument('--at', type=float, default=0.0, metavar='SIM_SECONDS',
                        help='sim time from which the target applies (default 0: now)')
    parser.add_argument('--timeout', type=float, default=10.0, help='seconds to wait for a subscriber')
    parser.add_argument('--linger', type=float, default=1.0,
                        help='seconds to stay after a subscriber matched')
    return parser


def parse_posture_args(argv) -> PostureRequest:
    """Parse the arguments (without the program name). Raises SystemExit with a message on bad input."""
    parser = build_parser()
    args = parser.parse_args(argv)
    names = [n for n, _ in args.joints]
    if len(set(names)) != len(names):
        parser.error(f'a joint is given twice: {names}')
    if not (math.isfinite(args.at) and args.at >= 0.0):
        parser.error('--at must be a finite sim time >= 0 s')
    if not args.timeout > 0.0 or not args.linger >= 0.0:
        parser.error('--timeout must be > 0 s and --linger >= 0 s')
    return PostureRequest(positions={n: math.radians(d) for n, d in args.joints}, at=args.at,
                          timeout=args.timeout, linger=args.linger)
