#pragma once
/// \file normal_filter.h
/// Edge-preserving filters of face normals: the normal-filtering stage of two-stage denoising
/// (bilateral normal filtering, Zheng et al. 2011; joint bilateral filtering with a guide,
/// Zhang et al. 2015), used by the feature detector, the vertex update and the guided method
/// (docs/denoise.md).
#include <Eigen/Core>

#include "meshemd/mesh.h"
#include "meshemd/operators/topology.h"

namespace meshemd {

/// Face normals after `iterations` passes of bilateral normal filtering over face neighbours
/// sharing a vertex: n'_f = normalize(sum_g A_g W_s(|c_f - c_g|) W_r(|n_f - n_g|) n_g), with
/// W_s(d) = exp(-d^2 / (2 h^2)), h the mean edge length, and W_r(d) = exp(-d^2 / (2 sigma^2));
/// the range weight uses the normals of the current pass.
Eigen::MatrixXd filtered_face_normals(const Mesh& mesh, const MeshTopology& topology, int iterations, double sigma);

/// Joint bilateral filtering of the face normals `normals` (#F by 3, unit) with the range
/// weight taken from the fixed guide normals `guide` (#F by 3): as filtered_face_normals with
/// W_r(|g_f - g_g|) in place of W_r(|n_f - n_g|), for `iterations` passes. A guide whose
/// normals split at the sharp edges keeps the passes from averaging across them, however many
/// there are (static guidance).
Eigen::MatrixXd guided_face_normals(const Mesh& mesh, const MeshTopology& topology, const Eigen::MatrixXd& normals,
                                    const Eigen::MatrixXd& guide, int iterations, double sigma);

/// Median of |n_f - n_g| over the pairs of faces sharing a vertex: a robust measure of the
/// normal noise (flat and smooth regions dominate the median, sharp edges do not). 0 for a
/// mesh without such pairs.
double median_normal_difference(const Mesh& mesh, const MeshTopology& topology);

}  // namespace meshemd
