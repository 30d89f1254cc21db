"""docker/without_ros.py, the plugin that runs the package tests where ROS is missing
(docker/Dockerfile's `algorithms` stage): a module that needs a ROS package is skipped
and says which; one that misses any other library still fails."""

import os
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DOCKER = os.path.join(ROOT, 'docker')
sys.path.insert(0, DOCKER)

import without_ros  # noqa: E402


def test_only_a_missing_ros_package_is_named():
    assert without_ros.missing_ros_package("No module named 'rclpy'") == 'rclpy'
    assert without_ros.missing_ros_package("E   No module named 'sensor_msgs.msg'") == (
        'sensor_msgs'
    )
    assert without_ros.missing_ros_package("No module named 'cv2'") is None
    assert without_ros.missing_ros_package("No module named 'rclpy_extras'") is None
    assert without_ros.missing_ros_package("cannot import name 'x' from 'rclpy'") is None


def _session(directory):
    run = subprocess.run(
        [sys.executable, '-m', 'pytest', '-q', '-rs', '-p', 'without_ros']
        + ['-p', 'no:cacheprovider', str(directory)],
        capture_output=True,
        text=True,
        cwd=directory,
        env={**os.environ, 'PYTHONPATH': DOCKER},
    )
    return run.returncode, run.stdout + run.stderr


def test_a_session_skips_what_needs_ros_and_fails_what_misses_a_library(tmp_path):
    # grasp_msgs.not_here stands for a ROS package that is not installed (rclpy is, here)
    (tmp_path / 'test_needs_ros.py').write_text(
        'import grasp_msgs.not_here\n\ndef test_x():\n    pass\n'
    )
    (tmp_path / 'test_plain.py').write_text('def test_z():\n    assert 1 + 1 == 2\n')
    code, out = _session(tmp_path)
    assert code == 0, out
    assert 'needs ROS (grasp_msgs)' in out and '1 passed, 1 skipped' in out, out
    (tmp_path / 'test_misses_a_library.py').write_text(
        'import no_such_library\n\ndef test_y():\n    pass\n'
    )
    code, out = _session(tmp_path)
    assert code != 0, out
    assert "No module named 'no_such_library'" in out and '1 skipped, 1 error' in out, out
