<?xml version="1.0" encoding="UTF-8"?>
<policy version="0.2.0">
  <enclaves>
    <enclave path="/cell_0/cell_monitor">
      <profiles>
        <profile ns="/cell_0" node="cell_monitor">
          <topics publish="ALLOW">
            <topic>/cell/heartbeat</topic>
            <topic>/cell_0/cell/status</topic>
            <topic>/parameter_events</topic>
            <topic>/rosout</topic>
          </topics>
          <topics subscribe="ALLOW">
            <topic>/cell/heartbeat</topic>
            <topic>/cell_0/clock</topic>
            <topic>/cell_0/sim/paused</topic>
          </topics>
          <services reply="ALLOW">
            <service>/cell_0/cell_monitor/describe_parameters</service>
            <service>/cell_0/cell_monitor/get_parameter_types</service>
            <service>/cell_0/cell_monitor/get_parameters</service>
            <service>/cell_0/cell_monitor/get_type_description</service>
            <service>/cell_0/cell_monitor/list_parameters</service>
            <service>/cell_0/cell_monitor/set_parameters</service>
            <service>/cell_0/cell_monitor/set_parameters_atomically</service>
            <service>/cell_0/cell_monitor_clock/get_type_description</service>
          </services>
          <services request="ALLOW">
            <service>/cell_0/sim/list_objects</service>
          </services>
        </profile>
      </profiles>
    </enclave>
    <enclave path="/cell_0/grasp_executor">
      <profiles>
        <profile ns="/cell_0" node="grasp_executor">
          <topics publish="ALLOW">
            <topic>/cell/heartbeat</topic>
            <topic>/cell_0/arm_controller/joint_trajectory</topic>
            <topic>/cell_0/grasp_executor/phase</topic>
            <topic>/cell_0/grasp_executor/tool_pose</topic>
            <topic>/cell_0/hand_camera/pose</topic>
            <topic>/parameter_events</topic>
            <topic>/rosout</topic>
          </topics>
          <topics subscribe="ALLOW">
            <topic>/cell_0/clock</topic>
            <topic>/cell_0/force_torque_sensor_broadcaster/wrench</topic>
            <topic>/cell_0/hand_camera/camera_info</topic>
            <topic>/cell_0/joint_states</topic>
            <topic>/cell_0/side_camera/camera_info</topic>
          </topics>
          <services reply="ALLOW">
            <service>/cell_0/grasp_executor/describe_parameters</service>
            <service>/cell_0/grasp_executor/get_parameter_types</service>
            <service>/cell_0/grasp_executor/get_parameters</service>
            <service>/cell_0/grasp_executor/get_type_description</service>
            <service>/cell_0/grasp_executor/list_parameters</service>
            <service>/cell_0/grasp_executor/set_parameters</service>
            <service>/cell_0/grasp_executor/set_parameters_atomically</service>
            <service>/cell_0/grasp_executor_intake/get_type_description</service>
          </services>
          <actions execute="ALLOW">
            <action>/cell_0/execute_grasp</action>
            <action>/cell_0/move_hand_camera</action>
          </actions>
          <actions call="ALLOW">
            <action>/cell_0/arm_controller/follow_joint_trajectory</action>
            <action>/cell_0/gripper_controller/gripper_cmd</action>
          </actions>
        </profile>
      </profiles>
    </enclave>
    <enclave path="/cell_0/grasp_supervisor">
      <profiles>
        <profile ns="/cell_0" node="grasp_supervisor">
          <topics publish="ALLOW">
            <topic>/cell/heartbeat</topic>
            <topic>/parameter_events</topic>
            <topic>/rosout</topic>
          </topics>
          <topics subscribe="ALLOW">
            <topic>/cell_0/grasp_executor/phase</topic>
            <topic>/cell_0/self_valuation/valuation</topic>
            <topic>/cell_0/vision/held_part</topic>
            <topic>/cell_0/vision/observation</topic>
            <topic>/cell_0/vision/side_view</topic>
          </topics>
          <services reply="ALLOW">
            <service>/cell_0/grasp_supervisor/describe_parameters</service>
            <service>/cell_0/grasp_supervisor/get_parameter_types</service>
            <service>/cell_0/grasp_supervisor/get_parameters</service>
            <service>/cell_0/grasp_supervisor/get_type_description</service>
            <service>/cell_0/grasp_supervisor/list_parameters</service>
            <service>/cell_0/grasp_supervisor/set_parameters</service>
            <service>/cell_0/grasp_supervisor/set_parameters_atomically</service>
          </services>
          <services request="ALLOW">
            <service>/cell_0/hand_camera/trigger</service>
            <service>/cell_0/side_camera/trigger</service>
            <service>/cell_0/vision/compute_grasp_features</service>
            <service>/kamon_learner/choose</service>
            <service>/kamon_learner/learn</service>
            <service>/object_similarity/query</service>
            <service>/object_similarity/store</service>
            <service>/orientation_learner/learn</service>
            <service>/orientation_learner/learn_trail</service>
            <service>/orientation_learner/select_action</service>
            <service>/position_learner/create</service>
            <service>/position_learner/learn</service>
            <service>/position_learner/learn_trail</service>
            <service>/position_learner/select_action</service>
          </services>
          <actions execute="ALLOW">
            <action>/cell_0/learn_grasp</action>
          </actions>
          <actions call="ALLOW">
            <action>/cell_0/execute_grasp</action>
            <action>/cell_0/move_hand_camera</action>
          </actions>
        </profile>
      </profiles>
    </enclave>
    <enclave path="/cell_0/hand_camera_vision">
      <profiles>
        <profile ns="/cell_0" node="hand_camera_vision">
          <topics publish="ALLOW">
            <topic>/cell/heartbeat</topic>
            <topic>/cell_0/vision/held_part</topic>
            <topic>/cell_0/vision/observation</topic>
            <topic>/parameter_events</topic>
            <topic>/rosout</topic>
          </topics>
          <topics subscribe="ALLOW">
            <topic>/cell_0/hand_camera/camera_info</topic>
            <topic>/cell_0/hand_camera/depth/image_raw</topic>
            <topic>/cell_0/hand_camera/image_raw</topic>
            <topic>/cell_0/hand_camera/pose</topic>
          </topics>
          <services reply="ALLOW">
            <service>/cell_0/hand_camera_vision/describe_parameters</service>
            <service>/cell_0/hand_camera_vision/get_parameter_types</service>
            <service>/cell_0/hand_camera_vision/get_parameters</service>
            <service>/cell_0/hand_camera_vision/get_type_description</service>
            <service>/cell_0/hand_camera_vision/list_parameters</service>
            <service>/cell_0/hand_camera_vision/set_parameters</service>
            <service>/cell_0/hand_camera_vision/set_parameters_atomically</service>
            <service>/cell_0/vision/compute_grasp_features</service>
          </services>
        </profile>
      </profiles>
    </enclave>
    <enclave path="/cell_0/self_valuation">
      <profiles>
        <profile ns="/cell_0" node="self_valuation">
          <topics publish="ALLOW">
            <topic>/cell/heartbeat</topic>
            <topic>/cell_0/self_valuation/valuation</topic>
            <topic>/parameter_events</topic>
            <topic>/rosout</topic>
          </topics>
          <topics subscribe="ALLOW">
            <topic>/cell_0/force_torque_sensor_broadcaster/wrench</topic>
            <topic>/cell_0/grasp_executor/phase</topic>
            <topic>/cell_0/vision/observation</topic>
          </topics>
          <services reply="ALLOW">
            <service>/cell_0/self_valuation/describe_parameters</service>
            <service>/cell_0/self_valuation/get_parameter_types</service>
            <service>/cell_0/self_valuation/get_parameters</service>
            <service>/cell_0/self_valuation/get_type_description</service>
            <service>/cell_0/self_valuation/list_parameters</service>
            <service>/cell_0/self_valuation/set_parameters</service>
            <service>/cell_0/self_valuation/set_parameters_atomically</service>
            <service>/cell_0/self_valuation_intake/get_type_description</service>
          </services>
        </profile>
      </profiles>
    </enclave>
    <enclave path="/cell_0/side_camera_vision">
      <profiles>
        <profile ns="/cell_0" node="side_camera_vision">
          <topics publish="ALLOW">
            <topic>/cell/heartbeat</topic>
            <topic>/cell_0/vision/side_view</topic>
            <topic>/parameter_events</topic>
            <topic>/rosout</topic>
          </topics>
          <topics subscribe="ALLOW">
            <topic>/cell_0/grasp_executor/tool_pose</topic>
            <topic>/cell_0/side_camera/camera_info</topic>
            <topic>/cell_0/side_camera/depth/image_raw</topic>
          </topics>
          <services reply="ALLOW">
            <service>/cell_0/side_camera_vision/describe_parameters</service>
            <service>/cell_0/side_camera_vision/get_parameter_types</service>
            <service>/cell_0/side_camera_vision/get_parameters</service>
            <service>/cell_0/side_camera_vision/get_type_description</service>
            <service>/cell_0/side_camera_vision/list_parameters</service>
            <service>/cell_0/side_camera_vision/set_parameters</service>
            <service>/cell_0/side_camera_vision/set_parameters_atomically</service>
          </services>
        </profile>
      </profiles>
    </enclave>
    <enclave path="/cell_0/sim">
      <profiles>
        <profile ns="/cell_0" node="sim">
          <topics publish="ALLOW">
            <topic>/cell/heartbeat</topic>
            <topic>/cell_0/clock</topic>
            <topic>/cell_0/force_torque_sensor_broadcaster/wrench</topic>
            <topic>/cell_0/hand_camera/camera_info</topic>
            <topic>/cell_0/hand_camera/depth/image_raw</topic>
            <topic>/cell_0/hand_camera/image_raw</topic>
            <topic>/cell_0/joint_states</topic>
            <topic>/cell_0/side_camera/camera_info</topic>
            <topic>/cell_0/side_camera/depth/image_raw</topic>
            <topic>/cell_0/side_camera/image_raw</topic>
            <topic>/cell_0/sim/paused</topic>
            <topic>/parameter_events</topic>
            <topic>/rosout</topic>
          </topics>
          <topics subscribe="ALLOW">
            <topic>/cell_0/arm_controller/joint_trajectory</topic>
          </topics>
          <services reply="ALLOW">
            <service>/cell_0/hand_camera/trigger</service>
            <service>/cell_0/side_camera/trigger</service>
            <service>/cell_0/sim/describe_parameters</service>
            <service>/cell_0/sim/get_object_state</service>
            <service>/cell_0/sim/get_parameter_types</service>
            <service>/cell_0/sim/get_parameters</service>
            <service>/cell_0/sim/get_type_description</service>
            <service>/cell_0/sim/list_objects</service>
            <service>/cell_0/sim/list_parameters</service>
            <service>/cell_0/sim/remove_object</service>
            <service>/cell_0/sim/reset_object</service>
            <service>/cell_0/sim/set_parameters</service>
            <service>/cell_0/sim/set_parameters_atomically</service>
            <service>/cell_0/sim/spawn_object</service>
          </services>
          <actions execute="ALLOW">
            <action>/cell_0/arm_controller/follow_joint_trajectory</action>
            <action>/cell_0/gripper_controller/gripper_cmd</action>
          </actions>
        </profile>
      </profiles>
    </enclave>
    <enclave path="/cell_1/cell_monitor">
      <profiles>
        <profile ns="/cell_1" node="cell_monitor">
          <topics publish="ALLOW">
            <topic>/cell/heartbeat</topic>
            <topic>/cell_1/cell/status</topic>
            <topic>/parameter_events</topic>
            <topic>/rosout</topic>
          </topics>
          <topics subscribe="ALLOW">
            <topic>/cell/heartbeat</topic>
            <topic>/cell_1/clock</topic>
            <topic>/cell_1/sim/paused</topic>
          </topics>
          <services reply="ALLOW">
            <service>/cell_1/cell_monitor/describe_parameters</service>
            <service>/cell_1/cell_monitor/get_parameter_types</service>
            <service>/cell_1/cell_monitor/get_parameters</service>
            <service>/cell_1/cell_monitor/get_type_description</service>
            <service>/cell_1/cell_monitor/list_parameters</service>
            <service>/cell_1/cell_monitor/set_parameters</service>
            <service>/cell_1/cell_monitor/set_parameters_atomically</service>
            <service>/cell_1/cell_monitor_clock/get_type_description</service>
          </services>
          <services request="ALLOW">
            <service>/cell_1/sim/list_objects</service>
          </services>
        </profile>
      </profiles>
    </enclave>
    <enclave path="/cell_1/grasp_executor">
      <profiles>
        <profile ns="/cell_1" node="grasp_executor">
          <topics publish="ALLOW">
            <topic>/cell/heartbeat</topic>
            <topic>/cell_1/arm_controller/joint_trajectory</topic>
            <topic>/cell_1/grasp_executor/phase</topic>
            <topic>/cell_1/grasp_executor/tool_pose</topic>
            <topic>/cell_1/hand_camera/pose</topic>
            <topic>/parameter_events</topic>
            <topic>/rosout</topic>
          </topics>
          <topics subscribe="ALLOW">
            <topic>/cell_1/clock</topic>
            <topic>/cell_1/force_torque_sensor_broadcaster/wrench</topic>
            <topic>/cell_1/hand_camera/camera_info</topic>
            <topic>/cell_1/joint_states</topic>
            <topic>/cell_1/side_camera/camera_info</topic>
          </topics>
          <services reply="ALLOW">
            <service>/cell_1/grasp_executor/describe_parameters</service>
            <service>/cell_1/grasp_executor/get_parameter_types</service>
            <service>/cell_1/grasp_executor/get_parameters</service>
            <service>/cell_1/grasp_executor/get_type_description</service>
            <service>/cell_1/grasp_executor/list_parameters</service>
            <service>/cell_1/grasp_executor/set_parameters</service>
            <service>/cell_1/grasp_executor/set_parameters_atomically</service>
            <service>/cell_1/grasp_executor_intake/get_type_description</service>
          </services>
          <actions execute="ALLOW">
            <action>/cell_1/execute_grasp</action>
            <action>/cell_1/move_hand_camera</action>
          </actions>
          <actions call="ALLOW">
            <action>/cell_1/arm_controller/follow_joint_trajectory</action>
            <action>/cell_1/gripper_controller/gripper_cmd</action>
          </actions>
        </profile>
      </profiles>
    </enclave>
    <enclave path="/cell_1/grasp_supervisor">
      <profiles>
        <profile ns="/cell_1" node="grasp_supervisor">
          <topics publish="ALLOW">
            <topic>/cell/heartbeat</topic>
            <topic>/parameter_events</topic>
            <topic>/rosout</topic>
          </topics>
          <topics subscribe="ALLOW">
            <topic>/cell_1/grasp_executor/phase</topic>
            <topic>/cell_1/self_valuation/valuation</topic>
            <topic>/cell_1/vision/held_part</topic>
            <topic>/cell_1/vision/observation</topic>
            <topic>/cell_1/vision/side_view</topic>
          </topics>
          <services reply="ALLOW">
            <service>/cell_1/grasp_supervisor/describe_parameters</service>
            <service>/cell_1/grasp_supervisor/get_parameter_types</service>
            <service>/cell_1/grasp_supervisor/get_parameters</service>
            <service>/cell_1/grasp_supervisor/get_type_description</service>
            <service>/cell_1/grasp_supervisor/list_parameters</service>
            <service>/cell_1/grasp_supervisor/set_parameters</service>
            <service>/cell_1/grasp_supervisor/set_parameters_atomically</service>
          </services>
          <services request="ALLOW">
            <service>/cell_1/hand_camera/trigger</service>
            <service>/cell_1/side_camera/trigger</service>
            <service>/cell_1/vision/compute_grasp_features</service>
            <service>/kamon_learner/choose</service>
            <service>/kamon_learner/learn</service>
            <service>/object_similarity/query</service>
            <service>/object_similarity/store</service>
            <service>/orientation_learner/learn</service>
            <service>/orientation_learner/learn_trail</service>
            <service>/orientation_learner/select_action</service>
            <service>/position_learner/create</service>
            <service>/position_learner/learn</service>
            <service>/position_learner/learn_trail</service>
            <service>/position_learner/select_action</service>
          </services>
          <actions execute="ALLOW">
            <action>/cell_1/learn_grasp</action>
          </actions>
          <actions call="ALLOW">
            <action>/cell_1/execute_grasp</action>
            <action>/cell_1/move_hand_camera</action>
          </actions>
        </profile>
      </profiles>
    </enclave>
    <enclave path="/cell_1/hand_camera_vision">
      <profiles>
        <profile ns="/cell_1" node="hand_camera_vision">
          <topics publish="ALLOW">
            <topic>/cell/heartbeat</topic>
            <topic>/cell_1/vision/held_part</topic>
            <topic>/cell_1/vision/observation</topic>
            <topic>/parameter_events</topic>
            <topic>/rosout</topic>
          </topics>
          <topics subscribe="ALLOW">
            <topic>/cell_1/hand_camera/camera_info</topic>
            <topic>/cell_1/hand_camera/depth/image_raw</topic>
            <topic>/cell_1/hand_camera/image_raw</topic>
            <topic>/cell_1/hand_camera/pose</topic>
          </topics>
          <services reply="ALLOW">
            <service>/cell_1/hand_camera_vision/describe_parameters</service>
            <service>/cell_1/hand_camera_vision/get_parameter_types</service>
            <service>/cell_1/hand_camera_vision/get_parameters</service>
            <service>/cell_1/hand_camera_vision/get_type_description</service>
            <service>/cell_1/hand_camera_vision/list_parameters</service>
            <service>/cell_1/hand_camera_vision/set_parameters</service>
            <service>/cell_1/hand_camera_vision/set_parameters_atomically</service>
            <service>/cell_1/vision/compute_grasp_features</service>
          </services>
        </profile>
      </profiles>
    </enclave>
    <enclave path="/cell_1/self_valuation">
      <profiles>
        <profile ns="/cell_1" node="self_valuation">
          <topics publish="ALLOW">
            <topic>/cell/heartbeat</topic>
            <topic>/cell_1/self_valuation/valuation</topic>
            <topic>/parameter_events</topic>
            <topic>/rosout</topic>
          </topics>
          <topics subscribe="ALLOW">
            <topic>/cell_1/force_torque_sensor_broadcaster/wrench</topic>
            <topic>/cell_1/grasp_executor/phase</topic>
            <topic>/cell_1/vision/observation</topic>
          </topics>
          <services reply="ALLOW">
            <service>/cell_1/self_valuation/describe_parameters</service>
            <service>/cell_1/self_valuation/get_parameter_types</service>
            <service>/cell_1/self_valuation/get_parameters</service>
            <service>/cell_1/self_valuation/get_type_description</service>
            <service>/cell_1/self_valuation/list_parameters</service>
            <service>/cell_1/self_valuation/set_parameters</service>
            <service>/cell_1/self_valuation/set_parameters_atomically</service>
            <service>/cell_1/self_valuation_intake/get_type_description</service>
          </services>
        </profile>
      </profiles>
    </enclave>
    <enclave path="/cell_1/side_camera_vision">
      <profiles>
        <profile ns="/cell_1" node="side_camera_vision">
          <topics publish="ALLOW">
            <topic>/cell/heartbeat</topic>
            <topic>/cell_1/vision/side_view</topic>
            <topic>/parameter_events</topic>
            <topic>/rosout</topic>
          </topics>
          <topics subscribe="ALLOW">
            <topic>/cell_1/grasp_executor/tool_pose</topic>
            <topic>/cell_1/side_camera/camera_info</topic>
            <topic>/cell_1/side_camera/depth/image_raw</topic>
          </topics>
          <services reply="ALLOW">
            <service>/cell_1/side_camera_vision/describe_parameters</service>
            <service>/cell_1/side_camera_vision/get_parameter_types</service>
            <service>/cell_1/side_camera_vision/get_parameters</service>
            <service>/cell_1/side_camera_vision/get_type_description</service>
            <service>/cell_1/side_camera_vision/list_parameters</service>
            <service>/cell_1/side_camera_vision/set_parameters</service>
            <service>/cell_1/side_camera_vision/set_parameters_atomically</service>
          </services>
        </profile>
      </profiles>
    </enclave>
    <enclave path="/cell_1/sim">
      <profiles>
        <profile ns="/cell_1" node="sim">
          <topics publish="ALLOW">
            <topic>/cell/heartbeat</topic>
            <topic>/cell_1/clock</topic>
            <topic>/cell_1/force_torque_sensor_broadcaster/wrench</topic>
            <topic>/cell_1/hand_camera/camera_info</topic>
            <topic>/cell_1/hand_camera/depth/image_raw</topic>
            <topic>/cell_1/hand_camera/image_raw</topic>
            <topic>/cell_1/joint_states</topic>
            <topic>/cell_1/side_camera/camera_info</topic>
            <topic>/cell_1/side_camera/depth/image_raw</topic>
            <topic>/cell_1/side_camera/image_raw</topic>
            <topic>/cell_1/sim/paused</topic>
            <topic>/parameter_events</topic>
            <topic>/rosout</topic>
          </topics>
          <topics subscribe="ALLOW">
            <topic>/cell_1/arm_controller/joint_trajectory</topic>
          </topics>
          <services reply="ALLOW">
            <service>/cell_1/hand_camera/trigger</service>
            <service>/cell_1/side_camera/trigger</service>
            <service>/cell_1/sim/describe_parameters</service>
            <service>/cell_1/sim/get_object_state</service>
            <service>/cell_1/sim/get_parameter_types</service>
            <service>/cell_1/sim/get_parameters</service>
            <service>/cell_1/sim/get_type_description</service>
            <service>/cell_1/sim/list_objects</service>
            <service>/cell_1/sim/list_parameters</service>
            <service>/cell_1/sim/remove_object</service>
            <service>/cell_1/sim/reset_object</service>
            <service>/cell_1/sim/set_parameters</service>
            <service>/cell_1/sim/set_parameters_atomically</service>
            <service>/cell_1/sim/spawn_object</service>
          </services>
          <actions execute="ALLOW">
            <action>/cell_1/arm_controller/follow_joint_trajectory</action>
            <action>/cell_1/gripper_controller/gripper_cmd</action>
          </actions>
        </profile>
      </profiles>
    </enclave>
    <enclave path="/kamon_learner">
      <profiles>
        <profile ns="/" node="kamon_learner">
          <topics publish="ALLOW">
            <topic>/cell/heartbeat</topic>
            <topic>/parameter_events</topic>
            <topic>/rosout</topic>
          </topics>
          <services reply="ALLOW">
            <service>/kamon_learner/choose</service>
            <service>/kamon_learner/describe_parameters</service>
            <service>/kamon_learner/get_parameter_types</service>
            <service>/kamon_learner/get_parameters</service>
            <service>/kamon_learner/get_type_description</service>
            <service>/kamon_learner/learn</service>
            <service>/kamon_learner/list_parameters</service>
            <service>/kamon_learner/set_parameters</service>
            <service>/kamon_learner/set_parameters_atomically</service>
          </services>
        </profile>
      </profiles>
    </enclave>
    <enclave path="/object_similarity">
      <profiles>
        <profile ns="/" node="object_similarity">
          <topics publish="ALLOW">
            <topic>/cell/heartbeat</topic>
            <topic>/parameter_events</topic>
            <topic>/rosout</topic>
          </topics>
          <services reply="ALLOW">
            <service>/object_similarity/describe_parameters</service>
            <service>/object_similarity/get_parameter_types</service>
            <service>/object_similarity/get_parameters</service>
            <service>/object_similarity/get_type_description</service>
            <service>/object_similarity/list_parameters</service>
            <service>/object_similarity/query</service>
            <service>/object_similarity/set_parameters</service>
            <service>/object_similarity/set_parameters_atomically</service>
            <service>/object_similarity/store</service>
          </services>
        </profile>
      </profiles>
    </enclave>
    <enclave path="/operator">
      <profiles>
        <profile ns="/" node="operator">
          <topics subscribe="ALLOW">
            <topic>/cell_0/cell/status</topic>
            <topic>/cell_1/cell/status</topic>
          </topics>
          <services request="ALLOW">
            <service>/cell_0/sim/get_object_state</service>
            <service>/cell_0/sim/remove_object</service>
            <service>/cell_0/sim/spawn_object</service>
            <service>/cell_1/sim/get_object_state</service>
            <service>/cell_1/sim/remove_object</service>
            <service>/cell_1/sim/spawn_object</service>
          </services>
          <actions call="ALLOW">
            <action>/cell_0/learn_grasp</action>
            <action>/cell_1/learn_grasp</action>
          </actions>
        </profile>
      </profiles>
    </enclave>
    <enclave path="/orientation_learner">
      <profiles>
        <profile ns="/" node="orientation_learner">
          <topics publish="ALLOW">
            <topic>/cell/heartbeat</topic>
            <topic>/parameter_events</topic>
            <topic>/rosout</topic>
          </topics>
          <services reply="ALLOW">
            <service>/orientation_learner/describe_parameters</service>
            <service>/orientation_learner/get_parameter_types</service>
            <service>/orientation_learner/get_parameters</service>
            <service>/orientation_learner/get_type_description</service>
            <service>/orientation_learner/learn</service>
            <service>/orientation_learner/learn_trail</service>
            <service>/orientation_learner/list_parameters</service>
            <service>/orientation_learner/select_action</service>
            <service>/orientation_learner/set_parameters</service>
            <service>/orientation_learner/set_parameters_atomically</service>
          </services>
        </profile>
      </profiles>
    </enclave>
    <enclave path="/position_learner">
      <profiles>
        <profile ns="/" node="position_learner">
          <topics publish="ALLOW">
            <topic>/cell/heartbeat</topic>
            <topic>/parameter_events</topic>
            <topic>/rosout</topic>
          </topics>
          <services reply="ALLOW">
            <service>/position_learner/create</service>
            <service>/position_learner/describe_parameters</service>
            <service>/position_learner/get_parameter_types</service>
            <service>/position_learner/get_parameters</service>
            <service>/position_learner/get_type_description</service>
            <service>/position_learner/learn</service>
            <service>/position_learner/learn_trail</service>
            <service>/position_learner/list_parameters</service>
            <service>/position_learner/select_action</service>
            <service>/position_learner/set_parameters</service>
            <service>/position_learner/set_parameters_atomically</service>
          </services>
        </profile>
      </profiles>
    </enclave>
  </enclaves>
</policy>
