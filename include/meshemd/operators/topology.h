#pragma once
/// \file topology.h
/// Connectivity computed once per mesh: vertex neighbours, incident faces, boundary loops,
/// connected components, and counts of the problems a user should hear about.
#include <span>
#include <vector>

#include "meshemd/mesh.h"

namespace meshemd {

struct MeshTopology {
  int num_vertices = 0;
  int num_faces = 0;
  std::vector<int> vv_offsets;  ///< CSR offsets (size #V+1) into vv
  std::vector<int> vv;          ///< 1-ring neighbours of each vertex, ascending
  std::vector<int> vf_offsets;  ///< CSR offsets (size #V+1) into vf
  std::vector<int> vf;          ///< faces incident to each vertex

  int num_edges = 0;
  int num_boundary_edges = 0;      ///< edges with one incident face
  int num_nonmanifold_edges = 0;   ///< edges with more than two incident faces
  int num_inconsistent_edges = 0;  ///< interior edges whose two faces disagree in orientation
  int num_isolated_vertices = 0;   ///< vertices used by no face
  /// Vertices whose faces form more than one fan, joined through shared edges: bow-ties, two
  /// surfaces sharing a vertex (a non-manifold vertex that no non-manifold edge shows).
  int num_nonmanifold_vertices = 0;

  std::vector<char> is_boundary;                  ///< per vertex
  std::vector<std::vector<int>> boundary_loops;   ///< closed vertex loops, in face orientation
  std::vector<int> boundary_prev, boundary_next;  ///< per vertex along its loop, -1 if interior

  std::vector<int> component;  ///< per vertex: connected component id (isolated vertices too)
  int num_components = 0;

  std::span<const int> neighbors(int i) const {
    return {vv.data() + vv_offsets[static_cast<size_t>(i)],
            static_cast<size_t>(vv_offsets[static_cast<size_t>(i) + 1] - vv_offsets[static_cast<size_t>(i)])};
  }
  std::span<const int> faces_of(int i) const {
    return {vf.data() + vf_offsets[static_cast<size_t>(i)],
            static_cast<size_t>(vf_offsets[static_cast<size_t>(i) + 1] - vf_offsets[static_cast<size_t>(i)])};
  }
};

/// \pre validate_mesh(mesh) passes.
MeshTopology build_topology(const Mesh& mesh);

/// mean_edge_length(mesh) from the adjacency, without sorting the edges again: the same edges
/// summed in the same order (by the smaller vertex, then the larger), so the same value.
double mean_edge_length(const Mesh& mesh, const MeshTopology& topology);

/// Sum over the components that have faces of g = (2 - χ - b) / 2, with χ = V - E + F and b
/// the number of boundary loops of the component. Meaningful for manifold meshes.
int genus(const MeshTopology& topology);

}  // namespace meshemd
