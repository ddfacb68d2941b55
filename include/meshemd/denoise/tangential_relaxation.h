#pragma once
/// \file tangential_relaxation.h
/// Moves vertices within the surface towards the centroids of their 1-rings: the denoising
/// pipelines' last stage (docs/denoise.md, "Tangential relaxation"), not in the paper.
/// Isotropic noise displaces vertices along the surface as well as across it; the vertex update
/// moves them along normals only, so the in-surface part stays and tilts the faces of curved
/// regions. Uniform weights: the step restores an even sampling, which is what most meshes had
/// before the noise.
#include <vector>

#include "meshemd/mesh.h"
#include "meshemd/operators/topology.h"

namespace meshemd {

/// `iterations` Jacobi steps v_i += step * P_i (c_i - v_i), with c_i the mean of the 1-ring
/// neighbours and P_i the projection onto the plane of the current area-weighted vertex normal.
/// Vertices with `fixed[i]` != 0 (when `fixed` is not empty), boundary vertices and vertices
/// without a normal stay where they are. step must be in (0, 1]. With max_move > 0, a vertex whose
/// total move is longer is moved by max_move in the same direction: on a mesh sampled unevenly on
/// purpose (long CAD triangles), relaxation would otherwise resample it rather than remove noise.
void relax_tangentially(Mesh& mesh, const MeshTopology& topology, int iterations, double step,
                        const std::vector<char>& fixed = {}, double max_move = 0);

}  // namespace meshemd
