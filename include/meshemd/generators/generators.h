#pragma once
/// \file generators.h
/// Meshes made in code, for tests, benchmarks and examples. All are counter-clockwise seen
/// from outside (outward normals).
#include "meshemd/mesh.h"

namespace meshemd {

/// Regular octahedron with vertices at ±r on the axes (6 vertices, 8 faces).
Mesh octahedron(double r = 1.0);
/// Icosahedron refined `subdivisions` times by 1:4 midpoint subdivision with the new vertices
/// pushed onto the sphere of radius r: 12, 42, 162, 642, 2562, 10242, ... vertices.
Mesh icosphere(int subdivisions, double radius = 1.0);
/// Latitude-longitude sphere: `rings` latitude bands (>= 2), `segments` longitudes (>= 3).
Mesh uv_sphere(int rings, int segments, double radius = 1.0);
/// Torus around the z axis, tube radius r, centre-line radius R.
Mesh torus(int rings, int segments, double R = 1.0, double r = 0.3);
/// Flat open disk of radius r in the z = 0 plane, `rings` concentric rings (normal +z).
Mesh disk(int rings, int segments, double radius = 1.0);
/// Open hemisphere z >= 0 of radius r (boundary: the equator), `rings` latitude bands.
Mesh hemisphere(int rings, int segments, double radius = 1.0);
/// Square grid of (nx+1) x (ny+1) vertices over [0,sx] x [0,sy] in the z = 0 plane.
Mesh grid(int nx, int ny, double sx = 1.0, double sy = 1.0);
/// Axis-aligned cube [-1,1]^3 with two triangles per face (8 vertices, 12 faces).
Mesh cube();

/// 1:4 midpoint subdivision (positions of old vertices unchanged, new ones at edge midpoints).
/// Octahedron -> 18 -> 66 -> 258 -> 1026 -> 4098 vertices (the paper's Fig. 4 model).
Mesh midpoint_subdivide(const Mesh& mesh, int times = 1);
/// Loop subdivision (Loop 1987, Warren's weights; boundary edges use the cubic B-spline
/// rules so open meshes keep their boundary curve).
Mesh loop_subdivide(const Mesh& mesh, int times = 1);

}  // namespace meshemd
