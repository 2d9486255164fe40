<?xml version="1.0"?>
<!-- Tangent: KUKA LBR iiwa 14 R820, kinematics from KUKA's published parameters (d1 = 0.36,
     d3 = 0.42, d5 = 0.4, d7 = 0.126 m, split at the link frames the usual descriptions use) and the
     published limits; written for this project. Collision meshes are capsules made by
     `tangent robot simplify` (data/robots/README.md). -->
<robot name="iiwa14" xmlns:drake="http://drake.mit.edu">
  <link name="base"/>
  <link name="iiwa_link_0">
    <collision>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <geometry><mesh filename="meshes/iiwa_link_0.obj"/></geometry>
    </collision>
  </link>
  <joint name="iiwa_base_joint" type="fixed">
    <parent link="base"/>
    <child link="iiwa_link_0"/>
    <origin rpy="0 0 0" xyz="0 0 0"/>
  </joint>
  <link name="iiwa_link_1">
    <collision>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <geometry><mesh filename="meshes/iiwa_link_1.obj"/></geometry>
    </collision>
  </link>
  <joint name="iiwa_joint_1" type="revolute">
    <parent link="iiwa_link_0"/>
    <child link="iiwa_link_1"/>
    <origin rpy="0 0 0" xyz="0 0 0.1575"/>
    <axis xyz="0 0 1"/>
    <limit drake:acceleration="8.57" effort="300" lower="-2.96705972839" upper="2.96705972839" velocity="1.4835298641951802"/>
  </joint>
  <link name="iiwa_link_2">
    <collision>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <geometry><mesh filename="meshes/iiwa_link_2.obj"/></geometry>
    </collision>
  </link>
  <joint name="iiwa_joint_2" type="revolute">
    <parent link="iiwa_link_1"/>
    <child link="iiwa_link_2"/>
    <origin rpy="1.5707963267948966 0 3.141592653589793" xyz="0 0 0.2025"/>
    <axis xyz="0 0 1"/>
    <limit drake:acceleration="8.57" effort="300" lower="-2.09439510239" upper="2.09439510239" velocity="1.4835298641951802"/>
  </joint>
  <link name="iiwa_link_3">
    <collision>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <geometry><mesh filename="meshes/iiwa_link_3.obj"/></geometry>
    </collision>
  </link>
  <joint name="iiwa_joint_3" type="revolute">
    <parent link="iiwa_link_2"/>
    <child link="iiwa_link_3"/>
    <origin rpy="1.5707963267948966 0 3.141592653589793" xyz="0 0.2045 0"/>
    <axis xyz="0 0 1"/>
    <limit drake:acceleration="8.74" effort="300" lower="-2.96705972839" upper="2.96705972839" velocity="1.7453292519943295"/>
  </joint>
  <link name="iiwa_link_4">
    <collision>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <geometry><mesh filename="meshes/iiwa_link_4.obj"/></geometry>
    </collision>
  </link>
  <joint name="iiwa_joint_4" type="revolute">
    <parent link="iiwa_link_3"/>
    <child link="iiwa_link_4"/>
    <origin rpy="1.5707963267948966 0 0" xyz="0 0 0.2155"/>
    <axis xyz="0 0 1"/>
    <limit drake:acceleration="11.36" effort="300" lower="-2.09439510239" upper="2.09439510239" velocity="1.3089969389957472"/>
  </joint>
  <link name="iiwa_link_5">
    <collision>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <geometry><mesh filename="meshes/iiwa_link_5.obj"/></geometry>
    </collision>
  </link>
  <joint name="iiwa_joint_5" type="revolute">
    <parent link="iiwa_link_4"/>
    <child link="iiwa_link_5"/>
    <origin rpy="-1.5707963267948966 3.141592653589793 0" xyz="0 0.1845 0"/>
    <axis xyz="0 0 1"/>
    <limit drake:acceleration="12.23" effort="300" lower="-2.96705972839" upper="2.96705972839" velocity="2.2689280275926285"/>
  </joint>
  <link name="iiwa_link_6">
    <collision>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <geometry><mesh filename="meshes/iiwa_link_6.obj"/></geometry>
    </collision>
  </link>
  <joint name="iiwa_joint_6" type="revolute">
    <parent link="iiwa_link_5"/>
    <child link="iiwa_link_6"/>
    <origin rpy="1.5707963267948966 0 0" xyz="0 0 0.2155"/>
    <axis xyz="0 0 1"/>
    <limit drake:acceleration="15.72" effort="300" lower="-2.09439510239" upper="2.09439510239" velocity="2.356194490192345"/>
  </joint>
  <link name="iiwa_link_7">
    <collision>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <geometry><mesh filename="meshes/iiwa_link_7.obj"/></geometry>
    </collision>
  </link>
  <joint name="iiwa_joint_7" type="revolute">
    <parent link="iiwa_link_6"/>
    <child link="iiwa_link_7"/>
    <origin rpy="-1.5707963267948966 3.141592653589793 0" xyz="0 0.081 0"/>
    <axis xyz="0 0 1"/>
    <limit drake:acceleration="15.72" effort="300" lower="-3.05432619099" upper="3.05432619099" velocity="2.356194490192345"/>
  </joint>
  <link name="iiwa_link_ee"/>
  <joint name="tool0_joint" type="fixed">
    <parent link="iiwa_link_7"/>
    <child link="iiwa_link_ee"/>
    <origin rpy="0 -1.5707963267948966 0" xyz="0 0 0.045"/>
  </joint>
</robot>
