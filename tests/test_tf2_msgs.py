"""The workspace's tf2_msgs (src/tf2_msgs, for the PyPI wheels that lack it) is the upstream
interface: the type hash the generated code carries is the one ROS 2 Jazzy's tf2_msgs has, so
RViz, Foxglove and tf2 on a system install match our /tf."""
import json
from pathlib import Path

from ament_index_python.packages import get_package_share_directory
from rosbags.typesys import get_typestore, Stores

UPSTREAM = 'RIHS01_e369d0f05a23ae52508854b66f6aa0437f3449d652e8cbf22d5abe85d020f087'


def test_tfmessage_type_hash_is_the_upstream_one():
    share = Path(get_package_share_directory('tf2_msgs'))
    described = json.loads((share / 'msg' / 'TFMessage.json').read_text())
    hashes = {h['type_name']: h['hash_string'] for h in described['type_hashes']}
    assert hashes['tf2_msgs/msg/TFMessage'] == UPSTREAM
    # rosbags' Jazzy typestore holds the upstream definition and computes the same hash
    assert get_typestore(Stores.ROS2_JAZZY).hash_rihs01('tf2_msgs/msg/TFMessage') == UPSTREAM


def test_tfmessage_is_importable_and_holds_transforms():
    from geometry_msgs.msg import TransformStamped
    from tf2_msgs.msg import TFMessage
    m = TFMessage(transforms=[TransformStamped(child_frame_id='base_link')])
    assert m.transforms[0].child_frame_id == 'base_link'
