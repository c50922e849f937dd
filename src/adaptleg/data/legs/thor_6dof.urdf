<?xml version="1.0"?>
<!-- A 6-joint THOR-like leg of our own, standing on its foot (the foot fixed to the ground, as
     in the thesis's sagittal model): ankle roll, ankle pitch, knee pitch, hip pitch, hip roll,
     hip yaw, up to the pelvis that carries the payload. The sagittal model's frames (x forward,
     y up along the shin, pitch joints about z, roll about x, yaw about y); the fixed joint at
     the root turns that y-up frame into the URDF's z-up world. With roll and yaw at zero the
     ankle and knee pitch angles, lengths, masses, centres of mass and pitch inertias are
     thor_sagittal.urdf's (the thesis's: shin 0.4354 m, 2.25 kg; thigh 0.418 m, 1.6458 kg).
     ASSUMED (not in the thesis), listed in thor_6dof_actuators.toml's header too: the ankle
     roll link (0.2 kg), the hip's roll and yaw links (0.8 kg and 0.6 kg, 40 mm and 60 mm long),
     the pelvis (3 kg, 200 x 100 x 300 mm box, centre 50 mm above the hip yaw joint), the
     thigh's and shin's inertias about their other axes (the pitch value about x, a fifth of it
     about the link's own y axis), the hip's and ankle roll's limits. -->
<robot name="thor_6dof">
  <link name="world"/>
  <link name="foot"/>
  <joint name="world_to_foot" type="fixed">
    <parent link="world"/>
    <child link="foot"/>
    <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
  </joint>
  <link name="ankle_roll_link">
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="0.2"/>
      <inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.0001" iyz="0" izz="0.0001"/>
    </inertial>
  </link>
  <joint name="ankle_roll" type="revolute">
    <parent link="foot"/>
    <child link="ankle_roll_link"/>
    <origin xyz="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.35" upper="0.35" effort="150" velocity="5"/>
  </joint>
  <link name="shin">
    <inertial>
      <origin xyz="0.0073 0.2630 0"/>
      <mass value="2.25"/>
      <inertia ixx="0.0280" ixy="0" ixz="0" iyy="0.0056" iyz="0" izz="0.0280"/>
    </inertial>
  </link>
  <joint name="ankle_pitch" type="revolute">
    <parent link="ankle_roll_link"/>
    <child link="shin"/>
    <origin xyz="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.7853981633974483" upper="0.7853981633974483" effort="200" velocity="5"/>
  </joint>
  <link name="thigh">
    <inertial>
      <origin xyz="-0.0477 0.1952 0"/>
      <mass value="1.6458"/>
      <inertia ixx="0.0417" ixy="0" ixz="0" iyy="0.0083" iyz="0" izz="0.0417"/>
    </inertial>
  </link>
  <joint name="knee_pitch" type="revolute">
    <parent link="shin"/>
    <child link="thigh"/>
    <origin xyz="0 0.4354 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.5707963267948966" upper="0.5235987755982988" effort="200" velocity="5"/>
  </joint>
  <link name="hip_roll_link">
    <inertial>
      <origin xyz="0 0.02 0"/>
      <mass value="0.8"/>
      <inertia ixx="0.0008" ixy="0" ixz="0" iyy="0.0007" iyz="0" izz="0.0009"/>
    </inertial>
  </link>
  <joint name="hip_pitch" type="revolute">
    <parent link="thigh"/>
    <child link="hip_roll_link"/>
    <origin xyz="0 0.418 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.5" upper="1.2" effort="200" velocity="5"/>
  </joint>
  <link name="hip_yaw_link">
    <inertial>
      <origin xyz="0 0.03 0"/>
      <mass value="0.6"/>
      <inertia ixx="0.0006" ixy="0" ixz="0" iyy="0.0004" iyz="0" izz="0.0006"/>
    </inertial>
  </link>
  <joint name="hip_roll" type="revolute">
    <parent link="hip_roll_link"/>
    <child link="hip_yaw_link"/>
    <origin xyz="0 0.04 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.4" upper="0.4" effort="150" velocity="5"/>
  </joint>
  <link name="pelvis">
    <inertial>
      <origin xyz="0 0.05 0"/>
      <mass value="3.0"/>
      <inertia ixx="0.0250" ixy="0" ixz="0" iyy="0.0325" iyz="0" izz="0.0125"/>
    </inertial>
  </link>
  <joint name="hip_yaw" type="revolute">
    <parent link="hip_yaw_link"/>
    <child link="pelvis"/>
    <origin xyz="0 0.06 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.6" upper="0.6" effort="100" velocity="5"/>
  </joint>
</robot>
