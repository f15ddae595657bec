<?xml version="1.0"?>
<!-- ABB YuMi (IRB 14000), written for rdsl by robots/yumi/make_urdf.py from the
     published kinematics (kth-ros-pkg/yumi, BSD-2-Clause). Simple shapes. -->
<robot name="yumi">
  <material name="yumi_grey"><color rgba="0.82 0.82 0.84 1"/></material>
  <material name="yumi_dark"><color rgba="0.25 0.25 0.28 1"/></material>
  <link name="yumi_body">
    <inertial>
      <origin xyz="-0.09 0 0.04" rpy="0 0 0"/>
      <mass value="15"/>
      <inertia ixx="2.080e-01" ixy="0" ixz="0" iyy="9.250e-02" iyz="0" izz="2.845e-01"/>
    </inertial>
    <visual>
      <origin xyz="-0.09 0 0.04" rpy="0 0 0"/>
      <geometry><box size="0.26 0.4 0.08"/></geometry>
      <material name="yumi_grey"/>
    </visual>
    <collision>
      <origin xyz="-0.09 0 0.04" rpy="0 0 0"/>
      <geometry><box size="0.26 0.4 0.08"/></geometry>
    </collision>
    <visual>
      <origin xyz="-0.06 0 0.25" rpy="0 0 0"/>
      <geometry><box size="0.14 0.12 0.3"/></geometry>
      <material name="yumi_grey"/>
    </visual>
    <collision>
      <origin xyz="-0.06 0 0.25" rpy="0 0 0"/>
      <geometry><box size="0.14 0.12 0.3"/></geometry>
    </collision>
  </link>
  <joint name="yumi_joint_1_l" type="revolute">
    <parent link="yumi_body"/>
    <child link="yumi_link_1_l"/>
    <origin xyz="0.05355 0.0725 0.41492" rpy="0.9781 -0.5716 2.318"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.94088" upper="2.94088" effort="300" velocity="3.1416"/>
    <dynamics damping="0.5"/>
  </joint>
  <link name="yumi_link_1_l">
    <inertial>
      <origin xyz="0.015 0 0.05" rpy="0 0.291457 0"/>
      <mass value="2"/>
      <inertia ixx="2.829e-03" ixy="0" ixz="0" iyy="2.829e-03" iyz="0" izz="2.025e-03"/>
    </inertial>
    <visual>
      <origin xyz="0.015 0 0.05" rpy="0 0.291457 0"/>
      <geometry><cylinder radius="0.045" length="0.104403"/></geometry>
      <material name="yumi_grey"/>
    </visual>
    <collision>
      <origin xyz="0.015 0 0.05" rpy="0 0.291457 0"/>
      <geometry><cylinder radius="0.045" length="0.104403"/></geometry>
    </collision>
  </link>
  <joint name="yumi_joint_2_l" type="revolute">
    <parent link="yumi_link_1_l"/>
    <child link="yumi_link_2_l"/>
    <origin xyz="0.03 0 0.1" rpy="1.5708 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.50455" upper="0.75922" effort="300" velocity="3.1416"/>
    <dynamics damping="0.5"/>
  </joint>
  <link name="yumi_link_2_l">
    <inertial>
      <origin xyz="-0.015 0.086415 0" rpy="0 1.570796 1.742665"/>
      <mass value="1.8"/>
      <inertia ixx="5.336e-03" ixy="0" ixz="0" iyy="5.336e-03" iyz="0" izz="1.440e-03"/>
    </inertial>
    <visual>
      <origin xyz="-0.015 0.086415 0" rpy="0 1.570796 1.742665"/>
      <geometry><cylinder radius="0.04" length="0.175414"/></geometry>
      <material name="yumi_grey"/>
    </visual>
    <collision>
      <origin xyz="-0.015 0.086415 0" rpy="0 1.570796 1.742665"/>
      <geometry><cylinder radius="0.04" length="0.175414"/></geometry>
    </collision>
  </link>
  <joint name="yumi_joint_7_l" type="revolute">
    <parent link="yumi_link_2_l"/>
    <child link="yumi_link_3_l"/>
    <origin xyz="-0.03 0.17283 0" rpy="-1.5708 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.94088" upper="2.94088" effort="300" velocity="3.1416"/>
    <dynamics damping="0.5"/>
  </joint>
  <link name="yumi_link_3_l">
    <inertial>
      <origin xyz="-0.02094 0 0.039365" rpy="0 0.488876 3.141593"/>
      <mass value="1.5"/>
      <inertia ixx="1.453e-03" ixy="0" ixz="0" iyy="1.453e-03" iyz="0" izz="9.188e-04"/>
    </inertial>
    <visual>
      <origin xyz="-0.02094 0 0.039365" rpy="0 0.488876 3.141593"/>
      <geometry><cylinder radius="0.035" length="0.089176"/></geometry>
      <material name="yumi_grey"/>
    </visual>
    <collision>
      <origin xyz="-0.02094 0 0.039365" rpy="0 0.488876 3.141593"/>
      <geometry><cylinder radius="0.035" length="0.089176"/></geometry>
    </collision>
  </link>
  <joint name="yumi_joint_3_l" type="revolute">
    <parent link="yumi_link_3_l"/>
    <child link="yumi_link_4_l"/>
    <origin xyz="-0.04188 0 0.07873" rpy="1.5708 -1.5708 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.15548" upper="1.39626" effort="300" velocity="3.1416"/>
    <dynamics damping="0.5"/>
  </joint>
  <link name="yumi_link_4_l">
    <inertial>
      <origin xyz="0.02025 0.082305 0" rpy="0 1.570796 1.329552"/>
      <mass value="1.2"/>
      <inertia ixx="3.241e-03" ixy="0" ixz="0" iyy="3.241e-03" iyz="0" izz="7.350e-04"/>
    </inertial>
    <visual>
      <origin xyz="0.02025 0.082305 0" rpy="0 1.570796 1.329552"/>
      <geometry><cylinder radius="0.035" length="0.169519"/></geometry>
      <material name="yumi_grey"/>
    </visual>
    <collision>
      <origin xyz="0.02025 0.082305 0" rpy="0 1.570796 1.329552"/>
      <geometry><cylinder radius="0.035" length="0.169519"/></geometry>
    </collision>
  </link>
  <joint name="yumi_joint_4_l" type="revolute">
    <parent link="yumi_link_4_l"/>
    <child link="yumi_link_5_l"/>
    <origin xyz="0.0405 0.16461 0" rpy="-1.5708 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-5.06145" upper="5.06145" effort="300" velocity="6.9813"/>
    <dynamics damping="0.5"/>
  </joint>
  <link name="yumi_link_5_l">
    <inertial>
      <origin xyz="-0.0135 0 0.050195" rpy="0 0.262734 3.141593"/>
      <mass value="1"/>
      <inertia ixx="1.126e-03" ixy="0" ixz="0" iyy="1.126e-03" iyz="0" izz="4.500e-04"/>
    </inertial>
    <visual>
      <origin xyz="-0.0135 0 0.050195" rpy="0 0.262734 3.141593"/>
      <geometry><cylinder radius="0.03" length="0.103957"/></geometry>
      <material name="yumi_grey"/>
    </visual>
    <collision>
      <origin xyz="-0.0135 0 0.050195" rpy="0 0.262734 3.141593"/>
      <geometry><cylinder radius="0.03" length="0.103957"/></geometry>
    </collision>
  </link>
  <joint name="yumi_joint_5_l" type="revolute">
    <parent link="yumi_link_5_l"/>
    <child link="yumi_link_6_l"/>
    <origin xyz="-0.027 0 0.10039" rpy="1.5708 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.53589" upper="2.40855" effort="300" velocity="6.9813"/>
    <dynamics damping="0.5"/>
  </joint>
  <link name="yumi_link_6_l">
    <inertial>
      <origin xyz="0.0135 0.0145 0" rpy="0 1.570796 0.821097"/>
      <mass value="0.6"/>
      <inertia ixx="2.135e-04" ixy="0" ixz="0" iyy="2.135e-04" iyz="0" izz="2.700e-04"/>
    </inertial>
    <visual>
      <origin xyz="0.0135 0.0145 0" rpy="0 1.570796 0.821097"/>
      <geometry><cylinder radius="0.03" length="0.039623"/></geometry>
      <material name="yumi_grey"/>
    </visual>
    <collision>
      <origin xyz="0.0135 0.0145 0" rpy="0 1.570796 0.821097"/>
      <geometry><cylinder radius="0.03" length="0.039623"/></geometry>
    </collision>
  </link>
  <joint name="yumi_joint_6_l" type="revolute">
    <parent link="yumi_link_6_l"/>
    <child link="yumi_link_7_l"/>
    <origin xyz="0.027 0.029 0" rpy="-1.5708 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.9968" upper="3.9968" effort="300" velocity="6.9813"/>
    <dynamics damping="0.5"/>
  </joint>
  <link name="yumi_link_7_l">
    <inertial>
      <origin xyz="0 0 0.0035" rpy="0 0 0"/>
      <mass value="0.3"/>
      <inertia ixx="7.000e-05" ixy="0" ixz="0" iyy="7.000e-05" iyz="0" izz="1.350e-04"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.0035" rpy="0 0 0"/>
      <geometry><cylinder radius="0.03" length="0.01"/></geometry>
      <material name="yumi_grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.0035" rpy="0 0 0"/>
      <geometry><cylinder radius="0.03" length="0.01"/></geometry>
    </collision>
  </link>
  <joint name="yumi_link_7_l_joint" type="fixed">
    <parent link="yumi_link_7_l"/>
    <child link="gripper_l_base"/>
    <origin xyz="0 0 0.007" rpy="0 0 3.141593"/>
  </joint>
  <link name="gripper_l_base">
    <inertial>
      <origin xyz="0 0 0.035" rpy="0 0 0"/>
      <mass value="0.23"/>
      <inertia ixx="1.629e-04" ixy="0" ixz="0" iyy="1.418e-04" iyz="0" izz="1.169e-04"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.035" rpy="0 0 0"/>
      <geometry><box size="0.05 0.06 0.07"/></geometry>
      <material name="yumi_dark"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.035" rpy="0 0 0"/>
      <geometry><box size="0.05 0.06 0.07"/></geometry>
    </collision>
  </link>
  <joint name="gripper_l_joint" type="prismatic">
    <parent link="gripper_l_base"/>
    <child link="gripper_l_finger_r"/>
    <origin xyz="0 -0.0065 0.0837" rpy="0 0 0"/>
    <axis xyz="-1 0 0"/>
    <limit lower="0" upper="0.025" effort="20" velocity="2"/>
  </joint>
  <link name="gripper_l_finger_r">
    <inertial>
      <origin xyz="-0.005 0 0.025" rpy="0 0 0"/>
      <mass value="0.01"/>
      <inertia ixx="2.203e-06" ixy="0" ixz="0" iyy="2.167e-06" iyz="0" izz="2.033e-07"/>
    </inertial>
    <visual>
      <origin xyz="-0.005 0 0.025" rpy="0 0 0"/>
      <geometry><box size="0.01 0.012 0.05"/></geometry>
      <material name="yumi_dark"/>
    </visual>
    <collision>
      <origin xyz="-0.005 0 0.025" rpy="0 0 0"/>
      <geometry><box size="0.01 0.012 0.05"/></geometry>
    </collision>
  </link>
  <joint name="gripper_l_joint_m" type="prismatic">
    <parent link="gripper_l_base"/>
    <child link="gripper_l_finger_l"/>
    <origin xyz="0 0.0065 0.0837" rpy="0 0 3.141593"/>
    <axis xyz="-1 0 0"/>
    <limit lower="0" upper="0.025" effort="20" velocity="2"/>
    <mimic joint="gripper_l_joint"/>
  </joint>
  <link name="gripper_l_finger_l">
    <inertial>
      <origin xyz="-0.005 0 0.025" rpy="0 0 0"/>
      <mass value="0.01"/>
      <inertia ixx="2.203e-06" ixy="0" ixz="0" iyy="2.167e-06" iyz="0" izz="2.033e-07"/>
    </inertial>
    <visual>
      <origin xyz="-0.005 0 0.025" rpy="0 0 0"/>
      <geometry><box size="0.01 0.012 0.05"/></geometry>
      <material name="yumi_dark"/>
    </visual>
    <collision>
      <origin xyz="-0.005 0 0.025" rpy="0 0 0"/>
      <geometry><box size="0.01 0.012 0.05"/></geometry>
    </collision>
  </link>
  <joint name="yumi_tcp_l_joint" type="fixed">
    <parent link="gripper_l_base"/>
    <child link="yumi_tcp_l"/>
    <origin xyz="0 0 0.13" rpy="0 0 0"/>
  </joint>
  <link name="yumi_tcp_l">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.001"/>
      <inertia ixx="1.000e-07" ixy="0" ixz="0" iyy="1.000e-07" iyz="0" izz="1.000e-07"/>
    </inertial>
  </link>
  <joint name="yumi_joint_1_r" type="revolute">
    <parent link="yumi_body"/>
    <child link="yumi_link_1_r"/>
    <origin xyz="0.05355 -0.0725 0.41492" rpy="-0.9795 -0.5682 -2.3155"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.94088" upper="2.94088" effort="300" velocity="3.1416"/>
    <dynamics damping="0.5"/>
  </joint>
  <link name="yumi_link_1_r">
    <inertial>
      <origin xyz="0.015 0 0.05" rpy="0 0.291457 0"/>
      <mass value="2"/>
      <inertia ixx="2.829e-03" ixy="0" ixz="0" iyy="2.829e-03" iyz="0" izz="2.025e-03"/>
    </inertial>
    <visual>
      <origin xyz="0.015 0 0.05" rpy="0 0.291457 0"/>
      <geometry><cylinder radius="0.045" length="0.104403"/></geometry>
      <material name="yumi_grey"/>
    </visual>
    <collision>
      <origin xyz="0.015 0 0.05" rpy="0 0.291457 0"/>
      <geometry><cylinder radius="0.045" length="0.104403"/></geometry>
    </collision>
  </link>
  <joint name="yumi_joint_2_r" type="revolute">
    <parent link="yumi_link_1_r"/>
    <child link="yumi_link_2_r"/>
    <origin xyz="0.03 0 0.1" rpy="1.5708 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.50455" upper="0.75922" effort="300" velocity="3.1416"/>
    <dynamics damping="0.5"/>
  </joint>
  <link name="yumi_link_2_r">
    <inertial>
      <origin xyz="-0.015 0.086415 0" rpy="0 1.570796 1.742665"/>
      <mass value="1.8"/>
      <inertia ixx="5.336e-03" ixy="0" ixz="0" iyy="5.336e-03" iyz="0" izz="1.440e-03"/>
    </inertial>
    <visual>
      <origin xyz="-0.015 0.086415 0" rpy="0 1.570796 1.742665"/>
      <geometry><cylinder radius="0.04" length="0.175414"/></geometry>
      <material name="yumi_grey"/>
    </visual>
    <collision>
      <origin xyz="-0.015 0.086415 0" rpy="0 1.570796 1.742665"/>
      <geometry><cylinder radius="0.04" length="0.175414"/></geometry>
    </collision>
  </link>
  <joint name="yumi_joint_7_r" type="revolute">
    <parent link="yumi_link_2_r"/>
    <child link="yumi_link_3_r"/>
    <origin xyz="-0.03 0.17283 0" rpy="-1.5708 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.94088" upper="2.94088" effort="300" velocity="3.1416"/>
    <dynamics damping="0.5"/>
  </joint>
  <link name="yumi_link_3_r">
    <inertial>
      <origin xyz="-0.02094 0 0.039365" rpy="0 0.488876 3.141593"/>
      <mass value="1.5"/>
      <inertia ixx="1.453e-03" ixy="0" ixz="0" iyy="1.453e-03" iyz="0" izz="9.188e-04"/>
    </inertial>
    <visual>
      <origin xyz="-0.02094 0 0.039365" rpy="0 0.488876 3.141593"/>
      <geometry><cylinder radius="0.035" length="0.089176"/></geometry>
      <material name="yumi_grey"/>
    </visual>
    <collision>
      <origin xyz="-0.02094 0 0.039365" rpy="0 0.488876 3.141593"/>
      <geometry><cylinder radius="0.035" length="0.089176"/></geometry>
    </collision>
  </link>
  <joint name="yumi_joint_3_r" type="revolute">
    <parent link="yumi_link_3_r"/>
    <child link="yumi_link_4_r"/>
    <origin xyz="-0.04188 0 0.07873" rpy="1.5708 -1.5708 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.15548" upper="1.39626" effort="300" velocity="3.1416"/>
    <dynamics damping="0.5"/>
  </joint>
  <link name="yumi_link_4_r">
    <inertial>
      <origin xyz="0.02025 0.082305 0" rpy="0 1.570796 1.329552"/>
      <mass value="1.2"/>
      <inertia ixx="3.241e-03" ixy="0" ixz="0" iyy="3.241e-03" iyz="0" izz="7.350e-04"/>
    </inertial>
    <visual>
      <origin xyz="0.02025 0.082305 0" rpy="0 1.570796 1.329552"/>
      <geometry><cylinder radius="0.035" length="0.169519"/></geometry>
      <material name="yumi_grey"/>
    </visual>
    <collision>
      <origin xyz="0.02025 0.082305 0" rpy="0 1.570796 1.329552"/>
      <geometry><cylinder radius="0.035" length="0.169519"/></geometry>
    </collision>
  </link>
  <joint name="yumi_joint_4_r" type="revolute">
    <parent link="yumi_link_4_r"/>
    <child link="yumi_link_5_r"/>
    <origin xyz="0.0405 0.16461 0" rpy="-1.5708 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-5.06145" upper="5.06145" effort="300" velocity="6.9813"/>
    <dynamics damping="0.5"/>
  </joint>
  <link name="yumi_link_5_r">
    <inertial>
      <origin xyz="-0.0135 0 0.050195" rpy="0 0.262734 3.141593"/>
      <mass value="1"/>
      <inertia ixx="1.126e-03" ixy="0" ixz="0" iyy="1.126e-03" iyz="0" izz="4.500e-04"/>
    </inertial>
    <visual>
      <origin xyz="-0.0135 0 0.050195" rpy="0 0.262734 3.141593"/>
      <geometry><cylinder radius="0.03" length="0.103957"/></geometry>
      <material name="yumi_grey"/>
    </visual>
    <collision>
      <origin xyz="-0.0135 0 0.050195" rpy="0 0.262734 3.141593"/>
      <geometry><cylinder radius="0.03" length="0.103957"/></geometry>
    </collision>
  </link>
  <joint name="yumi_joint_5_r" type="revolute">
    <parent link="yumi_link_5_r"/>
    <child link="yumi_link_6_r"/>
    <origin xyz="-0.027 0 0.10039" rpy="1.5708 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.53589" upper="2.40855" effort="300" velocity="6.9813"/>
    <dynamics damping="0.5"/>
  </joint>
  <link name="yumi_link_6_r">
    <inertial>
      <origin xyz="0.0135 0.0145 0" rpy="0 1.570796 0.821097"/>
      <mass value="0.6"/>
      <inertia ixx="2.135e-04" ixy="0" ixz="0" iyy="2.135e-04" iyz="0" izz="2.700e-04"/>
    </inertial>
    <visual>
      <origin xyz="0.0135 0.0145 0" rpy="0 1.570796 0.821097"/>
      <geometry><cylinder radius="0.03" length="0.039623"/></geometry>
      <material name="yumi_grey"/>
    </visual>
    <collision>
      <origin xyz="0.0135 0.0145 0" rpy="0 1.570796 0.821097"/>
      <geometry><cylinder radius="0.03" length="0.039623"/></geometry>
    </collision>
  </link>
  <joint name="yumi_joint_6_r" type="revolute">
    <parent link="yumi_link_6_r"/>
    <child link="yumi_link_7_r"/>
    <origin xyz="0.027 0.029 0" rpy="-1.5708 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.9968" upper="3.9968" effort="300" velocity="6.9813"/>
    <dynamics damping="0.5"/>
  </joint>
  <link name="yumi_link_7_r">
    <inertial>
      <origin xyz="0 0 0.0035" rpy="0 0 0"/>
      <mass value="0.3"/>
      <inertia ixx="7.000e-05" ixy="0" ixz="0" iyy="7.000e-05" iyz="0" izz="1.350e-04"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.0035" rpy="0 0 0"/>
      <geometry><cylinder radius="0.03" length="0.01"/></geometry>
      <material name="yumi_grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.0035" rpy="0 0 0"/>
      <geometry><cylinder radius="0.03" length="0.01"/></geometry>
    </collision>
  </link>
  <joint name="yumi_link_7_r_joint" type="fixed">
    <parent link="yumi_link_7_r"/>
    <child link="gripper_r_base"/>
    <origin xyz="0 0 0.007" rpy="0 0 3.141593"/>
  </joint>
  <link name="gripper_r_base">
    <inertial>
      <origin xyz="0 0 0.035" rpy="0 0 0"/>
      <mass value="0.23"/>
      <inertia ixx="1.629e-04" ixy="0" ixz="0" iyy="1.418e-04" iyz="0" izz="1.169e-04"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.035" rpy="0 0 0"/>
      <geometry><box size="0.05 0.06 0.07"/></geometry>
      <material name="yumi_dark"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.035" rpy="0 0 0"/>
      <geometry><box size="0.05 0.06 0.07"/></geometry>
    </collision>
  </link>
  <joint name="gripper_r_joint" type="prismatic">
    <parent link="gripper_r_base"/>
    <child link="gripper_r_finger_r"/>
    <origin xyz="0 -0.0065 0.0837" rpy="0 0 0"/>
    <axis xyz="-1 0 0"/>
    <limit lower="0" upper="0.025" effort="20" velocity="2"/>
  </joint>
  <link name="gripper_r_finger_r">
    <inertial>
      <origin xyz="-0.005 0 0.025" rpy="0 0 0"/>
      <mass value="0.01"/>
      <inertia ixx="2.203e-06" ixy="0" ixz="0" iyy="2.167e-06" iyz="0" izz="2.033e-07"/>
    </inertial>
    <visual>
      <origin xyz="-0.005 0 0.025" rpy="0 0 0"/>
      <geometry><box size="0.01 0.012 0.05"/></geometry>
      <material name="yumi_dark"/>
    </visual>
    <collision>
      <origin xyz="-0.005 0 0.025" rpy="0 0 0"/>
      <geometry><box size="0.01 0.012 0.05"/></geometry>
    </collision>
  </link>
  <joint name="gripper_r_joint_m" type="prismatic">
    <parent link="gripper_r_base"/>
    <child link="gripper_r_finger_l"/>
    <origin xyz="0 0.0065 0.0837" rpy="0 0 3.141593"/>
    <axis xyz="-1 0 0"/>
    <limit lower="0" upper="0.025" effort="20" velocity="2"/>
    <mimic joint="gripper_r_joint"/>
  </joint>
  <link name="gripper_r_finger_l">
    <inertial>
      <origin xyz="-0.005 0 0.025" rpy="0 0 0"/>
      <mass value="0.01"/>
      <inertia ixx="2.203e-06" ixy="0" ixz="0" iyy="2.167e-06" iyz="0" izz="2.033e-07"/>
    </inertial>
    <visual>
      <origin xyz="-0.005 0 0.025" rpy="0 0 0"/>
      <geometry><box size="0.01 0.012 0.05"/></geometry>
      <material name="yumi_dark"/>
    </visual>
    <collision>
      <origin xyz="-0.005 0 0.025" rpy="0 0 0"/>
      <geometry><box size="0.01 0.012 0.05"/></geometry>
    </collision>
  </link>
  <joint name="yumi_tcp_r_joint" type="fixed">
    <parent link="gripper_r_base"/>
    <child link="yumi_tcp_r"/>
    <origin xyz="0 0 0.13" rpy="0 0 0"/>
  </joint>
  <link name="yumi_tcp_r">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.001"/>
      <inertia ixx="1.000e-07" ixy="0" ixz="0" iyy="1.000e-07" iyz="0" izz="1.000e-07"/>
    </inertial>
  </link>
</robot>
