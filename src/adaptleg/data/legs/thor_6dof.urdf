<?xml version="1.0"?>
<!-- A 6-joint THOR-like leg of our own, fixed at the pelvis, z up, x forward: hip yaw (z), roll
     (x), pitch (y), knee pitch (y), ankle pitch (y), ankle roll (x). From the thesis: the
     thigh's and shin's lengths (0.418 m, 0.4354 m), masses (1.6458 kg, 2.25 kg), centres of
     mass (sagittal offsets, here with the link hanging down) and inertias about the pitch axis
     (0.0417, 0.0280 kg m^2). ASSUMED (not in the thesis), listed in thor_6dof_actuators.toml's
     header too: the hip's yaw and roll links (0.6 kg and 0.8 kg, 60 mm and 40 mm long), the
     foot (1.1 kg, 200 x 100 x 60 mm box about its centre 40 mm ahead and 50 mm below the
     ankle), the thigh's and shin's inertias about their other axes (the pitch value about x,
     a fifth of it about z), and the hip's and ankle roll's limits. The knee's and ankle
     pitch's angles are the sagittal model's (the knee bends at negative angles; the struts'
     lengths and moment arms are those of (3.8) at the same angles), their limits thor_leg.toml's. -->
<robot name="thor_6dof">
  <link name="pelvis"/>
  <link name="hip_yaw_link">
    <inertial>
      <origin xyz="0 0 -0.03"/>
      <mass value="0.6"/>
      <inertia ixx="0.0006" ixy="0" ixz="0" iyy="0.0006" iyz="0" izz="0.0004"/>
    </inertial>
  </link>
  <joint name="hip_yaw" type="revolute">
    <parent link="pelvis"/>
    <child link="hip_yaw_link"/>
    <origin xyz="0 0.09 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.6" upper="0.6" effort="100" velocity="5"/>
  </joint>
  <link name="hip_roll_link">
    <inertial>
      <origin xyz="0 0 -0.02"/>
      <mass value="0.8"/>
      <inertia ixx="0.0008" ixy="0" ixz="0" iyy="0.0009" iyz="0" izz="0.0007"/>
    </inertial>
  </link>
  <joint name="hip_roll" type="revolute">
    <parent link="hip_yaw_link"/>
    <child link="hip_roll_link"/>
    <origin xyz="0 0 -0.06"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.4" upper="0.4" effort="150" velocity="5"/>
  </joint>
  <link name="thigh">
    <inertial>
      <origin xyz="0.0477 0 -0.2228"/>
      <mass value="1.6458"/>
      <inertia ixx="0.0417" ixy="0" ixz="0" iyy="0.0417" iyz="0" izz="0.0083"/>
    </inertial>
  </link>
  <joint name="hip_pitch" type="revolute">
    <parent link="hip_roll_link"/>
    <child link="thigh"/>
    <origin xyz="0 0 -0.04"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.2" upper="0.5" effort="200" velocity="5"/>
  </joint>
  <link name="shin">
    <inertial>
      <origin xyz="-0.0073 0 -0.1724"/>
      <mass value="2.25"/>
      <inertia ixx="0.0280" ixy="0" ixz="0" iyy="0.0280" iyz="0" izz="0.0056"/>
    </inertial>
  </link>
  <joint name="knee_pitch" type="revolute">
    <parent link="thigh"/>
    <child link="shin"/>
    <origin xyz="0 0 -0.418"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.5707963267948966" upper="0.5235987755982988" effort="200" velocity="5"/>
  </joint>
  <link name="ankle_pitch_link">
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="0.2"/>
      <inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.0001" iyz="0" izz="0.0001"/>
    </inertial>
  </link>
  <joint name="ankle_pitch" type="revolute">
    <parent link="shin"/>
    <child link="ankle_pitch_link"/>
    <origin xyz="0 0 -0.4354"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.7853981633974483" upper="0.7853981633974483" effort="200" velocity="5"/>
  </joint>
  <link name="foot">
    <inertial>
      <origin xyz="0.04 0 -0.05"/>
      <mass value="1.1"/>
      <inertia ixx="0.00125" ixy="0" ixz="0" iyy="0.00400" iyz="0" izz="0.00458"/>
    </inertial>
  </link>
  <joint name="ankle_roll" type="revolute">
    <parent link="ankle_pitch_link"/>
    <child link="foot"/>
    <origin xyz="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.35" upper="0.35" effort="150" velocity="5"/>
  </joint>
</robot>
