"""Bags -> the paper's results: Fig. 4 (roll, pitch, torso height over time), Fig. 5 (a middle
leg's foot trajectory, case 4 vs case 1) and a table per run (Markdown), as PNG + SVG.
"""
from __future__ import annotations

from dataclasses import dataclass
import functools
import math
from pathlib import Path
from typing import Any, Dict, List, Optional, Sequence, Tuple

from hexapod_description.robot import LEGS
from hexapod_description.stamps import stamp_ns
from hexapod_interface.topics import BODY_POSE, DIAGNOSTICS, leg_state_topic, SIM_FEET
from hexapod_interface.topics import ODOM, SIM_FOOT_LOADS, SIM_JOINT_WORK
import numpy as np
import yaml

from hexapod_recording.bag import bag_info, decode_topics, load_yaml, typestore
from .metrics import FallCriteria, height_above_feet, run_metrics, RunMetrics, unwrapped_rpy
from .odometry import odometry_drift
from .terrain import terrain_of


@dataclass
class RunData:
    name: str
    bag: Path
    config: dict
    t: np.ndarray
    base_pos: np.ndarray
    base_quat: np.ndarray
    feet_t: np.ndarray
    foot_world: np.ndarray      # (T, 6, 3)
    foot_contact: np.ndarray    # (T, 6)
    touchdowns: int
    metrics: Optional[RunMetrics] = None


# what a run's measures read: a bag of these alone gives them all (a tuning trial records it)
MEASURED_TOPICS = (BODY_POSE, SIM_FEET, SIM_FOOT_LOADS, SIM_JOINT_WORK, DIAGNOSTICS,
                   ODOM) + tuple(leg_state_topic(leg) for leg in LEGS)


def load_run(bag: Path, settle: float = 0.5, ts=None) -> RunData:
    """Arrays of one run from its bag (ground-truth pose and feet, leg states)."""
    ts = ts or typestore()
    info = bag_info(bag)
    config = load_yaml((info['custom_data'] or {}).get('config') or '{}') or {}
    data = decode_topics(bag, [t for t in MEASURED_TOPICS if t in info['topics']], ts)
    return run_from_messages(bag, config, data, settle)


def run_from_messages(bag: Path, config: Dict[str, Any],
                      data: Dict[str, List[Tuple[int, Any]]], settle: float = 0.5) -> RunData:
    """A run's arrays and measures from its messages (topic -> [(log time, message)]: a
    bag's, or those an in-process run made, fast.py) and its experiment config."""
    poses = data.get(BODY_POSE, [])
    if not poses:
        raise ValueError(f'{bag}: no {BODY_POSE} messages')
    t = np.array([stamp_ns(m.header.stamp) * 1e-9 for _, m in poses])
    pos = np.array([[m.pose.position.x, m.pose.position.y, m.pose.position.z]
                    for _, m in poses])
    quat = np.array([[m.pose.orientation.w, m.pose.orientation.x, m.pose.orientation.y,
                      m.pose.orientation.z] for _, m in poses])
    feet = data.get(SIM_FEET, [])
    ft = np.array([stamp_ns(m.header.stamp) * 1e-9 for _, m in feet])
    fw = np.array([[[p.x, p.y, p.z] for p in m.positions] for _, m in feet]).reshape(-1, 6, 3)
    fc = np.array([list(m.contact) for _, m in feet], bool).reshape(-1, 6)
    events = [(stamp_ns(m.header.stamp), k, m.normal_force) for k, leg in enumerate(LEGS)
              for _, m in data.get(leg_state_topic(leg), []) if m.touchdown_event]
    forces = [f for _, _, f in events]
    touchdowns = len(forces)
    detections = touchdown_detections([(ns, k) for ns, k, _ in events],
                                      data.get(SIM_FOOT_LOADS, []))
    run = RunData(config.get('name', bag.name), bag, config, t, pos, quat, ft, fw, fc,
                  touchdowns)
    work = data.get(SIM_JOINT_WORK, [])
    effort = dict(joint_work=(np.array([stamp_ns(m.header.stamp) * 1e-9 for _, m in work]),
                              np.array([m.positive_work for _, m in work]),
                              np.array([m.absolute_work for _, m in work])),
                  mass=_robot_mass(config)) if work else {}
    effort.update(terrain=terrain_of(config), features=terrain_of(config, features=True),
                  lying=config.get('start_pose') == 'lying')
    # align the feet with the poses (both published every tick)
    common = np.intersect1d(np.round(t, 6), np.round(ft, 6)) if len(ft) else np.array([])
    if len(common):
        ip = np.isin(np.round(t, 6), common)
        jf = np.isin(np.round(ft, 6), common)
        run.metrics = run_metrics(t[ip], pos[ip], quat[ip], fw[jf], fc[jf], touchdowns,
                                  settle, touchdown_forces=forces, detections=detections,
                                  **effort)
    else:
        run.metrics = run_metrics(t, pos, quat, touchdowns=touchdowns, settle=settle,
                                  touchdown_forces=forces, detections=detections, **effort)
    run.metrics.halted_at = guard_halt(data.get(DIAGNOSTICS, []))
    for key, value in odometry_drift(data.get(ODOM, []), poses,
                                     run.metrics.measured_from).items():
        setattr(run.metrics, key, value)
    run.metrics.false_touchdowns = false_touchdowns(
        [(ns, k) for ns, k, _ in events], data.get(SIM_FEET, []))
    return run


# a detection later than this after the crossing is a missed touchdown's, not a latency
MAX_DETECTION_NS = 500_000_000


def touchdown_detections(events: Sequence[Tuple[int, int]],
                         foot_loads: Sequence[Tuple[int, Any]]) -> List[Tuple[float, float]]:
    """What the physics steps saw of each detected touchdown (tick ns, leg index): (latency
    s from the load cell's crossing of the threshold to the detecting tick, the peak load N of
    the period of that crossing), from /sim/foot_loads (sim only). The crossing is the last
    one at or before the detecting tick's period with the load above the threshold in every
    period since (a foot sensor detects it a tick after; an estimate from the servos' torques
    may take longer, up to MAX_DETECTION_NS); a detection with no such crossing (the foot not
    on the ground, or a foot dragged on since an earlier stance) has none."""
    loads = {stamp_ns(m.header.stamp): m for _, m in foot_loads}
    ticks = sorted(loads)
    index = {ns: i for i, ns in enumerate(ticks)}
    out = []
    for ns, k in events:
        i = index.get(ns)
        while i is not None and i >= 0 and ns - ticks[i] <= MAX_DETECTION_NS:
            m = loads[ticks[i]]
            if math.isfinite(m.crossing_time[k]):
                out.append((ns * 1e-9 - m.crossing_time[k], m.peak_load[k]))
                break
            if not m.peak_load[k] > m.threshold:
                break                   # below the threshold the whole period: no contact
            i -= 1
    return out


def false_touchdowns(events: Sequence[Tuple[int, int]],
                     feet: Sequence[Tuple[int, Any]]) -> float:
    """Early touchdowns (tick ns, leg index) detected while the simulator had that foot out
    of contact on that tick and the one before (a load the foot's sensor reported and the
    ground did not: noise, or the swing's own acceleration); NaN without ground truth."""
    if not feet:
        return float('nan')
    contact = {stamp_ns(m.header.stamp): list(m.contact) for _, m in feet}
    ticks = sorted(contact)
    before = dict(zip(ticks[1:], ticks[:-1]))
    return float(sum(1 for ns, k in events if ns in contact and not contact[ns][k]
                     and not contact.get(before.get(ns, ns), [True] * 6)[k]))


def guard_halt(diagnostics: Sequence[Tuple[int, Any]]) -> float:
    """When the planner's tip-over guard halted the walk (its gait_planner status on
    /diagnostics says halted_at), NaN if it never did."""
    for _, msg in diagnostics:
        for status in msg.status:
            if status.name == 'gait_planner':
                values = {kv.key: kv.value for kv in status.values}
                if 'halted_at' in values:
                    return float(values['halted_at'])
    return float('nan')


def _robot_mass(config: Dict[str, Any]) -> float:
    """The mass (kg) of the robot a run simulated (the packaged one), scaled and with the
    payload of its realism (the world it drew: realism_world)."""
    from hexapod_description.robot import load_robot
    realism = {**(config.get('realism') or {}), **(config.get('realism_world') or {})}
    mass = load_robot().total_mass
    return mass * float(realism.get('mass_scale', 1.0)) + float(realism.get('payload_kg', 0.0))


def _case_label(run: RunData) -> str:
    legs = run.config.get('legs', {})
    if legs.get('adaptive') is False:
        return f'{run.name} (non-adaptive)'
    if 'omega_n' in legs:
        return f'{run.name} (wn={legs["omega_n"]:g}, zeta={legs.get("zeta", 0):g})'
    return run.name


STYLES = ('-', '--', ':', '-.')


def _style(k: int) -> Dict[str, Any]:
    """Line k's style: colour and dash cycle apart, so that curves that overlap (cases 2-5
    differ by hundredths of a degree) stay distinguishable."""
    return dict(color=f'C{k % 10}', ls=STYLES[k % len(STYLES)], lw=1.6 - 0.25 * (k % 3))


def blocks_of(run: RunData) -> List[Any]:
    """The boxes of the run's scene (its config, as the simulator built it); [] if unknown."""
    from hexapod_description.robot import load_robot
    from hexapod_description.scenes import make_scene
    from hexapod_experiment.experiment import parse_experiment
    try:
        spec = parse_experiment(run.config).scene_spec()
        robot = load_robot()
        return make_scene(spec, {leg: tuple(robot.standing_foot(leg)[:2])
                                 for leg in LEGS}).boxes
    except (ValueError, KeyError, TypeError):
        return []


def on_blocks(run: RunData, boxes: Sequence[Any]) -> np.ndarray:
    """(T,) bool over run.feet_t: some foot in contact stands within a box's footprint."""
    if not len(run.foot_world) or not boxes:
        return np.zeros(len(run.feet_t), bool)
    fw, fc = run.foot_world, run.foot_contact.astype(bool)
    on = np.zeros(fw.shape[:2], bool)
    for b in boxes:
        (x, y, _), (hx, hy, _) = b.pos, b.half_size
        on |= (np.abs(fw[:, :, 0] - x) <= hx) & (np.abs(fw[:, :, 1] - y) <= hy)
    return (on & fc).any(axis=1)


def _shade(ax, t: np.ndarray, mask: np.ndarray, label: Optional[str] = None) -> None:
    """Shade the spans of t where mask holds."""
    edges = np.flatnonzero(np.diff(np.r_[False, mask, False].astype(int)))
    for k, (a, b) in enumerate(zip(edges[::2], edges[1::2])):
        ax.axvspan(t[a], t[min(b, len(t) - 1)], color='0.85', zorder=0,
                   label=label if k == 0 else None)


@functools.lru_cache(maxsize=1)
def _case4_legs() -> Dict[str, Any]:
    """The shipped case4 config's legs section (read once)."""
    from hexapod_experiment.experiment import load_experiment, resolve_experiment
    return load_experiment(resolve_experiment('case4')).legs


def reference_run(runs: Sequence[RunData]) -> RunData:
    """The run the others are compared with: case 4's impedance (the shipped case4 config,
    the paper's best), else the first."""
    case4 = _case4_legs()
    return next((r for r in runs if r.config.get('legs', {}).get('adaptive', True) and all(
        r.config.get('legs', {}).get(k) == case4[k] for k in ('omega_n', 'zeta'))), runs[0])


def figure_posture(runs: Sequence[RunData], out: Path) -> List[Path]:
    """Fig. 4: (a) roll, (b) pitch, (c) torso height over time, a line per run, the times a
    foot stands on a block shaded; with several runs, (d) each run's height minus the
    reference run's (case 4), where curves that overlap in (c) come apart; with the feet's
    ground truth, the torso's height above its feet in contact (the height that sinks when
    the legs fold, whatever the ground's rise)."""
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    ref = reference_run(runs)
    titles = ['roll (deg)', 'pitch (deg)', 'torso height\n(mm)']
    if len(runs) > 1:
        titles.append(f'height minus\n{ref.name} (mm)')
    feet = all(len(r.foot_world) for r in runs)
    if feet:
        titles.append('height above the feet\nin contact (mm)')
    n = len(titles)
    fig, axes = plt.subplots(n, 1, figsize=(8, 2.2 * n + 1.2), sharex=True)
    for k, run in enumerate(runs):
        rpy = np.degrees(unwrapped_rpy(run.base_quat))
        style, label = _style(k), _case_label(run)
        axes[0].plot(run.t, rpy[:, 0], label=label, **style)
        axes[1].plot(run.t, rpy[:, 1], **style)
        axes[2].plot(run.t, run.base_pos[:, 2] * 1e3, **style)
        if len(runs) > 1 and run is not ref:
            axes[3].plot(run.t, (run.base_pos[:, 2] - np.interp(
                run.t, ref.t, ref.base_pos[:, 2])) * 1e3, **style)
        if feet:
            pos = np.column_stack([np.interp(run.feet_t, run.t, run.base_pos[:, i])
                                   for i in range(3)])
            axes[-1].plot(run.feet_t, height_above_feet(pos, run.foot_world,
                                                        run.foot_contact) * 1e3, **style)
    mask = on_blocks(ref, blocks_of(ref))
    for ax in axes:
        if mask.any():
            _shade(ax, ref.feet_t, mask, 'a foot on a block' if ax is axes[0] else None)
        ax.grid(True, alpha=0.3)
    for k, (ax, title) in enumerate(zip(axes, titles)):
        ax.set_ylabel(f'({"abcde"[k]}) {title}', fontsize=9)
    axes[-1].set_xlabel('sim time (s)')
    fig.suptitle('Torso posture (cf. the paper\'s Fig. 4)')
    # the legend under the title, where a reader looks first, at the size of the axes' text
    fig.legend(*axes[0].get_legend_handles_labels(), loc='upper center', fontsize=9,
               ncol=min(3, len(runs) + 1), frameon=False, bbox_to_anchor=(0.5, 0.965))
    rows = -(-(len(runs) + 1) // 3)
    fig.tight_layout(rect=(0, 0, 1, 0.962 - 0.018 * rows))
    return _save(fig, out / 'fig4_posture')


def figure_foot(runs: Sequence[RunData], out: Path, leg: str = 'lm') -> List[Path]:
    """Fig. 5: a middle leg's foot trajectory (ground truth): (a) forward position vs height,
    the blocks on its track shaded, (b) its lateral position over time."""
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    i = LEGS.index(leg)
    fig, axes = plt.subplots(2, 1, figsize=(8, 6.5))
    for k, run in enumerate(runs):
        if not len(run.foot_world):
            continue
        style, label = _style(k), _case_label(run)
        axes[0].plot(run.foot_world[:, i, 0], run.foot_world[:, i, 2] * 1e3, label=label,
                     **style)
        axes[1].plot(run.feet_t, run.foot_world[:, i, 1] * 1e3, **style)
    ref = reference_run(runs)
    if len(ref.foot_world):
        y = float(np.median(ref.foot_world[:, i, 1]))
        shaded = False
        for b in blocks_of(ref):            # the blocks on this foot's track
            (bx, by, bz), (hx, hy, hz) = b.pos, b.half_size
            if abs(y - by) <= hy:
                axes[0].axvspan(bx - hx, bx + hx, color='0.85', zorder=0,
                                label=None if shaded else f'a block on {leg}\'s track '
                                f'({(bz + hz) * 1e3:.0f} mm)')
                shaded = True
    axes[0].set_xlabel(f'(a) {leg} foot x, world (m)')
    axes[0].set_ylabel('foot height (mm)')
    axes[1].set_xlabel('sim time (s)')
    axes[1].set_ylabel(f'(b) {leg} foot y, world (mm)')
    for ax in axes:
        ax.grid(True, alpha=0.3)
    axes[0].set_title(f'Middle leg ({leg}) foot trajectory (cf. the paper\'s Fig. 5)')
    fig.legend(*axes[0].get_legend_handles_labels(), loc='lower center', fontsize=7,
               ncol=min(3, len(runs) + 1), frameon=False)
    fig.tight_layout(rect=(0, 0.07, 1, 1))
    return _save(fig, out / f'fig5_foot_{leg}')


def _save(fig, stem: Path) -> List[Path]:
    import matplotlib.pyplot as plt
    paths = [stem.with_suffix('.png'), stem.with_suffix('.svg')]
    fig.savefig(paths[0], dpi=110)
    fig.savefig(paths[1])
    plt.close(fig)
    return paths


COLUMNS = [('roll_rms_deg', 'roll RMS (deg)', 2), ('roll_p2p_deg', 'roll p-p (deg)', 2),
           ('pitch_rms_deg', 'pitch RMS (deg)', 2), ('pitch_p2p_deg', 'pitch p-p (deg)', 2),
           ('height_rms_mm', 'height RMS (mm)', 2), ('height_p2p_mm', 'height p-p (mm)', 2),
           ('slippage_mm', 'stance slippage (mm)', 1), ('distance', 'distance (m)', 3),
           ('progress', 'progress (m)', 3), ('early_touchdowns', 'early touchdowns', 0),
           ('min_stability_margin_mm', 'min stability margin (mm)', 1),
           ('cost_of_transport', 'cost of transport', 1),
           ('mean_abs_power_w', 'mean abs joint power (W)', 2),
           ('fell_at', 'fell at (s)', 2)]


# shown only when some run has it (a planner with the tip-over guard halted its walk)
HALTED = ('halted_at', 'halted at (s)', 2)


def table_markdown(runs: Sequence[RunData]) -> str:
    columns = COLUMNS + ([HALTED] if any(not math.isnan(r.metrics.halted_at) for r in runs)
                         else [])
    head = '| run | ' + ' | '.join(c[1] for c in columns) + ' |'
    sep = '| --- |' + ' ---: |' * len(columns)
    rows = [head, sep]
    for run in runs:
        m = run.metrics.as_dict()
        cells = []
        for key, _, digits in columns:
            v = m[key]
            cells.append('-' if isinstance(v, float) and math.isnan(v) else
                         (f'{v:.{digits}f}' if digits else str(int(v))))
        rows.append(f'| {_case_label(run)} | ' + ' | '.join(cells) + ' |')
    return '\n'.join(rows)


def write_report(bags: Sequence[Path], out: Path, settle: float = 0.5) -> Path:
    """Figures and report.md for the given bags; returns the report path."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    ts = typestore()
    runs = [load_run(Path(b), settle, ts) for b in bags]
    fig4 = figure_posture(runs, out)
    # Fig. 5 compares the non-adaptive case 1 with case 4 (reference_run): those, or all
    ref = reference_run(runs)
    chosen = [r for r in runs if r.config.get('legs', {}).get('adaptive') is False or
              r is ref] or runs
    fig5 = figure_foot(chosen, out)
    lines = ['# Hexapod reactive locomotion: results', '',
             f'Runs: {len(runs)}. Metrics from t = {settle:g} s (after the stand-up transient); '
             'RMS about the mean, p-p = peak to peak; slippage = horizontal travel of feet '
             'while MuJoCo reports them in contact, summed over the six feet; distance = '
             'net horizontal displacement, progress = displacement along the commanded '
             'direction (negative: backwards); stability margin = distance of the torso CoM '
             'projection to the edge of the support polygon of the feet MuJoCo reports in '
             'contact (ticks with at least three), negative outside; cost of transport = the '
             "18 joints' positive mechanical work (servo torque x joint velocity, every physics "
             'step) / (m g distance); mean abs joint power = their mean |torque x velocity|; '
             'fell at = when the robot went down (falls.md): upside down, tilted beyond '
             f'{FallCriteria().tilt_deg:g} deg and not back upright within '
             f'{FallCriteria().recover_s:g} s, or its body on the terrain for '
             f'{FallCriteria().contact_s:g} s (- : never). '
             'Angles are unwrapped.', '',
             table_markdown(runs), '',
             '## Torso posture (Fig. 4)', '', f'![posture]({fig4[0].name})', '',
             '## Middle-leg foot trajectory (Fig. 5)', '', f'![foot]({fig5[0].name})', '',
             '## Bags', '']
    for run in runs:
        info = bag_info(run.bag)
        rev = (info['custom_data'] or {}).get('revision', '')
        lines.append(f'- `{run.bag}`: {info["message_count"]} messages, '
                     f'{info["duration"]:.2f} s, code {rev}')
    report = out / 'report.md'
    report.write_text('\n'.join(lines) + '\n')
    (out / 'metrics.yaml').write_text(yaml.safe_dump(
        {r.name: {k: (None if isinstance(v, float) and math.isnan(v) else v)
                  for k, v in r.metrics.as_dict().items()} for r in runs}, sort_keys=False))
    return report
