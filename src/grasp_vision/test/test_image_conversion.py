"""sensor_msgs/Image to arrays: the encodings the node takes and clear errors for the rest."""

import numpy as np
import pytest
from sensor_msgs.msg import Image

from grasp_vision.image_messages import image_to_array


def test_rgb8_bgr8_and_padded_rows():
    rgb = np.arange(2 * 3 * 3, dtype=np.uint8).reshape(2, 3, 3)
    padded = np.zeros((2, 12), np.uint8)
    padded[:, :9] = rgb.reshape(2, 9)
    msg = Image(height=2, width=3, encoding='rgb8', step=12, data=padded.tobytes())
    assert np.array_equal(image_to_array(msg), rgb)
    msg.encoding = 'bgr8'
    assert np.array_equal(image_to_array(msg), rgb[:, :, ::-1])


def test_depth_32fc1():
    depth = np.array([[0.5, 0.25]], np.float32)
    msg = Image(height=1, width=2, encoding='32FC1', step=8, data=depth.astype('<f4').tobytes())
    assert np.array_equal(image_to_array(msg), depth)


def test_depth_16uc1_in_millimetres_with_no_reading_as_nan():
    raw = np.array([[500, 0, 1250]], '<u2')
    msg = Image(height=1, width=3, encoding='16UC1', step=6, data=raw.tobytes())
    depth = image_to_array(msg)
    assert depth.dtype == np.float32
    assert np.allclose(depth[0, [0, 2]], [0.5, 1.25]) and np.isnan(depth[0, 1])


@pytest.mark.parametrize(
    'msg, message',
    [
        (Image(), 'empty image'),
        (
            Image(height=1, width=1, encoding='mono16', step=2, data=b'\0\0'),
            'unsupported encoding',
        ),
        (Image(height=2, width=2, encoding='rgb8', step=6, data=b'\0' * 6), 'shorter than'),
    ],
)
def test_bad_images_get_a_reason(msg, message):
    with pytest.raises(ValueError, match=message):
        image_to_array(msg)
