<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>grasp_learner</name>
  <version>0.1.0</version>
  <description>The orientation and position learners of Zhang and Roessler: Sarsa with eligibility traces over B-spline Q functions, accumulating trails, and their SQLite store.</description>
  <maintainer email="cell@example.org">Grasp cell developers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>rclpy</exec_depend>
  <exec_depend>grasp_common</exec_depend>
  <exec_depend>grasp_msgs</exec_depend>
  <exec_depend>grasp_vision</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>std_srvs</exec_depend>
  <exec_depend>python3-numpy</exec_depend>

  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
