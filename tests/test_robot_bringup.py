"""`hexapod robot scan|calibrate|check` against the emulator (its own process: the MuJoCo
robot behind a pty, Protocol 1.0 PhantomX or 2.0 X series) with each bring-up fault
injected; the commands run in-process, as a user runs them, through dynamixel-sdk. No ROS."""
import signal
import subprocess
import sys

from hexapod_cli.cli import main
from hexapod_dynamixel.bringup import servo_bus, torque_enabled
from hexapod_dynamixel.units import load_servo_config
from hexapod_dynamixel_emulator.links import wait_for_links
import pytest

PY = sys.executable
PX = load_servo_config('phantomx')


def _emulator(procs, tmp_path, config, *faults):
    link = tmp_path / 'dxl'
    procs.start('emulator', [PY, '-m', 'hexapod_dynamixel_emulator.emulator', '--servo-link',
                             str(link), '--sensor-link', str(tmp_path / 'board'),
                             '--servo-config', config, *faults])
    assert wait_for_links([link], lambda: procs.procs['emulator'].poll() is None), \
        procs.log_text('emulator')
    return str(link)


def _id(joint, config=PX):
    return str(config.servos[joint].dxl_id)


def test_scan_names_a_missing_a_wrong_and_a_hot_servo(procs, tmp_path, capsys):
    port = _emulator(procs, tmp_path, 'phantomx', '--missing-id', _id('rf_fti'),
                     '--wrong-model', f'{_id("rr_tc")}:ax18a', '--temperature',
                     f'{_id("lm_ctr")}:75')
    code = main(['robot', 'scan', '--servo-config', 'phantomx', '--port', port,
                 '--ids', '1-20'])
    out = capsys.readouterr().out
    assert code == 1, out
    rows = {line.split()[0]: line for line in out.splitlines()[2:-1]}   # the table's rows
    assert 'missing: does not answer' in rows[_id('rf_fti')]
    assert 'wrong model: ax18a (18), the config says ax12a (12)' in rows[_id('rr_tc')]
    assert 'overheating: 75 C >= 70 C' in rows[_id('lm_ctr')]
    assert sum(line.endswith('  ok') for line in rows.values()) == 15, out
    assert '17 of 18 servos of the config answer; 3 with problems' in out


def test_scan_names_a_voltage_drop_on_an_x_series_bus(procs, tmp_path, capsys):
    port = _emulator(procs, tmp_path, '', '--voltage', '9.6')
    assert main(['robot', 'scan', '--port', port, '--ids', '1-20']) == 1
    out = capsys.readouterr().out
    assert 'Protocol 2 at 1000000 baud' in out and out.count('xm430_w350 (1020)') == 18
    assert out.count('under-voltage: 9.6 V < 10 V') == 18, out
    assert '18 of 18 servos of the config answer; 18 with problems' in out


def test_check_finds_the_reversed_joints_on_a_stand(procs, tmp_path, capsys):
    port = _emulator(procs, tmp_path, 'phantomx', '--stand', '0.3', '--reverse-id',
                     _id('lf_ctr'), '--reverse-id', _id('lm_fti'))
    code = main(['robot', 'check', '--servo-config', 'phantomx', '--port', port, '--joints',
                 'lf_ctr,lf_fti,lm_fti,rf_ctr,rf_fti', '--settle', '0.15'])
    out = capsys.readouterr().out
    assert code == 1, out
    rows = {line.split()[0]: line for line in out.splitlines() if line[:3] in
            ('lf_', 'lm_', 'rf_')}
    for joint in ('lf_ctr', 'lm_fti'):
        assert 'reversed: it holds its load the other way round' in rows[joint], out
    for joint in ('lf_fti', 'rf_ctr', 'rf_fti'):
        assert rows[joint].rstrip().endswith('ok'), out
    assert '3 of 5 joints ok; problems: lf_ctr, lm_fti; torque off' in out


def test_check_asks_about_the_coxas_the_load_cannot_tell(procs, tmp_path, capsys,
                                                         monkeypatch):
    port = _emulator(procs, tmp_path, 'phantomx', '--stand', '0.3', '--reverse-id',
                     _id('lf_tc'))
    answers = tmp_path / 'answers'
    answers.write_text('n\ny\n')     # the user saw lf_tc turn the wrong way, rf_tc right
    monkeypatch.setattr(sys, 'stdin', answers.open())
    code = main(['robot', 'check', '--servo-config', 'phantomx', '--port', port, '--joints',
                 'lf_tc,rf_tc', '--settle', '0.1', '--ask'])
    out = capsys.readouterr().out
    assert code == 1 and out.count('did it turn counterclockwise seen from above') == 2, out
    rows = {line.split()[0]: line for line in out.splitlines() if line[:3] in ('lf_', 'rf_')}
    seen_reversed = "reversed: seen turning opposite to the config's direction"
    assert rows['lf_tc'].rstrip().endswith(seen_reversed), out
    assert 'ok (seen)' in rows['rf_tc'] and rows['rf_tc'].rstrip().endswith('ok'), out


def test_calibrate_refuses_an_existing_copy_and_a_missing_answer(procs, tmp_path, capsys,
                                                                 monkeypatch):
    mine = tmp_path / 'mine.yaml'
    mine.write_text('# my notes\n')
    args = ['robot', 'calibrate', '--servo-config', 'phantomx', '-o', str(mine)]
    assert main(args + ['--port', '/dev/null']) == 2
    assert 'exists: not overwritten' in capsys.readouterr().err
    assert mine.read_text() == '# my notes\n'
    port = _emulator(procs, tmp_path, 'phantomx', '--limp')
    monkeypatch.setattr(sys, 'stdin', open('/dev/null'))       # nobody answers
    new = tmp_path / 'new.yaml'
    assert main(['robot', 'calibrate', '--servo-config', 'phantomx', '--port', port,
                 '-o', str(new)]) == 2
    captured = capsys.readouterr()
    assert 'reference posture' in captured.out and 'no answer on standard input' in \
        captured.err
    assert not new.exists()


@pytest.mark.parametrize('bad, message', [(['--ids', '300'], 'within 0-252'),
                                          (['--port', '/tmp/nowhere/dxl'], 'does not exist')])
def test_scan_bad_input_is_a_clear_error(bad, message, capsys):
    assert main(['robot', 'scan', '--servo-config', 'phantomx', *bad]) == 2
    assert message in capsys.readouterr().err


def _torque(port_name, config=PX):
    """Every servo's Torque Enable, read over the wire by id."""
    with servo_bus(config, port_name) as bus:   # (which then switches it off: read first)
        return torque_enabled(bus)


def test_ctrl_c_during_the_check_leaves_the_torque_off(procs, tmp_path):
    port = _emulator(procs, tmp_path, 'phantomx', '--stand', '0.3')
    check = subprocess.Popen([PY, '-m', 'hexapod_cli.cli', 'robot', 'check', '--servo-config',
                              'phantomx', '--port', port, '--settle', '1.0'],
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        assert 'checking 18 joints' in check.stdout.readline(), check.stderr.read()
        assert check.stdout.readline().startswith('torque on'), check.stderr.read()
        check.send_signal(signal.SIGINT)        # while it moves (3 s to its posture)
        _, err = check.communicate(timeout=20)
    finally:
        if check.poll() is None:
            check.kill()
    assert check.returncode == 130 and 'interrupted' in err, err
    torque = _torque(port)
    assert len(torque) == 18 and set(torque.values()) == {0}, torque   # 0: off, None: no answer
