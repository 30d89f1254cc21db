# The default cell: what `./cell up` and `./cell learn` start.
# use_sim_time: true for the nodes that read the clock (the executor's waits, timeouts
# and phase stamps); the others never read it (the monitor reports on wall
# time and watches /clock itself) and run on wall time, so that they do not take every
# /clock message (about 300 us of CPU each in rclpy; tests/test_cell_clock.py keeps this
# list true to the code).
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
    use_sim_time: false          # reports on wall time; subscribes to /clock itself
  - name: grasp_executor
    package: grasp_executor
    executable: grasp_executor
    parameters: [package://grasp_executor/config/grasp_executor.yaml]
  - name: hand_camera_vision
    package: grasp_vision
    executable: hand_camera_vision
    parameters: [package://grasp_vision/config/hand_camera_vision.yaml]
    use_sim_time: false          # never reads the clock
  - name: self_valuation
    package: grasp_learner
    executable: self_valuation
    parameters: [package://grasp_learner/config/self_valuation.yaml]
    use_sim_time: false          # never reads the clock (stamps with its data's stamps)
  - name: orientation_learner
    package: grasp_learner
    executable: orientation_learner
    parameters: [package://grasp_learner/config/learners.yaml]
    use_sim_time: false          # never reads the clock
  - name: position_learner
    package: grasp_learner
    executable: position_learner
    parameters: [package://grasp_learner/config/learners.yaml]
    use_sim_time: false          # never reads the clock
  - name: object_similarity
    package: grasp_similarity
    executable: object_similarity
    parameters: [package://grasp_similarity/config/object_similarity.yaml]
    use_sim_time: false          # never reads the clock
  - name: grasp_supervisor
    package: grasp_learner
    executable: grasp_supervisor
    parameters: [package://grasp_learner/config/grasp_supervisor.yaml]
    use_sim_time: false          # never reads the clock
  - name: side_camera_vision
    package: grasp_vision
    executable: side_camera_vision
    parameters: [package://grasp_vision/config/side_camera_vision.yaml]
    use_sim_time: false          # never reads the clock
  - name: kamon_learner
    package: grasp_learner
    executable: kamon_learner
    parameters: [package://grasp_learner/config/kamon_learner.yaml]
    use_sim_time: false          # never reads the clock
