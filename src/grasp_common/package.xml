<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>grasp_common</name>
  <version>0.1.0</version>
  <description>What every node of the cell shares: parameter declarations from one table, the node main (spin, signals, clean shutdown), and the store (SQLite or PostgreSQL).</description>
  <maintainer email="cell@example.org">Grasp cell developers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>rclpy</exec_depend>
  <exec_depend>rcl_interfaces</exec_depend>
  <exec_depend>grasp_msgs</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-psycopg</exec_depend>

  <test_depend>python3-pytest</test_depend>
  <exec_depend>rosgraph_msgs</exec_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
