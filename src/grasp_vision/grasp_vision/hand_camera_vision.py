"""hand_camera_vision: what the hand camera sees of the object, from pixels only.

Subscribes hand_camera/{image_raw, camera_info, depth/image_raw} and hand_camera/pose
(the camera pose for each image's stamp); publishes vision/observation
(grasp_msgs/ObjectObservation) for every image and vision/held_part
(grasp_msgs/HeldPartView: the lowest point of what hangs from the hand, hold_view.py, and
the grid of what is above the table, grip_view.py) for every image with depth; serves
vision/compute_grasp_features.
Bad images get an observation with a status and a logged warning; the node goes on.
"""

import array
import inspect

import numpy as np
from geometry_msgs.msg import Point, PoseStamped
from rclpy.node import Node
from sensor_msgs.msg import CameraInfo, Image

from grasp_common import node_main, parameters
from grasp_common.parameters import Parameter
from grasp_msgs.msg import HeldPartView, MedialAxisTree, ObjectObservation
from grasp_msgs.srv import ComputeGraspFeatures
from grasp_vision import grasp_features, grip_view, hold_view, medial_axis_tree, silhouette
from grasp_vision.camera_model import PinholeCamera
from grasp_vision.image_messages import (
    StampMatcher,
    image_to_array,
    rotation_from_quaternion,
)

_S = silhouette.SilhouetteParameters()
_F = grasp_features.FingerFootprint()
_H = hold_view.HoldViewParameters()
_G = grip_view.GripViewParameters()
_TREE = {
    name: p.default
    for name, p in inspect.signature(medial_axis_tree.medial_axis_tree).parameters.items()
}

PARAMETERS = (
    Parameter(
        'segmentation.method',
        _S.method,
        'auto: depth when there is a depth image, else colour distance from the table',
        choices=('auto', 'depth', 'colour'),
    ),
    Parameter('segmentation.height_threshold', _S.height_threshold, 'above the table', 'm', 0.0),
    Parameter(
        'segmentation.colour_min_contrast',
        _S.colour_min_contrast,
        'least colour distance from the table',
        'grey levels',
        0.0,
    ),
    Parameter('segmentation.min_area_px', _S.min_area_px, 'smallest silhouette', 'px', 1),
    Parameter('table_height', _S.table_height, 'table top in the table frame', 'm'),
    Parameter('object_height', _S.object_height, 'top height assumed without depth', 'm', 0.0),
    Parameter(
        'metric_resolution',
        _S.resolution,
        'cell of the top-view grid, at the finest',
        'm',
        1e-5,
        0.01,
    ),
    Parameter(
        'metric_cells_per_pixel',
        _S.cells_per_pixel,
        "the grid's cells across a pixel's footprint on the object, at most (0: no limit)",
        '',
        0.0,
    ),
    Parameter(
        'contour_tolerance', _S.contour_tolerance, 'straight-segment simplification', 'm', 0.0
    ),
    Parameter(
        'tree.smoothing', _TREE['smoothing'], 'outline smoothing before the skeleton', 'm', 0.0
    ),
    Parameter(
        'tree.spur_ratio',
        _TREE['spur_ratio'],
        'end branches shorter than this times the local half-width are pruned',
        '',
        0.0,
    ),
    Parameter(
        'tree.min_spur_fraction',
        _TREE['min_spur_fraction'],
        'and end branches shorter than this times the object size',
        '',
        0.0,
    ),
    Parameter('tree.min_branch', _TREE['min_branch'], 'shorter branches are merged', 'm', 0.0),
    Parameter('use_depth', True, 'wait for the depth image of each colour image'),
    Parameter('table_frame', 'table', 'frame of the metric fields'),
    Parameter(
        'fingers.inset',
        _F.inset,
        "an open fingertip's footprint starts this far inside opening/2 (fingers_clear)",
        'm',
    ),
    Parameter('fingers.depth', _F.depth, "the footprint's extent along the grasp line", 'm', 0.0),
    Parameter(
        'fingers.half_width',
        _F.half_width,
        "the footprint's half extent across the line",
        'm',
        0.0,
    ),
    Parameter(
        'hold_view.min_height_above_table',
        _H.min_height_above_table,
        'what hangs from the hand is higher (held_part)',
        'm',
        0.0,
    ),
    Parameter('hold_view.min_pixels', _H.min_pixels, 'fewer: nothing held in view', 'px', 1),
    Parameter(
        'grip_view.min_height',
        _G.min_height,
        'what is higher above the table is part or fingers (held_part part_depth)',
        'm',
        0.0,
    ),
    Parameter('grip_view.step', _G.step, "the part_depth grid's pixel step", 'px', 1),
)
_SILHOUETTE_NAMES = {
    'method': 'segmentation.method',
    'height_threshold': 'segmentation.height_threshold',
    'colour_min_contrast': 'segmentation.colour_min_contrast',
    'min_area_px': 'segmentation.min_area_px',
    'table_height': 'table_height',
    'object_height': 'object_height',
    'resolution': 'metric_resolution',
    'cells_per_pixel': 'metric_cells_per_pixel',
    'contour_tolerance': 'contour_tolerance',
}


class HandCameraVision(Node):
    def __init__(self):
        super().__init__('hand_camera_vision')
        values = parameters.declare(self, PARAMETERS)
        self.params = silhouette.SilhouetteParameters(
            **{field: values[name] for field, name in _SILHOUETTE_NAMES.items()}
        )
        self.tree_params = {
            name: values[f'tree.{name}']
            for name in ('smoothing', 'spur_ratio', 'min_spur_fraction', 'min_branch')
        }
        self.use_depth = values['use_depth']
        self.table_frame = values['table_frame']
        self.finger = grasp_features.FingerFootprint(
            values['fingers.inset'], values['fingers.depth'], values['fingers.half_width']
        )
        self.hold_params = hold_view.HoldViewParameters(
            table_height=values['table_height'],
            min_height_above_table=values['hold_view.min_height_above_table'],
            min_pixels=values['hold_view.min_pixels'],
        )
        self.grip_params = grip_view.GripViewParameters(
            table_height=values['table_height'],
            min_height=values['grip_view.min_height'],
            step=values['grip_view.step'],
        )
        needed = {'rgb', 'info', 'pose'} | ({'depth'} if self.use_depth else set())
        self._matcher = StampMatcher(needed, self._process, self._dropped)
        self._latest = None
        for msg_type, topic, kind in (
            (Image, 'hand_camera/image_raw', 'rgb'),
            (CameraInfo, 'hand_camera/camera_info', 'info'),
            (Image, 'hand_camera/depth/image_raw', 'depth'),
            (PoseStamped, 'hand_camera/pose', 'pose'),
        ):
            self._matcher.subscribe(self, msg_type, topic, kind)
        self.publisher = self.create_publisher(ObjectObservation, 'vision/observation', 10)
        self.held_publisher = self.create_publisher(HeldPartView, 'vision/held_part', 10)
        self.create_service(ComputeGraspFeatures, 'vision/compute_grasp_features', self._features)

    def _dropped(self, stamp, missing):
        self.get_logger().warning(
            f'image at {stamp[0]}.{stamp[1]:09d} dropped: no {", ".join(missing)} arrived'
        )

    def _process(self, entry):
        rgb_msg, info = entry['rgb'], entry['info']
        obs = ObjectObservation()
        obs.header.stamp, obs.header.frame_id = rgb_msg.header.stamp, self.table_frame
        obs.camera_frame_id = rgb_msg.header.frame_id
        obs.camera_pose = entry['pose'].pose
        depth, camera = None, None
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
        if depth is not None and camera is not None:
            self._held_part(obs.header, depth, camera)

    def _held_part(self, header, depth, camera):
        held = HeldPartView(header=header)
        try:
            held.part_visible, held.min_height = hold_view.held_part_min_height(
                depth, camera, self.hold_params
            )
        except ValueError as error:  # logged with the observation's status already
            held.part_visible, held.min_height = False, 0.0
            self.get_logger().debug(f'held part: {error}')
        try:
            grid = grip_view.part_depth(depth, camera, self.grip_params)
            held.grid_step = self.grip_params.step
            held.grid_height, held.grid_width = (int(n) for n in grid.shape)
            held.part_depth = array.array('f', grid.astype(np.float32).tobytes())
        except ValueError as error:
            self.get_logger().debug(f'grip view: {error}')
        self.held_publisher.publish(held)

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
                finger=self.finger,
            )
        except ValueError as error:
            response.success, response.message = False, str(error)
            return response
        out = response.features
        out.length, out.distance, out.a1, out.a2, out.d = f.length, f.distance, f.a1, f.a2, f.d
        out.theta1, out.theta2, out.theta3, out.theta4 = f.theta
        out.fingers_cover = bool(f.fingers_cover)
        out.fingers_clear = bool(f.fingers_clear)
        out.contact1 = Point(x=f.contact1[0], y=f.contact1[1])
        out.contact2 = Point(x=f.contact2[0], y=f.contact2[1])
        response.success, response.message = True, 'ok'
        return response


def main(args=None):
    node_main.entry(HandCameraVision, args=args)


if __name__ == '__main__':
    main()
