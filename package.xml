<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>gacc_ros</name>
  <version>0.1.0</version>
  <description>Evolving behavioural specialisation in ROS 2 robot teams: CONE, MESP and CCGA on the gathering and collective construction (GACC) task, with world, controller and evolution-manager nodes.</description>
  <maintainer email="gacc-ros@example.org">gacc_ros developers</maintainer>
  <license>Apache-2.0</license>

  <!-- ROS packages -->
  <depend>gacc_msgs</depend>
  <depend>std_msgs</depend>
  <depend>builtin_interfaces</depend>
  <depend>rosgraph_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>visualization_msgs</depend>
  <exec_depend>rclpy</exec_depend>
  <exec_depend>ament_index_python</exec_depend>

  <!-- Python packages (rosdep keys; *-pip keys install from the package registry).
       setup.py's install_requires lists the same ones by their pip names. -->
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-numba</exec_depend>
  <exec_depend>python3-scipy</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>python3-pymunk-pip</exec_depend>
  <exec_depend>python3-mcap-pip</exec_depend>

  <test_depend>python3-pytest</test_depend>
  <test_depend>python3-catkin-pkg-modules</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
