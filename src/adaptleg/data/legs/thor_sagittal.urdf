<?xml version="1.0"?>
<!-- THOR's 2-DOF sagittal leg (section 3.4 of the thesis) as a URDF: the same masses, centres of
     mass, lengths and inertias as thor_leg.toml. The sagittal model's frames: x forward, y up
     along the shin, joints about z; the fixed joint at the root turns that y-up frame into the
     URDF's z-up world (gravity along -z there, along -y of the leg's frame).
     Assumed (the planar model does not need them; a URDF needs a physical inertia tensor):
     ixx = iyy = izz of each link. -->
<robot name="thor_sagittal">
  <link name="world"/>
  <link name="foot"/>
  <joint name="world_to_foot" type="fixed">
    <parent link="world"/>
    <child link="foot"/>
    <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
  </joint>
  <link name="shin">
    <inertial>
      <origin xyz="0.0073 0.2630 0" rpy="0 0 0"/>
      <mass value="2.25"/>
      <inertia ixx="0.0280" ixy="0" ixz="0" iyy="0.0280" iyz="0" izz="0.0280"/>
    </inertial>
  </link>
  <joint name="ankle_pitch" type="revolute">
    <parent link="foot"/>
    <child link="shin"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.7853981633974483" upper="0.7853981633974483" effort="200" velocity="5"/>
  </joint>
  <link name="thigh">
    <inertial>
      <origin xyz="-0.0477 0.1952 0" rpy="0 0 0"/>
      <mass value="1.6458"/>
      <inertia ixx="0.0417" ixy="0" ixz="0" iyy="0.0417" iyz="0" izz="0.0417"/>
    </inertial>
  </link>
  <joint name="knee_pitch" type="revolute">
    <parent link="shin"/>
    <child link="thigh"/>
    <origin xyz="0 0.4354 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.5707963267948966" upper="0.5235987755982988" effort="200" velocity="5"/>
  </joint>
</robot>
