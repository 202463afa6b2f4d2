<?xml version="1.0"?>
<!-- the spatial R-S-U-R loop of tests/tables_loops/rsur.yaml at its closed configuration q = 0, cut at its ball joint (rusr_loops.yaml); written by tests/closed_imports/make_fixtures.py -->
<robot name="rusr_tree">
  <link name="ground"/>
  <link name="crank"><inertial><origin xyz="0.05 0.0 0.0"/><mass value="0.6"/><inertia ixx="4.32e-05" ixy="0.0" ixz="0.0" iyy="0.0005215999999999999" iyz="0.0" izz="0.0005215999999999999"/></inertial></link>
  <joint name="crank" type="continuous"><parent link="ground"/><child link="crank"/><origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/><axis xyz="0 0 1"/></joint>
  <link name="rocker"><inertial><origin xyz="-0.06505605348981584 0.07594544031296527 0.0"/><mass value="0.8"/><inertia ixx="0.0015790449701558401" ixy="0.0013032935875068197" ixz="0.0" iyy="0.0011740216968441609" iyz="0.0" izz="0.002695466667000001"/></inertial></link>
  <joint name="rocker" type="continuous"><parent link="ground"/><child link="rocker"/><origin xyz="0.15000000000000002 0.3 0.15" rpy="1.5707963267948966 0.0 1.5707963267948966"/><axis xyz="0 0 1"/></joint>
  <link name="u_mid"><inertial><mass value="0"/><inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/></inertial></link>
  <joint name="u2" type="continuous"><parent link="rocker"/><child link="u_mid"/><origin xyz="-0.13011210697963183 0.15189088062593073 0.0" rpy="0.0 0.0 -0.8624740474021124"/><axis xyz="0 0 1"/></joint>
  <link name="coupler"><inertial><origin xyz="-0.17320508075688773 0.025000000000000015 0.0"/><mass value="1.2"/><inertia ixx="0.00033551836734693904" ixy="0.0017259426773740235" ixz="0.0" iyy="0.012044081632653074" iyz="0.0" izz="0.012293200000000011"/></inertial></link>
  <joint name="u1" type="continuous"><parent link="u_mid"/><child link="coupler"/><origin xyz="0.0 0.0 0.0" rpy="-1.5707963267948966 0.0 1.9206940422285648"/><axis xyz="0 0 1"/></joint>
</robot>
