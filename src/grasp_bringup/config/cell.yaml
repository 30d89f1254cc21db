# The default cell: what `./cell up` and `./cell learn` start.
namespace: ""
use_sim_time: true
nodes:
  - name: sim
    package: grasp_sim
    executable: sim_node
    parameters: [package://grasp_sim/config/sim.yaml]
    use_sim_time: false          # the simulator is the clock
  - name: cell_monitor
    package: grasp_bringup
    executable: cell_monitor
    parameters: [cell_monitor.yaml]
  - name: grasp_executor
    package: grasp_sim
    executable: grasp_executor
    parameters: [package://grasp_sim/config/grasp_executor.yaml]
  - name: hand_camera_vision
    package: grasp_vision
    executable: hand_camera_vision
    parameters: [package://grasp_vision/config/hand_camera_vision.yaml]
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
    parameters: [package://grasp_learner/config/grasp_supervisor.yaml]
  - name: side_camera_vision
    package: grasp_vision
    executable: side_camera_vision
    parameters: [package://grasp_vision/config/side_camera_vision.yaml]
  - name: kamon_learner
    package: grasp_learner
    executable: kamon_learner
    parameters: [package://grasp_learner/config/kamon_learner.yaml]
