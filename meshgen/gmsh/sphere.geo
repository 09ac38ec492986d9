// sphere.geo: the unit sphere for gmsh (family sphere-gmsh).  OpenCASCADE's sphere is one
// parametric patch (a seam meridian and two poles); gmsh meshes it in the parameter plane
// with target size h and maps the nodes onto the surface, so |r - 1| <= 2.2e-16.  Faces come
// out oriented outwards.
SetFactory("OpenCASCADE");
DefineConstant[ h = {0.3, Name "h"} ];
Sphere(1) = {0, 0, 0, 1};
Mesh.MeshSizeMin = h;
Mesh.MeshSizeMax = h;
Physical Surface(1) = {1};
