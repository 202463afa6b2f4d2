<?xml version="1.0"?>
<!-- the palletizer's equivalent tree (robots/palletizer.yaml, frames 1-9 at q = 0), written by tests/closed_imports/make_fixtures.py; the rod-lever joint that closes its parallelogram is in palletizer_loops.yaml -->
<robot name="palletizer_tree">
  <link name="ground"/>
  <link name="turret"><inertial><origin xyz="0.0 0.0 -0.15"/><mass value="20.0"/><inertia ixx="0.26249999999999996" ixy="0.0" ixz="0.0" iyy="0.26249999999999996" iyz="0.0" izz="0.22499999999999998"/></inertial></link>
  <joint name="j1" type="revolute"><parent link="ground"/><child link="turret"/><origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/><axis xyz="0 0 1"/><limit effort="100" velocity="2.0" lower="-3.0" upper="3.0"/></joint>
  <link name="crank"><inertial><origin xyz="0.15 0.0 0.0"/><mass value="3.0"/><inertia ixx="0.0024000000000000002" ixy="0.0" ixz="0.0" iyy="0.0237" iyz="0.0" izz="0.0237"/></inertial></link>
  <joint name="j2" type="revolute"><parent link="turret"/><child link="crank"/><origin xyz="0.3 0.0 0.0" rpy="-0.7853981633974483 1.5707963267948966 0.7853981633974483"/><axis xyz="0 0 1"/><limit effort="100" velocity="2.0" lower="-0.7" upper="0.7"/></joint>
  <link name="rod"><inertial><origin xyz="0.55 0.0 0.0"/><mass value="4.0"/><inertia ixx="0.0018" ixy="0.0" ixz="0.0" iyy="0.40423333333333344" iyz="0.0" izz="0.40423333333333344"/></inertial></link>
  <joint name="j3" type="revolute"><parent link="crank"/><child link="rod"/><origin xyz="0.3 0.0 0.0" rpy="0.0 0.0 -1.5707963267948966"/><axis xyz="0 0 1"/><limit effort="0" velocity="2.0" lower="-3.0" upper="3.0"/></joint>
  <link name="lower_arm"><inertial><origin xyz="0.55 0.0 0.0"/><mass value="12.0"/><inertia ixx="0.029400000000000003" ixy="0.0" ixz="0.0" iyy="1.2247000000000003" iyz="0.0" izz="1.2247000000000003"/></inertial></link>
  <joint name="j4" type="revolute"><parent link="turret"/><child link="lower_arm"/><origin xyz="0.3 0.0 0.0" rpy="-1.5707963267948966 0.0 0.0"/><axis xyz="0 0 1"/><limit effort="100" velocity="2.0" lower="-0.7" upper="0.7"/></joint>
  <link name="upper_arm"><inertial><origin xyz="0.15714285714285717 -0.34285714285714286 0.0"/><mass value="14.0"/><inertia ixx="2.210085714285714" ixy="0.20571428571428552" ixz="0.0" iyy="0.06968571428571413" iyz="0.0" izz="2.2589714285714284"/></inertial></link>
  <joint name="j5" type="revolute"><parent link="lower_arm"/><child link="upper_arm"/><origin xyz="1.1 0.0 0.0" rpy="0.0 0.0 0.0"/><axis xyz="0 0 1"/><limit effort="0" velocity="2.0" lower="-3.0" upper="3.0"/></joint>
  <link name="lever"><inertial><mass value="0"/><inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/></inertial></link>
  <joint name="lever_fixed" type="fixed"><parent link="upper_arm"/><child link="lever"/><origin xyz="0.0 0.3 0.0" rpy="0.0 0.0 1.5707963267948966"/></joint>
  <link name="wrist1"><inertial><origin xyz="0.0 0.0 0.05000000000000001"/><mass value="1.5"/><inertia ixx="0.0018499999999999992" ixy="0.0" ixz="0.0" iyy="0.0018499999999999992" iyz="0.0" izz="0.0012000000000000001"/></inertial></link>
  <joint name="j7" type="revolute"><parent link="upper_arm"/><child link="wrist1"/><origin xyz="0.2 -1.2 0.0" rpy="1.5707963267948966 0.0 0.0"/><axis xyz="0 0 1"/><limit effort="100" velocity="2.0" lower="-3.0" upper="3.0"/></joint>
  <link name="wrist2"><inertial><origin xyz="0.0 0.05 0.0"/><mass value="1.0"/><inertia ixx="0.0011395833333333336" ixy="0.0" ixz="0.0" iyy="0.0006125000000000001" iyz="0.0" izz="0.0011395833333333336"/></inertial></link>
  <joint name="j8" type="revolute"><parent link="wrist1"/><child link="wrist2"/><origin xyz="0.0 0.0 0.0" rpy="-1.5707963267948966 0.0 0.0"/><axis xyz="0 0 1"/><limit effort="100" velocity="2.0" lower="-3.0" upper="3.0"/></joint>
  <link name="flange"><inertial><origin xyz="0.0 0.0 0.04"/><mass value="0.5"/><inertia ixx="0.00037916666666666665" ixy="0.0" ixz="0.0" iyy="0.00037916666666666665" iyz="0.0" izz="0.000225"/></inertial></link>
  <joint name="j9" type="revolute"><parent link="wrist2"/><child link="flange"/><origin xyz="0.0 0.0 0.0" rpy="1.5707963267948966 0.0 0.0"/><axis xyz="0 0 1"/><limit effort="100" velocity="2.0" lower="-3.0" upper="3.0"/></joint>
</robot>
