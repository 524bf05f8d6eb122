"""render_experiment: the video and stills of an experiment from the bags of its run (aic_render.video).

    render_experiment --results results/elbow [--experiment results/elbow/experiment.yaml]
                      [--controllers jaic msc] [--fps 30] [--speed 1] [--views front side] [--panel-size 320]

run_experiment calls it after the analysis. Offscreen: MuJoCo draws through EGL (MUJOCO_GL=egl unless set;
Mesa's software renderer where there is no GPU), so no display is needed. Prints one line: where the video
is and what it cost, or why no video was written (exit status 1)."""

import argparse
import os
import sys

# Before the first import of mujoco, which picks its GL back-end from it.
os.environ.setdefault('MUJOCO_GL', 'egl')


def build_parser():
    parser = argparse.ArgumentParser(prog='render_experiment', description=__doc__.split('\n\n')[0])
    parser.add_argument('--results', required=True, help='results directory of the run (its <controller>.mcap)')
    parser.add_argument('--experiment', help='experiment file (default: <results>/experiment.yaml, as run)')
    parser.add_argument('--controllers', nargs='+', help='controllers to draw (default: the experiment\'s)')
    parser.add_argument('--fps', type=float, help='frames a second of video (default: the file\'s or 30)')
    parser.add_argument('--speed', type=float, help='sim seconds a second of video (default: the file\'s or 1)')
    parser.add_argument('--views', nargs='+', help='front and/or side (default: the file\'s, or the one '
                                                   'facing the plane of the motion)')
    parser.add_argument('--panel-size', type=int, help='px of a square panel (default: 1920 px over the '
                                                       'controllers, at most 480)')
    return parser


def main(argv=None) -> int:
    options = build_parser().parse_args(argv)
    from aic_analysis.experiment import load_experiment

    from .video import render_experiment, report_line
    from .video_settings import NoVideo
    experiment_file = options.experiment or os.path.join(options.results, 'experiment.yaml')
    try:
        experiment = load_experiment(experiment_file)
        report = render_experiment(experiment, options.results, options.controllers, options.fps, options.speed,
                                   options.views, options.panel_size, progress=lambda line: print(line, flush=True))
    except NoVideo as error:
        print(f'no video: {error}', file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        print('no video: interrupted', file=sys.stderr)
        return 130
    except Exception as error:   # whatever went wrong, the run it follows has its results: say it in a line
        print(f'no video: {type(error).__name__}: {error}'.replace('\n', ' '), file=sys.stderr)
        return 1
    print(report_line(report), flush=True)
    return 0


if __name__ == '__main__':
    sys.exit(main())
