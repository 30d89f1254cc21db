<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>grasp_similarity</name>
  <version>0.1.0</version>
  <description>Zhang and Roessler's generalization to new objects: medial-axis tree distances (Zhang-Shasha edit distance, Jiang-Wang-Zhang alignment), the library of learned objects and the A/B/C decision.</description>
  <maintainer email="cell@example.org">Grasp cell developers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>rclpy</exec_depend>
  <exec_depend>grasp_common</exec_depend>
  <exec_depend>grasp_msgs</exec_depend>
  <exec_depend>grasp_vision</exec_depend>
  <exec_depend>python3-numpy</exec_depend>

  <test_depend>python3-pytest</test_depend>
  <test_depend>grasp_learner</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
