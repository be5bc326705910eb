<?xml version="1.0"?>
<!-- Two joints of an Amtec PowerCube arm as a planar (horizontal, SCARA-like) arm.
     Link 1: PR110-class module + 0.35 m aluminium tube, 2.0 kg; link 2: PR070-class module +
     0.30 m tube + pen, 1.2 kg. Inertias are slender rods about the centre of mass; pybullet
     ignores them (loaded without URDF_USE_INERTIA_FROM_FILE and with no collision shapes, the
     links are simulated as point masses at their centres of mass; see the README, issue 15).
     Hard limits are wider than the commanded joint range (see PowerCubeArmWorld).
     Joint velocity motors are switched off by the world; it drives the joints by torque. -->
<robot name="powercube_2dof">
  <link name="base">
    <inertial>
      <origin xyz="0 0 0.1"/>
      <mass value="5.0"/>
      <inertia ixx="0.03" ixy="0" ixz="0" iyy="0.03" iyz="0" izz="0.02"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.1"/>
      <geometry><cylinder radius="0.07" length="0.2"/></geometry>
    </visual>
  </link>
  <joint name="q1" type="revolute">
    <parent link="base"/>
    <child link="link1"/>
    <origin xyz="0 0 0.2"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.9" upper="2.9" effort="40.0" velocity="2.0"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <link name="link1">
    <inertial>
      <origin xyz="0.16 0 0.05"/>
      <mass value="2.0"/>
      <inertia ixx="0.0016" ixy="0" ixz="0" iyy="0.0213" iyz="0" izz="0.0213"/>
    </inertial>
    <visual>
      <origin xyz="0.175 0 0.05" rpy="0 1.5708 0"/>
      <geometry><cylinder radius="0.04" length="0.35"/></geometry>
    </visual>
  </link>
  <joint name="q2" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0.35 0 0.1"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.7" upper="2.7" effort="20.0" velocity="2.0"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <link name="link2">
    <inertial>
      <origin xyz="0.14 0 0"/>
      <mass value="1.2"/>
      <inertia ixx="0.0008" ixy="0" ixz="0" iyy="0.0094" iyz="0" izz="0.0094"/>
    </inertial>
    <visual>
      <origin xyz="0.15 0 0" rpy="0 1.5708 0"/>
      <geometry><cylinder radius="0.03" length="0.30"/></geometry>
    </visual>
  </link>
  <joint name="pen_mount" type="fixed">
    <parent link="link2"/>
    <child link="pen"/>
    <origin xyz="0.30 0 0"/>
  </joint>
  <link name="pen">
    <inertial>
      <mass value="0.05"/>
      <inertia ixx="1e-5" ixy="0" ixz="0" iyy="1e-5" iyz="0" izz="1e-5"/>
    </inertial>
  </link>
</robot>
