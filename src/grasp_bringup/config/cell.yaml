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
