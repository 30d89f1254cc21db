"""hand_camera_vision in the graph: observations from triggered images at the camera
pose the executor reports, grasp features on request, bad images rejected."""

import math

import pytest
from rclpy.action import ActionClient
from sensor_msgs.msg import Image
from std_srvs.srv import Trigger

from grasp_bringup.testing import (
    EXECUTOR_NODE,
    PACED_SIM_NODE,
    SIDE_VISION_NODE,
    VISION_NODE,
    call_service,
    running_cell,
    spin_until,
)
from grasp_msgs.action import MoveHandCamera
from grasp_msgs.msg import GraspPose2D, ObjectObservation, SideView
from grasp_msgs.srv import ComputeGraspFeatures, GetObjectState, SpawnObject


@pytest.fixture(scope='module')
def cell(tmp_path_factory, ros_node):
    yield from running_cell(
        tmp_path_factory.mktemp('cell'),
        [PACED_SIM_NODE, EXECUTOR_NODE, VISION_NODE, SIDE_VISION_NODE],
        ros_node,
    )


def observe(node, observations):
    # the vision node may still be starting (its imports take seconds on a loaded machine):
    # an image published before it subscribes is lost, as on a real camera
    assert spin_until(
        node,
        lambda: (
            all(
                node.count_subscribers(t) >= 1
                for t in (
                    'hand_camera/image_raw',
                    'hand_camera/depth/image_raw',
                    'hand_camera/pose',
                )
            )
            and node.count_publishers('vision/observation') >= 1
        ),
        60.0,
    ), 'the vision node did not come up'
    count = len(observations)
    trigger = node.create_client(Trigger, 'hand_camera/trigger')
    # as the supervisor does: the graph shows the vision node's endpoints before every
    # publisher has matched them, and an image sent before that is lost; trigger again
    for _ in range(3):
        assert call_service(node, trigger, Trigger.Request()).success
        if spin_until(node, lambda: len(observations) > count, 10.0):
            break
    assert len(observations) > count, 'no observation after three triggers'
    return observations[-1]


@pytest.mark.slow
def test_observation_and_features_of_a_ledge(cell, ros_node):
    observations = []
    ros_node.create_subscription(ObjectObservation, 'vision/observation', observations.append, 10)
    spawn = ros_node.create_client(SpawnObject, 'sim/spawn_object')
    spawned = call_service(
        ros_node,
        spawn,
        SpawnObject.Request(name='ledge_5', pose=GraspPose2D(x=0.52, y=0.03, yaw=0.4)),
    )
    assert spawned.success
    camera = ActionClient(ros_node, MoveHandCamera, 'move_hand_camera')
    assert camera.wait_for_server(timeout_sec=60.0)
    goal = MoveHandCamera.Goal(height=0.40)
    goal.view.x, goal.view.y, goal.view.yaw = 0.52, 0.03, 0.4
    sent = camera.send_goal_async(goal)
    assert spin_until(ros_node, sent.done, 30.0)
    result = sent.result().get_result_async()
    assert spin_until(ros_node, result.done, 60.0) and result.result().result.success
    obs = observe(ros_node, observations)
    assert obs.status == ObjectObservation.STATUS_OK, obs.status_message
    truth = call_service(
        ros_node,
        ros_node.create_client(GetObjectState, 'sim/get_object_state'),
        GetObjectState.Request(object_id=spawned.object_id),
    )
    p = truth.pose.pose.position
    assert math.hypot(obs.centroid.x - p.x, obs.centroid.y - p.y) < 0.001
    assert abs(obs.axis_angle - 0.4) < math.radians(1.0)
    assert obs.header.frame_id == 'table' and len(obs.contour) >= 4
    assert obs.tree.parent[0] == -1 and len(obs.tree.parent) == len(obs.tree.branch_length) >= 2
    features = ros_node.create_client(ComputeGraspFeatures, 'vision/compute_grasp_features')
    request = ComputeGraspFeatures.Request(max_opening=0.08)
    request.grasp.x, request.grasp.y, request.grasp.yaw = (
        obs.centroid.x,
        obs.centroid.y,
        obs.axis_angle + math.pi / 2,
    )
    response = call_service(ros_node, features, request)
    assert response.success and response.features.fingers_cover
    assert response.features.length == pytest.approx(0.022, abs=0.002)
    assert response.features.distance < 0.001
    assert response.features.fingers_clear  # across the ledge: the fingers beside it
    # closing along the 125 mm ledge: the open fingers come down on it
    request.grasp.yaw = obs.axis_angle
    along = call_service(ros_node, features, request)
    assert along.success and not along.features.fingers_cover
    assert not along.features.fingers_clear


def test_bad_images_are_rejected_and_the_node_keeps_running(cell, ros_node):
    observations = []
    ros_node.create_subscription(ObjectObservation, 'vision/observation', observations.append, 10)
    publisher = ros_node.create_publisher(Image, 'hand_camera/image_raw', 5)
    features = ros_node.create_client(ComputeGraspFeatures, 'vision/compute_grasp_features')
    bad = Image(height=480, width=640, encoding='mono16', step=1280, data=bytes(1280 * 480))
    bad.header.stamp.sec = 1  # a stamp no camera_info or pose will have
    publisher.publish(bad)
    obs = observe(ros_node, observations)  # a real image afterwards still works
    assert obs.status in (
        ObjectObservation.STATUS_OK,
        ObjectObservation.STATUS_NO_OBJECT,
        ObjectObservation.STATUS_CUT_BY_BORDER,
    )
    request = ComputeGraspFeatures.Request(max_opening=0.08, use_observation=True)
    request.grasp.yaw = math.nan
    request.observation = obs
    response = call_service(ros_node, features, request)
    assert not response.success and response.message
    empty = ComputeGraspFeatures.Request(max_opening=0.08, use_observation=True)
    assert not call_service(ros_node, features, empty).success
    assert all(code is None for code in cell.exit_codes().values())


def test_the_side_view_of_an_empty_gripper(cell, ros_node):
    views = []
    ros_node.create_subscription(SideView, 'vision/side_view', views.append, 5)
    trigger = ros_node.create_client(Trigger, 'side_camera/trigger')
    for _ in range(3):  # the first image may go out before matching
        assert call_service(ros_node, trigger, Trigger.Request()).success
        if spin_until(ros_node, lambda: views, 5.0):
            break
    assert views and views[-1].header.frame_id == 'table'
    assert not views[-1].object_visible  # nothing hangs below the open fingers
