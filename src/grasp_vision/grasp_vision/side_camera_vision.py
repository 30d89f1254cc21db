"""side_camera_vision: how far the held object hangs below the fingers, from the fixed
side camera's depth image (the input of Kamon's grade).

Subscribes side_camera/depth/image_raw, side_camera/camera_info and
grasp_executor/tool_pose (the tool pose for each side-camera image, from the executor's
kinematics); publishes vision/side_view (grasp_msgs/SideView). The camera's pose is its
calibration, given as parameters (eye and target, as the camera was mounted).
"""

import numpy as np
from geometry_msgs.msg import PoseStamped
from rclpy.node import Node
from sensor_msgs.msg import CameraInfo, Image

from grasp_common import node_main, parameters
from grasp_common.parameters import Parameter
from grasp_msgs.msg import SideView
from grasp_vision.camera_model import PinholeCamera
from grasp_vision.image_messages import StampMatcher, image_to_array
from grasp_vision.side_view import SideViewParameters, held_object_min_height


def look_at(eye, target):
    """Optical frame (z to the target, x horizontal) of a camera at ``eye``."""
    eye, target = np.asarray(eye, float), np.asarray(target, float)
    z = (target - eye) / np.linalg.norm(target - eye)
    x = np.cross(z, [0.0, 0.0, 1.0])
    x /= np.linalg.norm(x)
    return eye, np.column_stack([x, np.cross(z, x), z])


_V = SideViewParameters()

PARAMETERS = (
    Parameter('camera.eye', [0.5, -0.55, 0.20], "the camera's calibrated position", 'm'),
    Parameter('camera.target', [0.5, 0.0, 0.15], 'a point on its optical axis', 'm'),
    Parameter('radius', _V.radius, "around the tool's vertical axis", 'm', 0.0),
    Parameter('table_height', _V.table_height, 'table top in the table frame', 'm'),
    Parameter(
        'min_height_above_table',
        _V.min_height_above_table,
        'the table and what lies on it are lower',
        'm',
        0.0,
    ),
    Parameter('finger_reach', _V.finger_reach, 'below the tool frame', 'm', 0.0),
    Parameter('table_frame', 'table', 'frame of the tool pose'),
)


class SideCameraVision(Node):
    def __init__(self):
        super().__init__('side_camera_vision')
        values = parameters.declare(self, PARAMETERS)
        self.eye, self.rotation = look_at(values['camera.eye'], values['camera.target'])
        self.params = parameters.build(SideViewParameters, values)
        self.table_frame = values['table_frame']
        self._matcher = StampMatcher({'depth', 'info', 'tool'}, self._process)
        for msg_type, topic, kind in (
            (Image, 'side_camera/depth/image_raw', 'depth'),
            (CameraInfo, 'side_camera/camera_info', 'info'),
            (PoseStamped, 'grasp_executor/tool_pose', 'tool'),
        ):
            self._matcher.subscribe(self, msg_type, topic, kind)
        self.publisher = self.create_publisher(SideView, 'vision/side_view', 10)

    def _process(self, entry):
        view = SideView()
        view.header.stamp, view.header.frame_id = entry['depth'].header.stamp, self.table_frame
        try:
            depth = image_to_array(entry['depth'])
            info = entry['info']
            camera = PinholeCamera.from_k(info.k, info.width, info.height, self.eye, self.rotation)
            if depth.shape != (camera.height, camera.width):
                raise ValueError('depth image size differs from camera_info')
            tool = entry['tool'].pose.position
            view.object_visible, view.min_height = held_object_min_height(
                depth, camera, (tool.x, tool.y, tool.z), self.params
            )
        except ValueError as error:
            self.get_logger().warning(f'side image rejected: {error}')
            return
        self.publisher.publish(view)


def main(args=None):
    node_main.entry(SideCameraVision, args=args)


if __name__ == '__main__':
    main()
