// concave.geo: meshgen's concave polygon (meshgen/concave.poly, the same 13 vertices in the
// same counter-clockwise order; tests/families.test.sh compares them) for gmsh (families
// concave-gmsh-frontal, concave-gmsh-delaunay).  h is the characteristic length.
DefineConstant[ h = {0.25, Name "h"} ];
Point(1) = {-0.4, -1.0, 0, h};
Point(2) = { 1.0, -1.0, 0, h};
Point(3) = { 1.0, -0.2, 0, h};
Point(4) = { 0.3,  0.0, 0, h};
Point(5) = { 1.0,  0.2, 0, h};
Point(6) = { 1.0,  1.0, 0, h};
Point(7) = { 0.25, 1.0, 0, h};
Point(8) = { 0.25, 0.3, 0, h};
Point(9) = {-0.25, 0.3, 0, h};
Point(10) = {-0.25, 1.0, 0, h};
Point(11) = {-1.0,  1.0, 0, h};
Point(12) = {-1.0, -0.4, 0, h};
Point(13) = {-0.4, -0.4, 0, h};
For i In {1:13}
  Line(i) = {i, i % 13 + 1};
EndFor
Curve Loop(1) = {1:13};
Plane Surface(1) = {1};
Physical Surface(1) = {1};
