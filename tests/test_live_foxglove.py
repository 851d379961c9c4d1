"""`hexapod run --foxglove --wait-client`: a lockstep run (faster than real time) waits for
its first Foxglove client, who then sees it from its first tick, and every message on the
run's time: /robot_description (no stamp of its own) too, not the wall clock's."""
import asyncio
import json
import os
import struct
import subprocess
import sys
import time

import pytest
import yaml

from test_foxglove import SUBPROTOCOL

WANTED = ('/joint_states', '/robot_description', '/tf_static')


async def _first_messages(port: int, timeout: float = 30.0):
    """Subscribe to WANTED; {topic: (log time ns, CDR)} of the first message of each."""
    import websockets
    subs, first = {}, {}
    async with websockets.connect(f'ws://127.0.0.1:{port}', subprotocols=[SUBPROTOCOL],
                                  open_timeout=timeout) as ws:
        while not all(t in first for t in WANTED):
            m = await asyncio.wait_for(ws.recv(), timeout)
            if isinstance(m, str):
                d = json.loads(m)
                if d['op'] == 'advertise':
                    ask = [c for c in d['channels'] if c['topic'] in WANTED]
                    for c in ask:
                        subs[len(subs) + 1] = c
                    await ws.send(json.dumps({'op': 'subscribe', 'subscriptions': [
                        {'id': i, 'channelId': c['id']} for i, c in subs.items()
                        if c in ask]}))
            elif m[0] == 1:
                _, sub, log_time = struct.unpack_from('<BIQ', m, 0)
                first.setdefault(subs[sub]['topic'], (log_time, bytes(m[13:])))
    return first


@pytest.mark.ros
def test_a_lockstep_run_waits_for_its_client_who_sees_it_from_the_start(tmp_path):
    from hexapod_recording.bag import typestore
    cfg = tmp_path / 'lockstep.yaml'
    cfg.write_text(yaml.safe_dump(dict(name='lockstep', scene='flat', duration=2.0)))
    env = {k: v for k, v in os.environ.items() if k != 'ROS_DOMAIN_ID'}
    env['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'LOCALHOST'
    run = subprocess.Popen([sys.executable, '-m', 'hexapod_cli.cli', '-q', 'run', str(cfg),
                            '--bag', str(tmp_path / 'bag'), '--foxglove', '0',
                            '--wait-client', '--composed'], env=env, stderr=subprocess.PIPE,
                           stdout=subprocess.PIPE, text=True)
    try:
        port = None
        for line in run.stderr:
            if 'serving ws://' in line:
                port = int(line.rsplit(':', 1)[1])
                break
        assert port, run.stderr.read()
        time.sleep(3.0)         # a lockstep run of 2 s that did not wait would be over
        assert run.poll() is None
        first = asyncio.run(_first_messages(port))
        out, err = run.communicate(timeout=120)
        assert run.returncode == 0, out + err
    finally:
        if run.poll() is None:
            run.kill()
            run.wait()
    js = typestore().deserialize_cdr(first['/joint_states'][1], 'sensor_msgs/msg/JointState')
    assert (js.header.stamp.sec, js.header.stamp.nanosec) == (0, 0)     # the first tick
    # the run's time, from 0: not the wall clock (about 1.8e18 ns)
    for topic in WANTED:
        assert first[topic][0] <= 2.0e9, (topic, first[topic][0])
