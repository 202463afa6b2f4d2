# Planar robot with three parallel revolute axes: the course's example 4.
# Segment lengths L1, L2, L3 stay symbolic: the generated code takes them in `geom`.
# The tool frame E puts the end point E at the tip of the third segment.
name: planar3r
title: Planar 3R robot
source: W. Khalil, E. Dombre, example 4 (figure 6)
parameters: [L1, L2, L3]
frames:
  - {j: 1, alpha: 0, d: 0}
  - {j: 2, alpha: 0, d: L1}
  - {j: 3, alpha: 0, d: L2}
E: {d: L3}
igm:
  task: [Px, Py, sx, sy]   # position in the plane and rotation about z
