# A real cell: every node of the default cell but the simulator, on wall time (a real arm
# has no /clock), talking to the arm's, gripper's, wrist sensor's and camera's own drivers.
#   ./cell up src/grasp_bringup/config/cell_real.yaml
#   ros2 launch grasp_bringup cell.launch.py cell:=$(ros2 pkg prefix grasp_bringup)/share/grasp_bringup/config/cell_real.yaml
# What to edit for your cell (docs/real_cell.md): the remappings below, which name your
# drivers' topics (the example: a Franka FR3 with franka_ros2's controllers, a wrist F/T
# sensor through ros2_control's force_torque_sensor_broadcaster and an Intel RealSense on
# the hand), and cell_real_params.yaml (the drivers' action names: ROS 2 Jazzy does not
# remap actions; the arm's URDF, its links and finger joints, where the camera sits).
namespace: ""
use_sim_time: false
nodes:
  - name: cell_monitor
    package: grasp_bringup
    executable: cell_monitor
    parameters: [cell_real_params.yaml]
  - name: grasp_executor
    package: grasp_executor
    executable: grasp_executor
    parameters: [package://grasp_executor/config/grasp_executor.yaml, cell_real_params.yaml]
    remappings:
      hand_camera/camera_info: /camera/camera/color/camera_info
  - name: hand_camera_vision
    package: grasp_vision
    executable: hand_camera_vision
    parameters: [package://grasp_vision/config/hand_camera_vision.yaml, cell_real_params.yaml]
    remappings:
      hand_camera/image_raw: /camera/camera/color/image_raw
      hand_camera/depth/image_raw: /camera/camera/aligned_depth_to_color/image_raw
      hand_camera/camera_info: /camera/camera/color/camera_info
  - name: self_valuation
    package: grasp_learner
    executable: self_valuation
    parameters: [package://grasp_learner/config/self_valuation.yaml]
  - name: orientation_learner
    package: grasp_learner
    executable: orientation_learner
    parameters: [package://grasp_learner/config/learners.yaml]
  - name: position_learner
    package: grasp_learner
    executable: position_learner
    parameters: [package://grasp_learner/config/learners.yaml]
  - name: object_similarity
    package: grasp_similarity
    executable: object_similarity
    parameters: [package://grasp_similarity/config/object_similarity.yaml]
  - name: grasp_supervisor
    package: grasp_learner
    executable: grasp_supervisor
    parameters: [package://grasp_learner/config/grasp_supervisor.yaml, cell_real_params.yaml]
  - name: kamon_learner
    package: grasp_learner
    executable: kamon_learner
    parameters: [package://grasp_learner/config/kamon_learner.yaml]
