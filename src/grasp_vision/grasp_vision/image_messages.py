"""Camera messages without rclpy: sensor_msgs/Image to arrays, poses to rotations, and the
matching of the messages that belong to one image by their stamp."""

import math

import numpy as np


def image_to_array(msg):
    """rgb8/bgr8, 32FC1 (depth, m) or 16UC1 (depth, mm: most depth cameras' drivers) Image
    to a numpy array, depth in metres with NaN where there is no reading (REP 118: 0 in
    16UC1); ValueError with the reason if not."""
    if msg.height == 0 or msg.width == 0 or not msg.data:
        raise ValueError('empty image')
    if msg.encoding in ('rgb8', 'bgr8'):
        channels, dtype = 3, np.uint8
    elif msg.encoding == '32FC1':
        channels, dtype = 1, np.dtype('<f4') if not msg.is_bigendian else np.dtype('>f4')
    elif msg.encoding == '16UC1':
        channels, dtype = 1, np.dtype('<u2') if not msg.is_bigendian else np.dtype('>u2')
    else:
        raise ValueError(f"unsupported encoding '{msg.encoding}' (rgb8, bgr8, 32FC1, 16UC1)")
    row = msg.width * channels * np.dtype(dtype).itemsize
    if msg.step < row or len(msg.data) < msg.step * msg.height:
        raise ValueError('image data shorter than height x step')
    raw = np.frombuffer(bytes(msg.data), dtype=np.uint8).reshape(msg.height, msg.step)[:, :row]
    array = raw.copy().view(dtype).reshape(msg.height, msg.width, channels)
    if msg.encoding == 'bgr8':
        array = array[:, :, ::-1]
    if msg.encoding == '16UC1':
        millimetres = array[:, :, 0].astype(np.float32)
        return np.where(millimetres > 0, millimetres * 0.001, np.nan).astype(np.float32)
    return array if channels == 3 else array[:, :, 0].astype(np.float32)


def rotation_from_quaternion(q):
    """The rotation matrix of a geometry_msgs/Quaternion; ValueError unless it is a unit
    quaternion (norm within 1 %, then normalized)."""
    x, y, z, w = q.x, q.y, q.z, q.w
    norm = math.sqrt(x * x + y * y + z * z + w * w)
    if not (math.isfinite(norm) and abs(norm - 1.0) <= 0.01):
        raise ValueError(f'camera pose orientation is not a unit quaternion (norm {norm:.3g})')
    x, y, z, w = x / norm, y / norm, z / norm, w / norm
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
        ]
    )


def stamp_key(stamp):
    """A header stamp as a sortable tuple."""
    return (stamp.sec, stamp.nanosec)


class StampMatcher:
    """Collects the messages of one image (colour, depth, camera_info, pose ...) by their
    header stamp and hands each complete set to ``on_complete({kind: msg})``.

    Sets older than a completed one will not complete (the streams are in order): they are
    dropped, reported to ``on_dropped(stamp, missing_kinds)``. At most ``keep`` incomplete
    sets are held, so a stream that stops cannot grow the memory."""

    def __init__(self, needed, on_complete, on_dropped=None, keep=20):
        self.needed, self.keep = frozenset(needed), keep
        self.on_complete, self.on_dropped = on_complete, on_dropped
        self.pending = {}

    def subscribe(self, node, msg_type, topic, kind, depth=5):
        """Subscribe ``node`` to ``topic``, its messages added as ``kind``."""
        return node.create_subscription(msg_type, topic, lambda m: self.add(m, kind), depth)

    def add(self, msg, kind):
        stamp = stamp_key(msg.header.stamp)
        entry = self.pending.setdefault(stamp, {})
        entry[kind] = msg
        if self.needed <= set(entry):
            del self.pending[stamp]
            for old in [s for s in self.pending if s < stamp]:
                missing = sorted(self.needed - set(self.pending.pop(old)))
                if self.on_dropped is not None:
                    self.on_dropped(old, missing)
            self.on_complete(entry)
        elif len(self.pending) > self.keep:
            self.pending.pop(min(self.pending))
