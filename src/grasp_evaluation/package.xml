<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>grasp_evaluation</name>
  <version>0.1.0</version>
  <description>The cell's modules in one process on the simulator (no DDS), and the held-out evaluation of every strategy (./cell eval). Needs grasp_sim: a real cell does not install it.</description>
  <maintainer email="cell@example.org">Grasp cell developers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>ament_index_python</exec_depend>
  <exec_depend>grasp_bringup</exec_depend>
  <exec_depend>grasp_common</exec_depend>
  <exec_depend>grasp_executor</exec_depend>
  <exec_depend>grasp_learner</exec_depend>
  <exec_depend>grasp_sim</exec_depend>
  <exec_depend>grasp_similarity</exec_depend>
  <exec_depend>grasp_vision</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-scipy</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>

  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
