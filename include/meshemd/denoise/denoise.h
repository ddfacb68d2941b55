#pragma once
/// \file denoise.h
/// Feature-preserving smoothing and denoising (paper §6.3; docs/method.md §7) and the two baselines the
/// paper compares against (docs/method.md §8).
#include <string>
#include <vector>

#include "meshemd/decompose/fpmd.h"
#include "meshemd/denoise/detail_gate.h"
#include "meshemd/denoise/features.h"
#include "meshemd/denoise/tangential_relaxation.h"
#include "meshemd/denoise/vertex_update.h"
#include "meshemd/mesh.h"
#include "meshemd/metrics/noise_level.h"
#include "meshemd/reconstruct/reconstruct.h"

namespace meshemd {

/// Where the feature vertices come from.
enum class FeatureSource { Auto, None, Given };

/// What the vertex update's target normals are filtered from (docs/denoise.md).
enum class VertexUpdateNormals {
  /// Bilateral normal filtering of the reconstructed mesh's own face normals.
  Bilateral,
  /// The noisy mesh's face normals, joint-bilateral filtered (guided_face_normals) with a fixed
  /// guide: the reconstructed mesh's face normals after `guide_iterations` bilateral passes.
  /// FPMD's feature-preserving residue tells the filter where not to average.
  Guided,
};

/// Where the noise bound's sigma comes from (docs/denoise.md, "The noise bound").
enum class NoiseBound {
  Estimated,  ///< estimate_noise_level of the input
  Given,      ///< NoiseBoundOptions::sigma
  None,       ///< no bound
};

/// The vertex update (not in the paper; docs/denoise.md, step 6): `iterations` steps fitting the
/// faces to normals filtered again (fit_vertices_to_normals): `normal_iterations` passes of
/// bilateral normal filtering with the range width sigma_scale x the median normal difference of
/// the mesh it filters (median_normal_difference, a measure of the noise left), clamped to
/// [sigma_floor, normal_sigma]; with sigma_scale 0, the fixed normal_sigma. Fandisk (means of
/// seeds 1-3): K = 0.05 1.27°/0.35e-3 with the fixed 0.35, 0.94°/0.21e-3 with the adaptive width.
struct VertexUpdateOptions {
  int iterations = 20;
  int normal_iterations = 10;
  double normal_sigma = 0.35;
  double sigma_scale = 2.0;
  double sigma_floor = 0.1;
  VertexUpdateNormals normals = VertexUpdateNormals::Bilateral;
  /// Guided: bilateral normal filtering passes of the reconstruction's normals that make the
  /// guide (range width as the vertex update's).
  int guide_iterations = 10;
  std::string validate() const;
};

/// The tangential relaxation (relax_tangentially; not in the paper; docs/denoise.md, step 8):
/// `iterations` steps of `step` x the in-surface part of the umbrella vector, feature vertices
/// held, its move scaled by the share the noise bound kept (a clean mesh stays). It removes the
/// part of the noise that lies along the surface, which the vertex update, moving along normals,
/// leaves. No vertex slides further than max_move x sigma x the mean edge length, sigma the noise
/// bound's (measured for this when there is no bound).
struct TangentialOptions {
  int iterations = 1;
  double step = 0.5;
  double max_move = 2.0;
  std::string validate() const;
};

/// The noise bound (a discrepancy principle, not in the paper; docs/denoise.md): the result moves
/// the vertices, in root mean square, by at most factor x sigma x the input's mean edge length,
/// sigma the input's noise (estimated, or `sigma`). A larger move is scaled down towards the
/// input; with no vertex measurable (estimate_noise_level's `measured` 0) there is no bound. A
/// clean mesh measures sigma ~ 0 and stays; the noisy table meshes move by 0.92-1.06 sigma and are
/// not bound. No vertex may move further than vertex_factor x sigma x the mean edge length:
/// Gaussian noise of sigma moves a vertex beyond 6 sigma with a probability of about 1e-7, so a
/// vertex that moved further is an artefact, such as the reconstruction makes on triangles near
/// degenerate (blade with noise K = 0.05: a vertex 29 mean edges away). When at most 1 % of the
/// vertices went further they are held there and the RMS bound scales the rest; otherwise the
/// whole move is scaled to the RMS bound first (which keeps a smooth move smooth), then held.
struct NoiseBoundOptions {
  NoiseBound source = NoiseBound::Estimated;
  double sigma = 0;  ///< Given: sigma in mean edge lengths of the input (the K of add_gaussian_noise)
  double factor = 1.5;
  double vertex_factor = 6.0;
  NoiseLevelOptions level;  ///< how the input's noise is measured
  /// Estimated: fewer measured vertices than this and the estimate is not trusted (on a coarse
  /// clean mesh every fit spans its corners: a 12-triangle cube measures 1.1 mean edges); the
  /// input is then returned as it is, and DenoiseResult::noise_unmeasurable says why.
  int min_measured = 100;
  std::string validate() const;
};

/// Defaults (the `cad` preset) differ from the paper's where measurement says so
/// (docs/denoise.md; fandisk, K = 0.1): t = 0.6, λ = 1 (soft feature constraints that hold:
/// residue correlation with the clean signal 0.92 instead of 0.81), weight floor 0.03, μ = 5 (with
/// μ = 0.1 low-frequency errors of the residue move the whole surface), and 20 vertex-update steps
/// after the reconstruction (not in the paper: fandisk K = 0.1 4.46°/0.80e-3 without,
/// 1.41°/0.33e-3 with, means of seeds 1-3). τ = 0.6 is FPMD's default: the paper's CAD value 0.3
/// is better for FPMD alone, 0.6 with the vertex update after it. μ and τ were chosen on CAD
/// meshes outside the quality table (docs/denoise.md, "The reconstruction's μ and FPMD's τ").
struct DenoiseOptions {
  /// levels 3, t 0.6, τ 0.6, λ 1, weight floor 0.03, and the soft constraints towards the
  /// level r_{k-1} instead of the original g: with λ = 1 the original's noise at the features
  /// stays in every level (fandisk K = 0.3 5.61° with the original, 5.27° with the level, means
  /// of seeds 1-3; blade, outside the table, K = 0.1 19.81° and 17.75°; docs/denoise.md).
  FpmdOptions fpmd = [] {
    FpmdOptions o;
    o.t = 0.6;
    o.tau = 0.6;
    o.lambda = 1.0;
    o.weight_floor = 0.03;
    o.feature_target = FpmdSignal::Level;
    return o;
  }();
  ReconstructionOptions reconstruction = [] {  ///< μ 5, ν 1
    ReconstructionOptions o;
    o.mu = 5.0;
    return o;
  }();
  ReconstructionTarget target = ReconstructionTarget::Paper;
  FeatureSource features = FeatureSource::Auto;
  FeatureOptions feature_options;
  /// Feature-aware normal update before reconstruction (our reading of the garbled Eq. 22):
  /// n'_i = normalize(sum_{j in {i} u N(i)} A_j n_j), over feature neighbours only when v_i
  /// is a feature vertex, with n_j the vertex normals of the filtered face normals.
  bool update_normals = true;
  int passes = 1;  ///< FPMD + reconstruction repeated on the result
  /// With passes > 1 and features: detect the features again on each later pass's input (the
  /// previous pass's result) instead of keeping the first pass's (paper §6.5: at high noise the
  /// detector fails on the noisy mesh; docs/denoise.md, "Beyond the paper").
  bool redetect_features = false;
  /// Beyond the paper (§6.5; docs/denoise.md, "Beyond the paper"): when the input's measured noise
  /// σ̂ (or noise_sigma, when given) is at least high_noise_sigma mean edge lengths, this many more
  /// passes follow, each with the features detected again on the previous pass's result (where the
  /// detector, which fails on a very noisy mesh, works again). `cad`: one more pass from σ̂ 0.25
  /// (K = 0.3 gives 0.27-0.30, K = 0.2 0.20-0.23): fandisk K = 0.3 5.27° -> 3.40°.
  int high_noise_passes = 1;
  double high_noise_sigma = 0.25;
  /// Vertex update after the reconstruction (step 6, not in the paper).
  VertexUpdateOptions vertex_update;
  /// Tangential relaxation after the vertex update and the noise bound (step 8, not in the paper).
  TangentialOptions tangential;
  /// The noise bound (step 7, not in the paper).
  NoiseBoundOptions noise_bound;
  /// The detail gate (step 9, not in the paper; detail_gate.h; `scan` turns it on): each vertex
  /// takes back the share of its move that removed detail rather than noise, judged by the
  /// residual's local whiteness. On clean organic meshes the bound alone still moves the normals
  /// by several degrees (camel 3.0°, elephant 6.9°); docs/denoise.md, "The detail gate".
  DetailGateOptions detail_gate;
  /// Threads and process-wide settings of the whole call (those of `fpmd` and `reconstruction`
  /// are not used under it).
  ExecutionPolicy execution;
  std::string validate() const;
};

/// Named parameter sets (measured in docs/denoise.md, means of seeds 1-3 at K = 0.1).
/// `Cad`: the defaults above (sharp features detected). `Flat`: piecewise-planar CAD models
/// (octahedron, cube): as `Cad` with τ = 0.3, and 80 vertex-update steps fitting normals
/// filtered 80 times with the fixed range width 0.3, which flattens the low-frequency waviness
/// the reconstruction leaves on planar faces (octahedron 0.72° with `Cad`, 0.21° with `Flat`)
/// but bends curved patches (fandisk 1.41° -> 4.3°). `Scan`: organic, scanned surfaces without
/// sharp features: no features, τ = 0.3, μ = 3, 5 vertex-update steps on normals filtered twice
/// with the fixed range width 0.35 (bunny00, armadillo), and the detail gate. `Flat` and `Scan` read Eq. 12-15 as
/// level_everywhere() (fpmd.h): measured better for their settings (blade K = 0.05, flat:
/// 11.8° against 21.3° with the library's readings; docs/denoise.md).
enum class DenoisePreset { Cad, Flat, Scan };
DenoiseOptions denoise_preset(DenoisePreset preset);
/// The paper's pipeline alone (§6.3, steps 1-5 of docs/denoise.md): `options` without the steps
/// that are not in the paper, the vertex update and the tangential relaxation. (Its noise bound
/// is the caller's choice: the CLI and Python turn it off unless a noise level is given.)
DenoiseOptions paper_pipeline(DenoiseOptions options);
/// "cad", "flat" or "scan"; throws InvalidInput otherwise.
DenoisePreset parse_denoise_preset(const std::string& name);
/// "cad", "flat" or "scan".
const char* preset_name(DenoisePreset preset);

struct DenoiseResult {
  Mesh mesh;
  std::vector<int> features;       ///< the feature vertices used
  Decomposition decomposition;     ///< of the last pass
  double vertex_update_sigma = 0;  ///< range width the vertex update's normal filter used (last pass)
  /// The noise bound: sigma (estimated or given, in mean edge lengths; 0 without a bound), the
  /// root-mean-square move of the unbounded result in mean edge lengths, the share of that
  /// move kept (root mean square; 1 when the bound did not bind), and the vertices whose move
  /// was held at noise_bound_vertex_factor x sigma.
  double noise_sigma = 0;
  double moved = 0;
  double kept = 1;
  int held_vertices = 0;
  bool noise_bound_applied = false;  ///< the bound was checked (false: None, or nothing measurable)
  /// Estimated: fewer than min_measured vertices could be measured, and nothing moved (kept 0).
  bool noise_unmeasurable = false;
  int noise_measured = 0;  ///< the vertices the estimate measured (Estimated)
  /// The detail gate: the mean share of the move taken back, and the vertices that took back
  /// more than half of theirs (0 when the gate is off).
  double detail_taken_back = 0;
  int detail_vertices = 0;
  int passes = 1;  ///< the passes run (passes, and high_noise_passes when the noise was high)
};

/// FPMD of the signal, reconstruction from the residue r_N. `given_features` is used when
/// options.features == Given.
DenoiseResult denoise_fpmd(const Mesh& noisy, const DenoiseOptions& options,
                           const std::vector<int>& given_features = {});

/// Bilateral mesh denoising (Fleishman, Drori, Cohen-Or 2003): each vertex moves along its
/// normal by the bilateral average of its neighbours' heights over the tangent plane;
/// neighbours: the 1-ring plus every vertex within 2 sigma_c reached through such vertices. sigma_c, sigma_s in units
/// of the mean edge length rho.
struct BilateralOptions {
  double sigma_c = 0.4;   ///< spatial width / rho
  double sigma_s = 0.05;  ///< range (height) width / rho
  int iterations = 3;
};
Mesh denoise_bilateral(const Mesh& noisy, const BilateralOptions& options = {});

/// Bilateral normal filtering (Zheng, Fu, Au, Tai 2011, local scheme): the vertex update of
/// denoise_fpmd on the noisy mesh: `normal_iterations` passes of filtered_face_normals, then
/// `iterations` steps of fit_vertices_to_normals (Sun et al. 2007).
struct BilateralNormalOptions {
  /// The filter and the fit: Zheng et al.'s 20 passes at range width 0.35, 10 steps (the
  /// `guide_iterations` and `normals` of VertexUpdateOptions are not used).
  VertexUpdateOptions vertex_update = [] {
    VertexUpdateOptions o;
    o.normal_iterations = 20;
    o.iterations = 10;
    o.sigma_scale = 0;
    return o;
  }();
  /// Tangential relaxation steps after the vertex update (0: Zheng et al.'s method), with the
  /// feature vertices held: detected on the noisy mesh as denoise_fpmd does (`features` Auto),
  /// given, or none. max_move is in units of the noisy mesh's measured sigma.
  TangentialOptions tangential = [] {
    TangentialOptions o;
    o.iterations = 0;
    return o;
  }();
  NoiseLevelOptions noise_level;
  FeatureSource features = FeatureSource::None;
  FeatureOptions feature_options;
  std::string validate() const;
};
struct BilateralNormalResult {
  Mesh mesh;
  double sigma = 0;           ///< the range width used
  std::vector<int> features;  ///< the feature vertices the relaxation held
};
/// `given_features` is used when options.features == Given.
BilateralNormalResult denoise_bilateral_normal(const Mesh& noisy, const BilateralNormalOptions& options = {},
                                               const std::vector<int>& given_features = {});
/// The vertex update of `options` (its filter passes, range width and steps, the tangential
/// relaxation and its features) as bilateral normal filtering of the noisy mesh: the ablation's
/// "vertex update alone".
BilateralNormalOptions vertex_update_alone(const DenoiseOptions& options);

/// Global Laplacian smoothing with feature vertices as positional constraints (Nealen et al.
/// 2006, Liu et al. 2007): minimise ||L_u V'||^2 + sum_i w_i^2 ||v'_i - v_i||^2 with L_u the
/// uniform (umbrella) Laplacian, w = feature_weight on feature vertices and position_weight
/// elsewhere.
struct LaplacianFeatureOptions {
  double feature_weight = 10.0;
  double position_weight = 0.1;
};
Mesh denoise_laplacian_features(const Mesh& noisy, const std::vector<int>& features,
                                const LaplacianFeatureOptions& options = {});

}  // namespace meshemd
