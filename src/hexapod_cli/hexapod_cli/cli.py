"""hexapod: the orchestrator. Runs experiments, records them, replays and reports bags.

    hexapod run CONFIG.yaml [--bag DIR] [--duration S] [--scene SPEC] [--mode MODE]
                [--rate HZ] [--composed] [--namespace NS] [--foxglove [PORT]] [--wait-client]
                [--hang-timeout S]                      one experiment -> one bag
    hexapod drive [CONFIG] [--duration S] [--twist]    a recorded real-time run a user drives
    hexapod teleop [--domain N] [--namespace NS]        drive it from the keyboard
    hexapod sweep [--duration S] [--jobs N] [--processes] [--out DIR]
                                                        Table 1's five cases + the report
    hexapod campaign SPEC [--jobs N] [--out DIR] [--processes] [--fast] [--ray [ADDRESS]]
                [--report-only] [--yes]                 terrains x seeds x cases x rates
    hexapod compare DIR BASE VARIANT [--remeasure]      two cases of a campaign, paired
    hexapod tune SPEC [--jobs N] [--out DIR] [--trials N] [--storage URL] [--processes]
                [--fast] [--ray [ADDRESS]] [--yes]      an Optuna study, validated held out
    hexapod replay BAG [--rate R] [--topics T ...] [--loop] [--wait-subscribers N]
                [--wait-ready NODE ...]                 publish a bag, /clock included
    hexapod redrive BAG                                 recorded sensors -> fresh controllers,
                                                        commands compared with the recorded
    hexapod report BAG [BAG ...] [--out DIR]            figures + report.md
    hexapod render BAG [BAG ...] -o run.mp4|.gif|.png [--size WxH] [--fps F] [--speed S]
                [--start T] [--end T]                   a video of the run(s), side by side
    hexapod view BAG [--host H] [--port P] [--rate R] [--loop] [--now]
                                                        serve a bag to Foxglove (WebSocket)
    hexapod info BAG                                    topics, types, counts, duration, config
    hexapod recover BAG                                 complete a bag whose recorder was killed
    hexapod params CONFIG [-o FILE]                     a --params-file for every node
    hexapod conformance [--driver DRIVER | -- ARGV]     a driver vs the robot interface
    hexapod topic list|info|echo|hz [TOPIC] [--domain N]
                                                        a live run's topics (as ros2 topic)
    hexapod param list|get|set NODE [NAME [VALUE]] [--domain N]
                                                        a live node's parameters (ros2 param)
    hexapod service list|call [SERVICE [TYPE [YAML]]] [--domain N]
                                                        call a live service (ros2 service)
    hexapod node list [--domain N]                      a live run's nodes (ros2 node list)
    hexapod robot scan|calibrate|check [--servo-config X] [--port P]
                                                        bring-up of a robot on a stand

Experiment configs: their keys are in hexapod_experiment/experiment.py; the shipped ones in
share/hexapod_experiment/config/experiments (case1..case5, flat_demo, dynamixel_emulated).
Runs use their own ROS_DOMAIN_ID (a free one, or the one you set) and localhost discovery;
`run` and `replay` print theirs as they start (topic/param/service/node: --domain N or
--run BAG). Each subcommand's --help tells every option.
"""
from __future__ import annotations

import argparse
import math
import os
import shutil
from pathlib import Path
import sys
import tempfile
import time
from typing import Any, List, Optional, Tuple

import yaml

from hexapod_bringup.session import DomainInUse
from hexapod_experiment.experiment import ConfigError, DRIVERS, DURATION, Experiment
from hexapod_experiment.experiment import experiments_dir
from hexapod_experiment.experiment import load_experiment, parse_experiment
from hexapod_experiment.experiment import resolve_experiment, shipped_names
from hexapod_experiment.experiment import TABLE1
from hexapod_recording.bag import check_bag
from hexapod_cli.robot_tools import add_parsers as _add_robot_tools
from hexapod_cli.ros_tools import add_parsers as _add_ros_tools
from hexapod_viewing.foxglove_view import DEFAULT_PORT


def _duration(text: str) -> float:
    """--duration: a number within the config's bounds for `duration`."""
    try:
        return DURATION.check(float(text))
    except ValueError as e:
        raise argparse.ArgumentTypeError(str(e)) from None


def _positive_float(text: str) -> float:
    try:
        v = float(text)
    except ValueError:
        v = float('nan')
    if not (math.isfinite(v) and v > 0):
        raise argparse.ArgumentTypeError(f'must be a finite number > 0, got {text!r}')
    return v


def _bags_root(args) -> Path:
    root = os.environ.get('HEXAPOD_ROOT')
    return Path(args.bags_dir) if args.bags_dir else Path(root or '.') / 'bags'


OPTION_OF = {'control_rate': 'rate'}     # a config key -> the option that overrides it


def overridden(exp: Experiment, **options: Any) -> Experiment:
    """The experiment with the command line's overrides (option name -> value; None: not
    given), checked as its config is (parse_experiment: e.g. a failure or a push after a
    shorter run is refused, naming the option)."""
    given = {k: v for k, v in options.items() if v is not None}
    if not given:
        return exp
    d = {**exp.to_dict(), **given}
    if not d.get('namespace'):
        d.pop('namespace', None)        # the root
    try:
        return parse_experiment(d, exp.source)
    except ConfigError as e:
        opts = ', '.join(f'--{OPTION_OF.get(k, k)} {v:g}' if isinstance(v, float) else
                         f'--{OPTION_OF.get(k, k)} {v}' for k, v in given.items())
        raise ConfigError(f'{opts}: {e}') from None


def _run_and_report(exp: Experiment, args, kwargs: dict) -> int:
    """`exp` run into --bag or a new bag (run_experiment's kwargs), its summary printed."""
    from hexapod_bringup.orchestrator import run_experiment, run_to_new_bag
    res = run_experiment(exp, Path(args.bag), **kwargs) if args.bag else \
        run_to_new_bag(exp, _bags_root(args), **kwargs)
    print(res.message)
    print(f'bag: {res.bag}' + ('' if res.ok else f'  (logs: {res.logs})'))
    if not res.ok:
        print(f'failed: {res.culprit}', file=sys.stderr)
    return 0 if res.ok else 1


def cmd_run(args) -> int:
    exp = overridden(load_experiment(resolve_experiment(args.config)),
                     duration=args.duration, namespace=args.namespace, scene=args.scene,
                     mode=args.mode, control_rate=args.rate)
    if args.wait_client and args.foxglove is None:
        raise ValueError('--wait-client: give --foxglove too (it waits for a Foxglove client)')
    kwargs = dict(composed=args.composed, progress=not args.quiet, foxglove=args.foxglove,
                  wait_client=args.wait_client, hang_timeout=args.hang_timeout)
    return _run_and_report(exp, args, kwargs)


def cmd_drive(args) -> int:
    """A driven run (docs/driving.md): the config's, in real time, taking a user's commands;
    Ctrl-C ends it as its duration would."""
    exp = load_experiment(resolve_experiment(args.config))
    exp = overridden(exp, duration=args.duration, namespace=args.namespace, mode='realtime',
                     driven='Twist' if args.twist else (exp.driven or True))
    kwargs = dict(composed=args.composed, progress=not args.quiet, foxglove=args.foxglove)
    return _run_and_report(exp, args, kwargs)


def cmd_teleop(args) -> int:
    """The keyboard teleop (hexapod_teleop.keyboard) on a run's domain."""
    from hexapod_interface.ros_interface import local_discovery
    from hexapod_teleop.keyboard import main as teleop
    if args.domain is not None:
        os.environ['ROS_DOMAIN_ID'] = str(args.domain)
    local_discovery(os.environ)         # as runs have it
    argv = ['--ros-args', '-p', f'stamped:={"false" if args.twist else "true"}']
    if args.namespace:
        argv += ['-r', f'__ns:={args.namespace}']
    return teleop(argv)


def _new_file(path: str, option: str) -> Path:
    """A file this command is to create: its directory exists and nothing is there (a file
    the user has is never overwritten)."""
    p = Path(path)
    if p.is_dir():
        raise FileExistsError(f'{option} {p}: a directory; give a file name')
    if p.exists():
        raise FileExistsError(f'{option} {p}: exists; not overwritten (give a new name)')
    if not p.parent.is_dir():
        raise FileNotFoundError(f'{option} {p}: no directory {p.parent}')
    return p


def cmd_campaign(args) -> int:
    from hexapod_studies.campaign import CampaignOptions, run_campaign
    return run_campaign(args.spec, CampaignOptions(
        _bags_root(args), Path(args.out) if args.out else None, jobs=args.jobs,
        composed=not args.processes, fast=args.fast, yes=args.yes, ray=args.ray,
        report_only=args.report_only))


def cmd_sweep(args) -> int:
    from hexapod_studies.report import write_report
    from hexapod_bringup.orchestrator import new_directory
    from hexapod_bringup.pool import run_many
    exps = [overridden(load_experiment(resolve_experiment(case)), duration=args.duration)
            for case in TABLE1]
    if args.out and Path(args.out).exists() and not Path(args.out).is_dir():
        raise FileExistsError(f'--out {args.out}: a file; the report goes into a directory')
    root = new_directory(_bags_root(args), f'sweep_{time.strftime("%Y%m%d-%H%M%S")}')
    runs = [(exp, root / case) for exp, case in zip(exps, TABLE1)]
    t0 = time.monotonic()
    results = run_many(runs, args.jobs, composed=not args.processes, progress=not args.quiet)
    wall = time.monotonic() - t0
    failed = [(case, r) for case, r in zip(TABLE1, results) if not r.ok]
    for case, r in failed:
        print(f'sweep: {case} failed ({r.culprit}); bag kept at {r.bag}', file=sys.stderr)
    if failed:
        return 1
    bags = [r.bag for r in results]
    out = Path(args.out) if args.out else root / 'report'
    report = write_report(bags, out)
    print(f'sweep: {len(bags)} runs in {wall:.1f} s wall ({args.jobs} at a time); '
          f'bags in {root.resolve()}')
    print(f'report: {report.resolve()}')
    return 0


def cmd_replay(args) -> int:
    from hexapod_bringup.replay import main_replay, ReplayOptions
    check_bag(args.bag)
    return main_replay(args.bag, ReplayOptions(
        rate=args.rate, topics=args.topics, loop=args.loop,
        wait_subscribers=args.wait_subscribers, wait_ready=args.wait_ready or ()))


def cmd_view(args) -> int:
    from hexapod_viewing.foxglove_view import view_bag
    check_bag(args.bag)

    def ready(view) -> None:
        print(f'view: serving {args.bag} on ws://{args.host}:{view.port} (Ctrl-C to stop)'
              + ('' if args.now else '; it plays once a Foxglove client subscribes'),
              flush=True)
    try:
        n = view_bag(Path(args.bag), args.host, args.port, args.rate, args.loop, ready,
                     wait=None if args.now else 24 * 3600.0)
    except KeyboardInterrupt:
        return 0
    print(f'view: {n} messages sent')
    return 0


def _namespace(text: str) -> str:
    from hexapod_interface.topics import check_namespace
    try:
        return check_namespace(text)
    except ValueError as e:
        raise argparse.ArgumentTypeError(str(e)) from None


def _port(text: str) -> int:
    try:
        port = int(text)
    except ValueError:
        port = -1
    if not 0 <= port <= 65535:
        raise argparse.ArgumentTypeError(f'a port is 0 to 65535, got {text!r}')
    return port


def cmd_redrive(args) -> int:
    from hexapod_bringup.replay import redrive
    check_bag(args.bag)
    with tempfile.TemporaryDirectory() as logs:
        res = redrive(Path(args.bag), Path(logs))
    print(f'redrive: {res.ticks} ticks, {res.compared} recorded commands compared, '
          f'{res.identical} identical, {res.timeouts} timeouts')
    for d in res.differences:
        print(f'  differs at {d}')
    return 0 if res.ok else 1


def cmd_tune(args) -> int:
    from hexapod_studies.campaign import make_runner
    from hexapod_studies.campaign_spec import minutes, tune_seconds
    from hexapod_studies.tune import load_tune, resolve_tune, Tuner
    spec = load_tune(resolve_tune(args.spec))
    trials = args.trials or spec.trials
    families, rates = spec.validated_on
    training = len(spec.training_seeds) * len(spec.trained_on)
    runs = trials * training + 2 * len(spec.held_out_seeds) * len(families) * len(rates)
    whole = tune_seconds(trials, training, len(spec.held_out_seeds), spec.duration,
                         spec.rate, args.jobs, args.fast, [(len(families), r) for r in rates],
                         args.fast_validation)
    if whole > 3600 and not args.yes:
        print(f'tune {spec.name}: {runs} runs, about {minutes(whole)} {args.jobs} at a time: '
              'over an hour; run again with --yes to start it', file=sys.stderr)
        return 2
    out = Path(args.out) if args.out else _bags_root(args) / f'tune_{spec.name}'
    tuner = Tuner(spec, out, jobs=args.jobs, composed=not args.processes,
                  storage=args.storage, fast=args.fast, fast_validation=args.fast_validation)
    try:
        tuner.open()                # the directory's lock first: nothing is written before
        tuner.runner = make_runner(args.ray, args.jobs)
        print(f'tune {spec.name}: {tuner.completed()} of {trials} trials done; about '
              f'{minutes(whole)} in all; study in {tuner.storage}', flush=True)
        tuner.optimize(trials)
        best = tuner.best_experiment()
        print(f'tune {spec.name}: best trial {tuner.study.best_trial.number} '
              f'({tuner.study.best_value:.4g}) -> {best}; validating on the held-out seeds '
              f'{spec.held_out_seeds}', flush=True)
        rows = tuner.validate(best)
        print(f'tune {spec.name}: report {tuner.report(rows)}')
    finally:
        tuner.close()
    return 0


def cmd_compare(args) -> int:
    from hexapod_studies.campaign_report import compare_cases
    from hexapod_studies.results import bag_path, read_table, TABLE
    table = Path(args.directory) / TABLE
    if args.base == args.variant:
        print(f'compare: {args.base!r} against itself: give two cases', file=sys.stderr)
        return 2
    if not table.is_file():
        print(f'compare: {table}: no such file (a campaign directory has one)',
              file=sys.stderr)
        return 2
    rows = read_table(table)
    if args.remeasure:              # the measures of today's code, from the runs' bags
        from hexapod_studies.report import load_run
        for row in rows:
            if row.get('ok') and row.get('bag'):
                bag = bag_path(table.parent, row['bag'])
                check_bag(bag)
                row.update(load_run(bag).metrics.as_dict())
    cases = {r.get('case') for r in rows}
    for case in (args.base, args.variant):
        if case not in cases:
            print(f'compare: no runs of {case!r} in {table} (cases: '
                  f'{", ".join(sorted(c for c in cases if c))})', file=sys.stderr)
            return 2
    print('\n'.join(compare_cases(rows, args.base, args.variant)))
    return 0


def cmd_report(args) -> int:
    from hexapod_studies.report import write_report
    for bag in args.bags:
        check_bag(bag)
    out = report_directory(args.bags, args.out)
    existed = out.exists()
    try:
        print(f'report: {write_report([Path(b) for b in args.bags], out).resolve()}')
    except BaseException:
        if not existed or not any(out.iterdir()):   # what this command created, only that
            shutil.rmtree(out, ignore_errors=True)
        raise
    return 0


def report_directory(bags: List[str], out: Optional[str]) -> Path:
    """Where a report goes: --out (a new or empty directory: a report there is never
    replaced), else a new directory beside the first bag, report_<bag>[+N]_<date>[_k]
    (orchestrator.new_directory: each report its own)."""
    if out:
        p = Path(out)
        if p.exists() and (not p.is_dir() or any(p.iterdir())):
            raise FileExistsError(f'--out {p.resolve()}: exists and is not an empty '
                                  'directory; not overwritten (give a new one)')
        return p
    from hexapod_bringup.orchestrator import new_directory
    first = Path(bags[0]).resolve()
    stem = f'report_{first.name}' + (f'+{len(bags) - 1}' if len(bags) > 1 else '')
    return new_directory(first.parent, stem + time.strftime('_%Y%m%d-%H%M%S'))


def cmd_render(args) -> int:
    from hexapod_viewing.render import render_in_child, RenderUnavailable
    for bag in args.bags:
        check_bag(bag)
    if not Path(args.out).parent.is_dir():
        raise FileNotFoundError(f'-o {args.out}: no directory {Path(args.out).parent}')
    try:
        return render_in_child(dict(
            bags=list(args.bags), out=args.out, width=args.size[0], height=args.size[1],
            fps=args.fps, speed=args.speed, start=args.start, end=args.end),
            progress=not args.quiet)
    except RenderUnavailable as e:
        print(f'hexapod: error: {e}', file=sys.stderr)
        return 3


def _size(text: str) -> Tuple[int, int]:
    w, _, h = text.lower().partition('x')
    try:
        return int(w), int(h)
    except ValueError:
        raise argparse.ArgumentTypeError(f'expected WIDTHxHEIGHT, e.g. 640x480, got {text!r}')


def cmd_params(args) -> int:
    from hexapod_bringup.graph import params_file
    exp = load_experiment(resolve_experiment(args.config))
    text = (f'# ROS 2 parameters of every node of {exp.name}\'s graph, from '
            f'{exp.source} (hexapod params); pass it to each node with --params-file\n'
            + yaml.safe_dump(params_file(exp), sort_keys=False))
    if args.out:
        out = _new_file(args.out, '-o')
        out.write_text(text)
        print(f'params: {out}')
    else:
        print(text, end='')
    return 0


def cmd_info(args) -> int:
    from hexapod_recording.bag import bag_info
    check_bag(args.bag)
    info = bag_info(Path(args.bag))
    print(f'bag:      {info["path"]}')
    custom = info['custom_data'] or {}
    base = custom.get('time_base') or ('sim' if info['start'] < 1e8 else 'wall')
    print(f'duration: {info["duration"]:.3f} s (from {info["start"]:.3f} s, '
          + ('sim time' if base == 'sim' else 'wall clock') + ')')
    if custom.get('recorded_at'):
        print(f'recorded: {custom["recorded_at"]} (wall clock, UTC)')
    print(f'messages: {info["message_count"]}')
    width = max(len(t) for t in info['topics']) if info['topics'] else 0
    for topic, t in sorted(info['topics'].items()):
        print(f'  {topic:<{width}}  {t["count"]:7d}  {t["type"]}')
    if custom.get('revision'):
        print(f'code:     {custom["revision"]}')
    if custom.get('config'):
        print('config:')
        for line in custom['config'].splitlines():
            print(f'  {line}')
    return 0


def cmd_recover(args) -> int:
    from hexapod_recording.bag import recover
    bag = Path(args.bag)
    if not bag.is_dir():
        raise FileNotFoundError(f'{bag}: not a bag directory')
    print(recover(bag).summary())
    return 0


def cmd_conformance(args) -> int:
    from hexapod_conformance.conformance import driver_commands, report, run_suite
    with tempfile.TemporaryDirectory() as tmp:
        if args.argv:
            setup, driver = [], args.argv
        else:
            setup, driver = driver_commands(args.driver, tmp, args.scene)
        checks = run_suite(driver, setup, rate=args.rate, tolerance=args.tolerance,
                           command_timeout=args.command_timeout, log_dir=f'{tmp}/logs')
    return report(checks)


def _int_at_least(least: int):
    """An argparse type: an integer >= least."""
    def check(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f'{text!r} is not an integer') from None
        if value < least:
            raise argparse.ArgumentTypeError(f'must be >= {least}, got {value}')
        return value
    return check


_count, _positive_int = _int_at_least(0), _int_at_least(1)


def _indented(text: str) -> str:
    return '\n'.join('  ' + line for line in (text or '').strip('\n').splitlines())


def _terrain_help() -> str:
    """The scene spec syntax and every terrain family with its parameters (scenes.py)."""
    from hexapod_description.scenes import DIFFICULTY, scene_parameters, SCENES
    import textwrap
    lines = textwrap.wrap('Scenes: FAMILY or FAMILY:key=value,key=value (e.g. rough:seed=3,'
                          'max_height=0.03, stairs:direction=1,difficulty=0.6), or an MJCF '
                          '.xml file. Families and their parameters:', 88)
    for family in SCENES:
        params = scene_parameters(family)
        lines.append(f'  {family:13s} {", ".join(params) or "(none)"}')
    lines += textwrap.wrap('difficulty in [0, 1] sets ' + '; '.join(
        f'{f}: {", ".join(f"{k} {lo:g}-{hi:g}" for k, (lo, hi) in d.items())}'
        for f, d in DIFFICULTY.items()) + ' (an explicit value wins).', 88)
    return '\n'.join(lines)


def _experiment_help() -> str:
    """Every key of an experiment config (experiment.py's example) and the terrains."""
    from hexapod_experiment import experiment as experiment_module
    import textwrap
    doc = experiment_module.__doc__.split('\n', 2)[2]
    sections = [textwrap.fill(f'{name}: ' + ', '.join(p.name for p in params), 88,
                              subsequent_indent='    ')
                for name, params in experiment_module.SECTIONS.items()]
    return ('The experiment config (every key; a bad key or value is refused by name):\n'
            + _indented(doc) + '\nThe node parameters each section may set (ros2 param '
            'describe, or hexapod params, tells their bounds):\n' + _indented(
                '\n'.join(sections)) + '\n\n' + _terrain_help())


def _common(suppress: bool) -> argparse.ArgumentParser:
    """--bags-dir and -q, for the command and (suppressed defaults: the command's stay) for
    each subcommand."""
    c = argparse.ArgumentParser(add_help=False)
    default = dict(default=argparse.SUPPRESS) if suppress else {}
    c.add_argument('--bags-dir', help='where runs are recorded (default: <repo>/bags)',
                   **default)
    c.add_argument('-q', '--quiet', action='store_true', help='no progress bar', **default)
    return c


class _Subcommands:
    """The subcommands of `hexapod`: each has its help as description and the common
    options."""

    def __init__(self, parser: argparse.ArgumentParser) -> None:
        self._sub = parser.add_subparsers(dest='cmd', required=True)
        self.experiments = ', '.join(shipped_names(experiments_dir()))

    def add_parser(self, name: str, func: Any, **kw: Any) -> argparse.ArgumentParser:
        kw.setdefault('description', kw.get('help'))
        kw.setdefault('formatter_class', argparse.RawDescriptionHelpFormatter)
        p = self._sub.add_parser(name, parents=[_common(True)], **kw)
        p.set_defaults(func=func)
        return p


def build_parser() -> argparse.ArgumentParser:
    """The `hexapod` command line; --bags-dir and -q go before or after the subcommand."""
    parser = argparse.ArgumentParser(prog='hexapod', description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter,
                                     parents=[_common(False)])
    sub = _Subcommands(parser)
    for add in (_add_run, _add_drive, _add_teleop, _add_sweep, _add_campaign, _add_tune,
                _add_compare, _add_replay,
                _add_view, _add_redrive, _add_report, _add_render, _add_params, _add_conformance,
                _add_bag_tools, _add_ros_tools, _add_robot_tools):
        add(sub)
    return parser


def _add_run(sub: _Subcommands) -> None:
    p = sub.add_parser('run', cmd_run, help='run one experiment', epilog=_experiment_help())
    p.add_argument('config', help=f'experiment YAML, or a shipped name: {sub.experiments}')
    p.add_argument('--bag', help='bag directory to create')
    p.add_argument('--duration', type=_duration, help='override the sim duration (s)')
    p.add_argument('--composed', action='store_true', help='all nodes in one process')
    p.add_argument('--namespace', type=_namespace, metavar='NS',
                   help='run the graph in this ROS namespace (e.g. robot1): graphs in distinct '
                   'namespaces share a ROS_DOMAIN_ID; the bag keeps the robot\'s topic names')
    p.add_argument('--foxglove', type=_port, nargs='?', const=DEFAULT_PORT, metavar='PORT',
                   help='serve the run live to Foxglove at ws://127.0.0.1:PORT (default port '
                   f'{DEFAULT_PORT}; a lockstep run goes faster than real time: use '
                   "--mode realtime or --wait-client, or 'hexapod view' on the bag)")
    p.add_argument('--wait-client', action='store_true',
                   help='with --foxglove: start the clock once a Foxglove client subscribed, '
                   'so that it sees the run from its start (as view does)')
    p.add_argument('--scene', metavar='SPEC', help="override the config's scene: a terrain "
                   'spec (e.g. rough:difficulty=0.5, paper_blocks) or an MJCF file')
    p.add_argument('--mode', help="override the config's mode: lockstep or realtime")
    p.add_argument('--rate', type=_positive_float, metavar='HZ',
                   help="override the config's control_rate (Hz)")
    p.add_argument('--hang-timeout', type=_positive_float, default=10.0, metavar='S',
                   help='wall seconds without progress before the run fails naming the node '
                   'that hangs (default: %(default)g; longer on a slow or busy machine)')


def _add_drive(sub: _Subcommands) -> None:
    p = sub.add_parser('drive', cmd_drive, help='a recorded real-time run a user drives',
                       description='A recorded real-time run that takes /cmd_vel, '
                       '/cmd_body_pose, /stand_up, /sit_down and gait changes from any '
                       'publisher (hexapod teleop, a Joy pad, your own node), and says what '
                       'it was sent; Ctrl-C or --duration ends it, the bag kept '
                       '(docs/driving.md).')
    p.add_argument('config', nargs='?', default='drive', help='experiment YAML, or a shipped '
                   f'name (default: %(default)s; run in real time, driven): {sub.experiments}')
    p.add_argument('--bag', help='bag directory to create')
    p.add_argument('--duration', type=_duration, help='end it at this sim time (s; default: '
                   "the config's)")
    p.add_argument('--twist', action='store_true', help='/cmd_vel is geometry_msgs/Twist '
                   '(default: TwistStamped, as hexapod teleop sends it)')
    p.add_argument('--composed', action='store_true', help='all nodes in one process')
    p.add_argument('--namespace', type=_namespace, metavar='NS',
                   help='run the graph in this ROS namespace')
    p.add_argument('--foxglove', type=_port, nargs='?', const=DEFAULT_PORT, metavar='PORT',
                   help=f'serve it live to Foxglove (default port {DEFAULT_PORT})')


def _add_teleop(sub: _Subcommands) -> None:
    p = sub.add_parser('teleop', cmd_teleop, help='drive a run from the keyboard',
                       description='A keyboard teleop (teleop_twist_keyboard\'s keys, and '
                       'stand up, sit down, gait and body pose keys, shown at the start): '
                       'TwistStamped on /cmd_vel within the planner\'s limits, read from its '
                       'parameters (docs/driving.md).')
    p.add_argument('--domain', type=_count, metavar='N', help='the run\'s ROS_DOMAIN_ID (as '
                   'hexapod drive prints it; default: $ROS_DOMAIN_ID)')
    p.add_argument('--namespace', type=_namespace, metavar='NS', help="the run's namespace")
    p.add_argument('--twist', action='store_true', help='send geometry_msgs/Twist (for a run '
                   'driven with --twist)')


def _add_sweep(sub: _Subcommands) -> None:
    p = sub.add_parser('sweep', cmd_sweep, help="the paper's five configurations + report")
    p.add_argument('--duration', type=_duration, help='override the sim duration (s)')
    p.add_argument('--out', help='report directory')
    p.add_argument('--processes', action='store_true',
                   help="one process per node (default: each run's nodes composed in one "
                   'process; the same nodes, parameters and bags, about 3x faster)')
    p.add_argument('--jobs', type=_positive_int, default=os.cpu_count() or 1,
                   help='runs at a time, each on its own ROS domain (default: the cores, '
                   '%(default)s)')


def _ray_option(p: argparse.ArgumentParser) -> None:
    p.add_argument('--ray', nargs='?', const='', metavar='ADDRESS',
                   help='run every run as a Ray task: on the cluster whose head is at ADDRESS '
                   '(HOST:PORT), or without one on a local Ray of --jobs CPUs (docs/ray.md)')


def _yes_option(p: argparse.ArgumentParser) -> None:
    p.add_argument('--yes', action='store_true', help='start even if it takes over an hour')


def _add_campaign(sub: _Subcommands) -> None:
    from hexapod_studies import campaign_spec
    from hexapod_studies.campaign_spec import campaigns_dir
    p = sub.add_parser('campaign', cmd_campaign,
                       help='terrains x seeds x cases x rates, resumable',
                       description='Run a campaign spec: every run recorded, results keyed by '
                       'config and code revision so that a killed campaign goes on where it '
                       'stopped.', epilog='The spec (every key):\n' + _indented(
                           campaign_spec.__doc__) + '\n\n' + _terrain_help())
    shipped = shipped_names(campaigns_dir())
    p.add_argument('spec', help=f'campaign YAML, or a shipped one: {", ".join(shipped)}')
    p.add_argument('--out', help='campaign directory (default: <bags>/campaign_<name>)')
    p.add_argument('--jobs', type=_positive_int, default=os.cpu_count() or 1,
                   help='runs at a time, each on its own ROS domain (default: %(default)s)')
    p.add_argument('--processes', action='store_true',
                   help='one process per node (default: composed, the same bags)')
    _yes_option(p)
    _ray_option(p)
    p.add_argument('--fast', action='store_true', help="step each run in one process "
                   "without DDS (hexapod_studies.fast: the graph's measures exactly, no bags); "
                   'a run fast.py does not step runs on the graph, which stays the default')
    p.add_argument('--report-only', action='store_true',
                   help="write the table and report of the runs in the directory (matched by "
                   "name, whatever revision ran them) with today's statistics; run nothing")


def _add_tune(sub: _Subcommands) -> None:
    from hexapod_studies import tune as tune_module
    from hexapod_studies.tune import tunes_dir
    p = sub.add_parser('tune', cmd_tune, help='tune a case on a terrain family with Optuna, '
                       'validated on held-out seeds', description='An Optuna study (resumable: '
                       'its storage keeps every trial), the best validated against the base '
                       'case on held-out seeds.', epilog='The spec (every key):\n' + _indented(
                           tune_module.__doc__))
    p.add_argument('spec', help='tune YAML, or a shipped one: '
                   f'{", ".join(shipped_names(tunes_dir()))}')
    p.add_argument('--out', help='study directory (default: <bags>/tune_<name>)')
    p.add_argument('--jobs', type=_positive_int, default=os.cpu_count() or 1,
                   help="a trial's runs at a time (default: %(default)s)")
    p.add_argument('--trials', type=_positive_int, help="finished trials wanted (default: "
                   "the spec's; a resumed study runs only the missing ones)")
    p.add_argument('--storage', help='an Optuna RDB URL shared by workers (default: '
                   "the spec's, else DIR/study.db)")
    p.add_argument('--processes', action='store_true', help='one process per node')
    _ray_option(p)
    p.add_argument('--fast', action='store_true', help="step the trials' runs in one process "
                   "without DDS (the graph's measures exactly, no bags; the validation runs "
                   'the graph)')
    p.add_argument('--fast-validation', action='store_true', help='step the validation\'s '
                   'runs in one process too, where fast.py steps them (it is the graph bit for '
                   'bit: tests/test_fast_run.py)')
    _yes_option(p)


def _add_compare(sub: _Subcommands) -> None:
    p = sub.add_parser('compare', cmd_compare,
                       help="two cases of a campaign's runs, paired per terrain",
                       description='Falls (Wilson 95 % intervals) and the mean paired '
                       'difference VARIANT - BASE of each measure over the runs on the same '
                       'terrain, seed and rate (t 95 % intervals; * Holm-adjusted signed-rank '
                       'p < 0.05), per terrain and over all runs, from DIR/runs.csv.')
    p.add_argument('directory', help='campaign directory (holds runs.csv)')
    p.add_argument('base', help='the case compared against, e.g. case4')
    p.add_argument('variant', help='the other case, e.g. case4_posture')
    p.add_argument('--remeasure', action='store_true', help="measure every finished run "
                   "again from its bag (the measures of this code, e.g. one added since)")


def _add_replay(sub: _Subcommands) -> None:
    p = sub.add_parser('replay', cmd_replay, help='publish a bag with its timing')
    p.add_argument('bag', help='bag directory')
    p.add_argument('--rate', type=_positive_float, default=1.0,
                   help='playback speed, 1 = the recorded timing (default: %(default)s)')
    p.add_argument('--topics', nargs='+', metavar='TOPIC',
                   help='publish only these topics (default: every recorded topic)')
    p.add_argument('--loop', action='store_true', help='start again at the end, until Ctrl-C')
    p.add_argument('--wait-subscribers', type=_count, default=0, metavar='N',
                   help='start once every topic has N subscribers (30 s at most)')
    p.add_argument('--wait-ready', nargs='+', metavar='NODE',
                   help='and once these nodes (e.g. /leg_lf) announced on /graph/ready')


def _add_view(sub: _Subcommands) -> None:
    p = sub.add_parser('view', cmd_view, help='serve a bag to Foxglove (WebSocket)',
                       description='Serves the bag\'s topics with their recorded timing on a '
                       'Foxglove WebSocket, with the terrain and foot forces as scene entities; '
                       'connect Foxglove to ws://HOST:PORT and load the shipped layout '
                       '(hexapod_state_publisher/config/foxglove_layout.json).')
    p.add_argument('bag', help='bag directory')
    p.add_argument('--host', default='127.0.0.1', help='address to listen on (default: '
                   '%(default)s)')
    p.add_argument('--port', type=_port, default=DEFAULT_PORT,
                   help='port (default: %(default)s; 0: any free one)')
    p.add_argument('--rate', type=_positive_float, default=1.0,
                   help='playback speed, 1 = the recorded timing (default: %(default)s)')
    p.add_argument('--loop', action='store_true', help='start again at the end, until Ctrl-C')
    p.add_argument('--now', action='store_true',
                   help='play at once (default: once the first client subscribed, so that it '
                   'sees the run from its start)')


def _add_redrive(sub: _Subcommands) -> None:
    p = sub.add_parser('redrive', cmd_redrive,
                       help='recorded sensors into fresh controllers; compare')
    p.add_argument('bag', help='bag directory recorded by `hexapod run`')


def _add_report(sub: _Subcommands) -> None:
    p = sub.add_parser('report', cmd_report, help='figures and tables from bags')
    p.add_argument('bags', nargs='+', metavar='BAG', help='bag directories')
    p.add_argument('--out', help='report directory, new or empty (default: a new one beside '
                   'the first bag, report_<bag>_<date>; a report is never replaced)')


def _add_render(sub: _Subcommands) -> None:
    p = sub.add_parser('render', cmd_render, help='a video (.mp4, .gif) of bags, side by side',
                       description='Replays each bag\'s poses and joints on its model and '
                       'terrain with MuJoCo\'s offscreen renderer (EGL, else OSMesa): a '
                       'camera tracking the torso, sim time, contact and early-touchdown '
                       'markers and foot-force arrows.')
    p.add_argument('bags', nargs='+', metavar='BAG', help='bag directories (several: side by '
                   'side, e.g. case 1 and case 4)')
    p.add_argument('-o', '--out', required=True,
                   help='file to create: .mp4 or .gif, or .png (the frame at --start)')
    p.add_argument('--size', type=_size, default=(640, 480), metavar='WxH',
                   help="each bag's panel in pixels (default: 640x480)")
    p.add_argument('--fps', type=_positive_float, default=20.0,
                   help='frames per second of video (default: %(default)s)')
    p.add_argument('--speed', type=_positive_float, default=1.0,
                   help='sim seconds per second of video (default: %(default)s)')
    p.add_argument('--start', type=float, default=0.0, help='sim time of the first frame (s)')
    p.add_argument('--end', type=float, default=None,
                   help='sim time of the last frame (s; default: the end of the bags)')


def _add_params(sub: _Subcommands) -> None:
    p = sub.add_parser('params', cmd_params,
                       help="a --params-file for every node of an experiment's graph")
    p.add_argument('config', help=f'experiment YAML, or a shipped name: {sub.experiments}')
    p.add_argument('-o', '--out', help='file to write (default: standard output)')


def _add_conformance(sub: _Subcommands) -> None:
    p = sub.add_parser('conformance', cmd_conformance,
                       help='check a driver against the robot interface')
    p.add_argument('--driver', default='sim', choices=DRIVERS,
                   help='the simulator, or the Dynamixel driver on its emulator')
    p.add_argument('--scene', default='flat',
                   help='scene of the simulated driver (default: %(default)s)')
    p.add_argument('--rate', type=_positive_float, default=20.0,
                   help='expected tick rate (Hz)')
    p.add_argument('--tolerance', type=_positive_float, default=0.05,
                   help='how close a commanded joint must come (rad)')
    p.add_argument('--command-timeout', type=_positive_float, default=0.5,
                   help="the driver's watchdog (s)")
    p.add_argument('argv', nargs=argparse.REMAINDER, help='-- then a driver command line')


def _add_bag_tools(sub: _Subcommands) -> None:
    for name, func, text in (
            ('info', cmd_info, 'topics, types, message counts, duration and config of a bag'),
            ('recover', cmd_recover, 'rebuild the intact part of a bag whose recorder was '
             'killed or whose file is damaged; the original is kept')):
        p = sub.add_parser(name, func, help=text)
        p.add_argument('bag', help='bag directory')


def main(argv: Optional[List[str]] = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    if getattr(args, 'argv', None) and args.argv[0] == '--':
        args.argv = args.argv[1:]
    try:
        return args.func(args)
    except (ConfigError, FileNotFoundError, FileExistsError, ValueError, RuntimeError,
            TimeoutError, yaml.YAMLError, DomainInUse,
            IsADirectoryError, NotADirectoryError, PermissionError) as e:   # a path in the way
        print(f'hexapod: error: {e}', file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print('hexapod: interrupted', file=sys.stderr)
        return 130


if __name__ == '__main__':
    sys.exit(main())
