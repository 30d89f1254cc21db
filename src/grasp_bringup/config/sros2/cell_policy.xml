<?xml version="1.0" encoding="UTF-8"?>
<policy version="0.2.0">
  <enclaves>
    <enclave path="/cell_monitor">
      <profiles>
        <profile ns="/" node="cell_monitor">
          <topics publish="ALLOW">
            <topic>/cell/heartbeat</topic>
            <topic>/cell/status</topic>
            <topic>/parameter_events</topic>
            <topic>/rosout</topic>
          </topics>
          <topics subscribe="ALLOW">
            <topic>/cell/heartbeat</topic>
            <topic>/clock</topic>
            <topic>/sim/paused</topic>
          </topics>
          <services reply="ALLOW">
            <service>/cell_monitor/describe_parameters</service>
            <service>/cell_monitor/get_parameter_types</service>
            <service>/cell_monitor/get_parameters</service>
            <service>/cell_monitor/get_type_description</service>
            <service>/cell_monitor/list_parameters</service>
            <service>/cell_monitor/set_parameters</service>
            <service>/cell_monitor/set_parameters_atomically</service>
            <service>/cell_monitor_clock/get_type_description</service>
          </services>
          <services request="ALLOW">
            <service>/sim/list_objects</service>
          </services>
        </profile>
      </profiles>
    </enclave>
    <enclave path="/grasp_executor">
      <profiles>
        <profile ns="/" node="grasp_executor">
          <topics publish="ALLOW">
            <topic>/arm_controller/joint_trajectory</topic>
            <topic>/cell/heartbeat</topic>
            <topic>/grasp_executor/phase</topic>
            <topic>/grasp_executor/tool_pose</topic>
            <topic>/hand_camera/pose</topic>
            <topic>/parameter_events</topic>
            <topic>/rosout</topic>
          </topics>
          <topics subscribe="ALLOW">
            <topic>/clock</topic>
            <topic>/force_torque_sensor_broadcaster/wrench</topic>
            <topic>/hand_camera/camera_info</topic>
            <topic>/joint_states</topic>
            <topic>/side_camera/camera_info</topic>
          </topics>
          <services reply="ALLOW">
            <service>/grasp_executor/describe_parameters</service>
            <service>/grasp_executor/get_parameter_types</service>
            <service>/grasp_executor/get_parameters</service>
            <service>/grasp_executor/get_type_description</service>
            <service>/grasp_executor/list_parameters</service>
            <service>/grasp_executor/set_parameters</service>
            <service>/grasp_executor/set_parameters_atomically</service>
            <service>/grasp_executor_intake/get_type_description</service>
          </services>
          <actions execute="ALLOW">
            <action>/execute_grasp</action>
            <action>/move_hand_camera</action>
          </actions>
          <actions call="ALLOW">
            <action>/arm_controller/follow_joint_trajectory</action>
            <action>/gripper_controller/gripper_cmd</action>
          </actions>
        </profile>
      </profiles>
    </enclave>
    <enclave path="/grasp_supervisor">
      <profiles>
        <profile ns="/" node="grasp_supervisor">
          <topics publish="ALLOW">
            <topic>/cell/heartbeat</topic>
            <topic>/parameter_events</topic>
            <topic>/rosout</topic>
          </topics>
          <topics subscribe="ALLOW">
            <topic>/grasp_executor/phase</topic>
            <topic>/self_valuation/valuation</topic>
            <topic>/vision/held_part</topic>
            <topic>/vision/observation</topic>
            <topic>/vision/side_view</topic>
          </topics>
          <services reply="ALLOW">
            <service>/grasp_supervisor/describe_parameters</service>
            <service>/grasp_supervisor/get_parameter_types</service>
            <service>/grasp_supervisor/get_parameters</service>
            <service>/grasp_supervisor/get_type_description</service>
            <service>/grasp_supervisor/list_parameters</service>
            <service>/grasp_supervisor/set_parameters</service>
            <service>/grasp_supervisor/set_parameters_atomically</service>
          </services>
          <services request="ALLOW">
            <service>/hand_camera/trigger</service>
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
            <service>/side_camera/trigger</service>
            <service>/vision/compute_grasp_features</service>
          </services>
          <actions execute="ALLOW">
            <action>/learn_grasp</action>
          </actions>
          <actions call="ALLOW">
            <action>/execute_grasp</action>
            <action>/move_hand_camera</action>
          </actions>
        </profile>
      </profiles>
    </enclave>
    <enclave path="/hand_camera_vision">
      <profiles>
        <profile ns="/" node="hand_camera_vision">
          <topics publish="ALLOW">
            <topic>/cell/heartbeat</topic>
            <topic>/parameter_events</topic>
            <topic>/rosout</topic>
            <topic>/vision/held_part</topic>
            <topic>/vision/observation</topic>
          </topics>
          <topics subscribe="ALLOW">
            <topic>/hand_camera/camera_info</topic>
            <topic>/hand_camera/depth/image_raw</topic>
            <topic>/hand_camera/image_raw</topic>
            <topic>/hand_camera/pose</topic>
          </topics>
          <services reply="ALLOW">
            <service>/hand_camera_vision/describe_parameters</service>
            <service>/hand_camera_vision/get_parameter_types</service>
            <service>/hand_camera_vision/get_parameters</service>
            <service>/hand_camera_vision/get_type_description</service>
            <service>/hand_camera_vision/list_parameters</service>
            <service>/hand_camera_vision/set_parameters</service>
            <service>/hand_camera_vision/set_parameters_atomically</service>
            <service>/vision/compute_grasp_features</service>
          </services>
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
            <topic>/cell/status</topic>
          </topics>
          <services request="ALLOW">
            <service>/sim/get_object_state</service>
            <service>/sim/remove_object</service>
            <service>/sim/spawn_object</service>
          </services>
          <actions call="ALLOW">
            <action>/learn_grasp</action>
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
    <enclave path="/self_valuation">
      <profiles>
        <profile ns="/" node="self_valuation">
          <topics publish="ALLOW">
            <topic>/cell/heartbeat</topic>
            <topic>/parameter_events</topic>
            <topic>/rosout</topic>
            <topic>/self_valuation/valuation</topic>
          </topics>
          <topics subscribe="ALLOW">
            <topic>/force_torque_sensor_broadcaster/wrench</topic>
            <topic>/grasp_executor/phase</topic>
            <topic>/vision/observation</topic>
          </topics>
          <services reply="ALLOW">
            <service>/self_valuation/describe_parameters</service>
            <service>/self_valuation/get_parameter_types</service>
            <service>/self_valuation/get_parameters</service>
            <service>/self_valuation/get_type_description</service>
            <service>/self_valuation/list_parameters</service>
            <service>/self_valuation/set_parameters</service>
            <service>/self_valuation/set_parameters_atomically</service>
            <service>/self_valuation_intake/get_type_description</service>
          </services>
        </profile>
      </profiles>
    </enclave>
    <enclave path="/side_camera_vision">
      <profiles>
        <profile ns="/" node="side_camera_vision">
          <topics publish="ALLOW">
            <topic>/cell/heartbeat</topic>
            <topic>/parameter_events</topic>
            <topic>/rosout</topic>
            <topic>/vision/side_view</topic>
          </topics>
          <topics subscribe="ALLOW">
            <topic>/grasp_executor/tool_pose</topic>
            <topic>/side_camera/camera_info</topic>
            <topic>/side_camera/depth/image_raw</topic>
          </topics>
          <services reply="ALLOW">
            <service>/side_camera_vision/describe_parameters</service>
            <service>/side_camera_vision/get_parameter_types</service>
            <service>/side_camera_vision/get_parameters</service>
            <service>/side_camera_vision/get_type_description</service>
            <service>/side_camera_vision/list_parameters</service>
            <service>/side_camera_vision/set_parameters</service>
            <service>/side_camera_vision/set_parameters_atomically</service>
          </services>
        </profile>
      </profiles>
    </enclave>
    <enclave path="/sim">
      <profiles>
        <profile ns="/" node="sim">
          <topics publish="ALLOW">
            <topic>/cell/heartbeat</topic>
            <topic>/clock</topic>
            <topic>/force_torque_sensor_broadcaster/wrench</topic>
            <topic>/hand_camera/camera_info</topic>
            <topic>/hand_camera/depth/image_raw</topic>
            <topic>/hand_camera/image_raw</topic>
            <topic>/joint_states</topic>
            <topic>/parameter_events</topic>
            <topic>/rosout</topic>
            <topic>/side_camera/camera_info</topic>
            <topic>/side_camera/depth/image_raw</topic>
            <topic>/side_camera/image_raw</topic>
            <topic>/sim/paused</topic>
          </topics>
          <topics subscribe="ALLOW">
            <topic>/arm_controller/joint_trajectory</topic>
          </topics>
          <services reply="ALLOW">
            <service>/hand_camera/trigger</service>
            <service>/side_camera/trigger</service>
            <service>/sim/describe_parameters</service>
            <service>/sim/get_object_state</service>
            <service>/sim/get_parameter_types</service>
            <service>/sim/get_parameters</service>
            <service>/sim/get_type_description</service>
            <service>/sim/list_objects</service>
            <service>/sim/list_parameters</service>
            <service>/sim/remove_object</service>
            <service>/sim/reset_object</service>
            <service>/sim/set_parameters</service>
            <service>/sim/set_parameters_atomically</service>
            <service>/sim/spawn_object</service>
          </services>
          <actions execute="ALLOW">
            <action>/arm_controller/follow_joint_trajectory</action>
            <action>/gripper_controller/gripper_cmd</action>
          </actions>
        </profile>
      </profiles>
    </enclave>
  </enclaves>
</policy>
