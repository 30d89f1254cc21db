"""hand_camera_vision: what the hand camera sees of the object, from pixels only.

Subscribes hand_camera/{image_raw, camera_info, depth/image_raw} and hand_camera/pose
(the camera pose for each image's stamp); publishes vision/observation
(grasp_msgs/ObjectObservation) for every image; serves vision/compute_grasp_features.
Bad images get an observation with a status and a logged warning; the node goes on.
"""

import faulthandler
import signal

import numpy as np
import rclpy
from geometry_msgs.msg import Point, PoseStamped
from rcl_interfaces.msg import ParameterDescriptor
from rclpy.executors import ExternalShutdownException
from rclpy.node import Node
from sensor_msgs.msg import CameraInfo, Image

from grasp_msgs.msg import MedialAxisTree, ObjectObservation
from grasp_msgs.srv import ComputeGraspFeatures
from grasp_vision import grasp_features, medial_axis_tree, silhouette
from grasp_vision.camera_model import PinholeCamera


def image_to_array(msg):
    """rgb8/bgr8 or 32FC1 Image to a numpy array; ValueError with the reason if not."""
    if msg.height == 0 or msg.width == 0 or not msg.data:
        raise ValueError('empty image')
    if msg.encoding in ('rgb8', 'bgr8'):
        channels, dtype = 3, np.uint8
    elif msg.encoding == '32FC1':
        channels, dtype = 1, np.dtype('<f4') if not msg.is_bigendian else np.dtype('>f4')
    else:
        raise ValueError(f"unsupported encoding '{msg.encoding}' (rgb8, bgr8, 32FC1)")
    row = msg.width * channels * np.dtype(dtype).itemsize
    if msg.step < row or len(msg.data) < msg.step * msg.height:
        raise ValueError('image data shorter than height x step')
    raw = np.frombuffer(bytes(msg.data), dtype=np.uint8).reshape(msg.height, msg.step)[:, :row]
    array = raw.copy().view(dtype).reshape(msg.height, msg.width, channels)
    if msg.encoding == 'bgr8':
        array = array[:, :, ::-1]
    return array if channels == 3 else array[:, :, 0].astype(np.float32)


def rotation_from_quaternion(q):
    x, y, z, w = q.x, q.y, q.z, q.w
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
        ]
    )


def key(stamp):
    return (stamp.sec, stamp.nanosec)


class HandCameraVision(Node):
    def __init__(self):
        super().__init__('hand_camera_vision')
        p = self._param
        d = silhouette.SilhouetteParameters()
        self.params = silhouette.SilhouetteParameters(
            method=p(
                'segmentation.method', d.method, 'auto (depth when present), depth or colour'
            ),
            height_threshold=p(
                'segmentation.height_threshold', d.height_threshold, 'm above the table'
            ),
            colour_min_contrast=p(
                'segmentation.colour_min_contrast', d.colour_min_contrast, 'grey levels'
            ),
            table_height=p('table_height', d.table_height, 'm'),
            object_height=p(
                'object_height', d.object_height, 'm, top height assumed without depth'
            ),
            min_area_px=p('segmentation.min_area_px', d.min_area_px, 'px'),
            resolution=p('metric_resolution', d.resolution, 'm per cell of the top-view grid'),
            contour_tolerance=p('contour_tolerance', d.contour_tolerance, 'm'),
        )
        self.tree_params = dict(
            smoothing=p('tree.smoothing', 0.001, 'm, outline smoothing before the skeleton'),
            spur_ratio=p(
                'tree.spur_ratio', 1.6, 'spurs shorter than this x the local half-width go'
            ),
            min_spur_fraction=p(
                'tree.min_spur_fraction', 0.08, 'and spurs shorter than this x object size'
            ),
            min_branch=p('tree.min_branch', 0.002, 'm, shorter branches are merged'),
        )
        self.use_depth = p('use_depth', True, 'wait for the depth image of each colour image')
        self.table_frame = p('table_frame', 'table', 'frame of the metric fields')
        self._pending = {}
        self._latest = None
        self.create_subscription(
            Image, 'hand_camera/image_raw', lambda m: self._store(m, 'rgb'), 5
        )
        self.create_subscription(
            CameraInfo, 'hand_camera/camera_info', lambda m: self._store(m, 'info'), 5
        )
        self.create_subscription(
            Image, 'hand_camera/depth/image_raw', lambda m: self._store(m, 'depth'), 5
        )
        self.create_subscription(
            PoseStamped, 'hand_camera/pose', lambda m: self._store(m, 'pose'), 5
        )
        self.publisher = self.create_publisher(ObjectObservation, 'vision/observation', 10)
        self.create_service(ComputeGraspFeatures, 'vision/compute_grasp_features', self._features)

    def _param(self, name, default, description):
        return self.declare_parameter(
            name, default, ParameterDescriptor(description=description)
        ).value

    def _store(self, msg, kind):
        k = key(msg.header.stamp)
        entry = self._pending.setdefault(k, {})
        entry[kind] = msg
        needed = {'rgb', 'info', 'pose'} | ({'depth'} if self.use_depth else set())
        if needed <= set(entry):
            del self._pending[k]
            for old in [s for s in self._pending if s < k]:  # older images will not complete
                missing = ', '.join(sorted(needed - set(self._pending.pop(old))))
                self.get_logger().warning(
                    f'image at {old[0]}.{old[1]:09d} dropped: no {missing} arrived'
                )
            self._process(entry)
        elif len(self._pending) > 20:
            self._pending.pop(min(self._pending))

    def _process(self, entry):
        rgb_msg, info = entry['rgb'], entry['info']
        obs = ObjectObservation()
        obs.header.stamp, obs.header.frame_id = rgb_msg.header.stamp, self.table_frame
        obs.camera_frame_id = rgb_msg.header.frame_id
        obs.camera_pose = entry['pose'].pose
        try:
            rgb = image_to_array(rgb_msg)
            depth = image_to_array(entry['depth']) if 'depth' in entry else None
            q = entry['pose'].pose.orientation
            position = entry['pose'].pose.position
            camera = PinholeCamera.from_k(
                info.k,
                info.width,
                info.height,
                [position.x, position.y, position.z],
                rotation_from_quaternion(q),
            )
            result = silhouette.extract(rgb, depth, camera, self.params)
        except ValueError as error:
            result = silhouette.Silhouette(silhouette.STATUS_BAD_IMAGE, str(error))
        obs.status, obs.status_message = result.status, result.message
        if result.status != silhouette.STATUS_OK:
            self.get_logger().warning(
                f'image at {rgb_msg.header.stamp.sec}.{rgb_msg.header.stamp.nanosec:09d}: '
                f'{result.message}'
            )
        if result.ok:
            self._fill(obs, result)
            self._latest = obs
        self.publisher.publish(obs)

    def _fill(self, obs, result):
        obs.centroid_u_px, obs.centroid_v_px = (float(v) for v in result.centroid_px)
        obs.axis_angle_px, obs.area_px = float(result.axis_angle_px), float(result.area_px)
        obs.bbox_px = [int(v) for v in result.bbox_px]
        obs.contour_px = [Point(x=float(u), y=float(v)) for u, v in result.contour_px]
        obs.centroid = Point(
            x=float(result.centroid[0]), y=float(result.centroid[1]), z=float(result.top_height)
        )
        obs.axis_angle, obs.area = float(result.axis_angle), float(result.area)
        obs.major_length, obs.minor_length = float(result.major_length), float(result.minor_length)
        obs.contour = [
            Point(x=float(x), y=float(y), z=float(result.top_height)) for x, y in result.contour
        ]
        obs.occluded_area = float(result.occluded_area)
        obs.has_view_point = result.view_point is not None
        if obs.has_view_point:
            obs.view_point = Point(
                x=float(result.view_point[0]),
                y=float(result.view_point[1]),
                z=float(result.top_height),
            )
        tree = medial_axis_tree.medial_axis_tree(result, **self.tree_params)
        obs.tree = MedialAxisTree(
            parent=list(tree.parent),
            branch_length=[float(v) for v in tree.length],
            position=[Point(x=float(x), y=float(y)) for x, y in tree.position],
        )

    def _features(self, request, response):
        obs = request.observation if request.use_observation else self._latest
        if (
            obs is None
            or obs.status
            not in (ObjectObservation.STATUS_OK, ObjectObservation.STATUS_CUT_BY_BORDER)
            or len(obs.contour) < 3
        ):
            response.success, response.message = False, 'no usable observation of an object'
            return response
        g = request.grasp
        try:
            f = grasp_features.compute(
                [(p.x, p.y) for p in obs.contour],
                (obs.centroid.x, obs.centroid.y),
                obs.major_length,
                (g.x, g.y),
                g.yaw,
                request.max_opening,
            )
        except ValueError as error:
            response.success, response.message = False, str(error)
            return response
        out = response.features
        out.length, out.distance, out.a1, out.a2, out.d = f.length, f.distance, f.a1, f.a2, f.d
        out.theta1, out.theta2, out.theta3, out.theta4 = f.theta
        out.fingers_cover = bool(f.fingers_cover)
        out.contact1 = Point(x=f.contact1[0], y=f.contact1[1])
        out.contact2 = Point(x=f.contact2[0], y=f.contact2[1])
        response.success, response.message = True, 'ok'
        return response


def main(args=None):
    faulthandler.register(signal.SIGUSR1)  # kill -USR1 <pid>: print every thread's stack
    rclpy.init(args=args)
    node = HandCameraVision()
    try:
        rclpy.spin(node)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    except RuntimeError:
        if rclpy.ok():  # a take racing the shutdown on SIGINT is not an error
            raise
    finally:
        node.destroy_node()
        rclpy.try_shutdown()


if __name__ == '__main__':
    main()
