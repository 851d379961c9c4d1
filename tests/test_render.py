"""hexapod render: a video of a bag (MuJoCo offscreen), its frame count and size, side by side,
and what it says on a bad bag or without OpenGL. The bag is written here (no ROS graph)."""
import math
from pathlib import Path
import subprocess
import sys

from hexapod_viewing.render import choose_gl_backend, frame_stamps, load_recording
from hexapod_viewing.render import RenderUnavailable
import numpy as np
import pytest
from synthetic_bag import write_bag as _bag

CLI = [sys.executable, '-m', 'hexapod_cli.cli', '-q']


@pytest.fixture(scope='module')
def gl():
    try:
        return choose_gl_backend()
    except RenderUnavailable as e:
        pytest.skip(f'no OpenGL backend on this machine: {e}')


def _main(capfd, *argv: str):
    """`hexapod -q ARGV` called in this process (the command as a process: the mp4 and gif
    tests): its exit code, what it and its render child printed, and said on stderr."""
    from hexapod_cli.cli import main
    capfd.readouterr()
    code = main(['-q', *argv])
    out = capfd.readouterr()
    return code, out.out, out.err


def _mp4_frames(path: Path):
    import imageio_ffmpeg
    gen = imageio_ffmpeg.read_frames(str(path))
    meta = next(gen)
    return meta, sum(1 for _ in gen)


def test_the_recording_holds_every_tick_with_pose_and_joints(tmp_path):
    rec = load_recording(_bag(tmp_path / 'b'))
    assert len(rec.ticks) == 21 and rec.scene == 'paper_blocks' and rec.name == 'synthetic'
    assert rec.at(int(0.52e9)).stamp == int(0.5e9) and rec.at(-1).stamp == 0
    assert bool(rec.at(int(0.05e9)).early[0]) and not rec.at(0).contact[0]
    assert frame_stamps([rec], 20.0, 1.0) == [int(round(k * 0.05e9)) for k in range(21)]
    assert len(frame_stamps([rec], 10.0, 2.0)) == 6


def test_an_mp4_has_the_frames_and_the_size_asked(tmp_path, gl):
    bag = _bag(tmp_path / 'b')
    out = tmp_path / 'run.mp4'
    res = subprocess.run([*CLI, 'render', str(bag), '-o', str(out), '--size', '320x240'],
                         capture_output=True, text=True, timeout=300)
    assert res.returncode == 0, res.stderr
    meta, n = _mp4_frames(out)
    assert n == 21 and tuple(meta['size']) == (320, 240) and meta['fps'] == 20
    assert not list(tmp_path.glob('.*partial*'))


def test_side_by_side_gif_of_two_bags(tmp_path, gl):
    from PIL import Image
    a, b = _bag(tmp_path / 'a', 'case1'), _bag(tmp_path / 'b', 'case4', lift=0.05)
    out = tmp_path / 'pair.gif'
    res = subprocess.run([*CLI, 'render', str(a), str(b), '-o', str(out), '--size', '160x120',
                          '--fps', '10', '--end', '0.5'], capture_output=True, text=True,
                         timeout=300)
    assert res.returncode == 0, res.stderr
    with Image.open(out) as img:
        assert img.size == (320, 120) and img.n_frames == 6
        frame = np.asarray(img.convert('RGB'))
    # the two panels differ (the second robot stands 5 cm higher)
    assert np.abs(frame[:, :160].astype(int) - frame[:, 160:].astype(int)).mean() > 1.0


def test_a_png_is_the_one_frame_at_start(tmp_path, gl, capfd):
    from PIL import Image
    bag = _bag(tmp_path / 'b')

    def png(start: str, name: str) -> np.ndarray:
        out = tmp_path / f'{name}.png'
        code, said, err = _main(capfd, 'render', str(bag), '-o', str(out), '--start', start,
                                '--size', '200x150')
        assert code == 0 and '1 frames' in said, err
        with Image.open(out) as img:
            assert img.size == (200, 150)
            return np.asarray(img.convert('RGB')).astype(int)
    at_half = png('0.5', 'a')
    # the frame of that instant, drawn the same way twice; not the bag's first frame, nor
    # the tick before (the robot drifted and the lf foot's contact marker changed)
    assert (png('0.5', 'again') == at_half).all()
    for other, name in (('0', 'first'), ('0.45', 'before')):
        assert np.abs(png(other, name) - at_half).mean() > 0.05, other


def test_a_corrupt_bag_gives_one_line_and_the_recover_hint(tmp_path):
    bag = _bag(tmp_path / 'b')
    mcap = next(bag.glob('*.mcap'))
    mcap.write_bytes(mcap.read_bytes()[: mcap.stat().st_size // 2])
    res = subprocess.run([*CLI, 'render', str(bag), '-o', str(tmp_path / 'x.mp4')],
                         capture_output=True, text=True, timeout=120)
    assert res.returncode != 0 and 'Traceback' not in res.stderr
    assert 'hexapod recover' in res.stderr and len(res.stderr.strip().splitlines()) == 1
    assert not (tmp_path / 'x.mp4').exists()


def test_an_existing_video_is_not_overwritten_and_bad_options_are_refused(tmp_path, capfd):
    bag = _bag(tmp_path / 'b')
    out = tmp_path / 'run.mp4'
    out.write_bytes(b'mine')
    for args, words in (([str(bag), '-o', str(out)], 'not overwritten'),
                        ([str(bag), '-o', str(tmp_path / 'x.avi')], '.mp4, .gif or .png'),
                        ([str(bag), '-o', str(tmp_path / 'y.mp4'), '--size', '321x240'],
                         'even'),
                        ([str(bag), '-o', str(tmp_path / 'z.mp4'), '--start', '5'],
                         'nothing to render')):
        code, _, err = _main(capfd, 'render', *args)
        assert code == 2 and words in err, (args, err)
    assert out.read_bytes() == b'mine'


def test_without_any_gl_backend_the_message_says_what_to_install(monkeypatch):
    import hexapod_viewing.render as render
    monkeypatch.delenv('MUJOCO_GL', raising=False)
    monkeypatch.setattr(render, '_probe', lambda backend: False)
    with pytest.raises(RenderUnavailable, match='libegl1.*libosmesa6'):
        render.choose_gl_backend()
    assert math.isfinite(render.FORCE_SCALE)
