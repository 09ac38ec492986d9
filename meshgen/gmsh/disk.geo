// disk.geo: the unit disk for gmsh (families disk-gmsh-frontal, disk-gmsh-delaunay; see
// cases/families.tsv and meshgen/README.md).  h is the characteristic length (gmsh
// -setnumber h H; scripts/gmsh-family.sh halves it level by level).  The circle is four
// built-in-kernel arcs, so every boundary node is cos/sin of its angle: |r - 1| <= 2.2e-16
// (checked by tests/families.test.sh).  The loop is counter-clockwise: faces come out
// counter-clockwise seen from +z, as the library wants.
DefineConstant[ h = {0.25, Name "h"} ];
Point(1) = {0, 0, 0, h};
Point(2) = {1, 0, 0, h};
Point(3) = {0, 1, 0, h};
Point(4) = {-1, 0, 0, h};
Point(5) = {0, -1, 0, h};
Circle(1) = {2, 1, 3};
Circle(2) = {3, 1, 4};
Circle(3) = {4, 1, 5};
Circle(4) = {5, 1, 2};
Curve Loop(1) = {1, 2, 3, 4};
Plane Surface(1) = {1};
Physical Surface(1) = {1};
