#pragma once
/// \file transfer.h
/// Detail transfer (paper §6.2, Eq. 20-21; docs/transfer.md): the detail d = sum_{i<=k} f_i of
/// the source's signal is added to the target's signal, s'_2 = s_2 + d, and the target is
/// rebuilt from s'_2. Meshes of the same connectivity correspond vertex by vertex (Eq. 21 as
/// printed). Aligned meshes of any other connectivity correspond through the closest points of
/// the target's vertices on the source's base (the source rebuilt without the detail, which
/// has the source's vertices: correspondence.h), interpolated barycentrically and scaled with
/// the reconstruction's position weights to the target's resolution (DetailScaling); a check
/// that the target fits the source or its base refuses targets that do not.
#include <Eigen/Core>
#include <functional>
#include <string>

#include "meshemd/decompose/decomposition.h"
#include "meshemd/decompose/emd.h"
#include "meshemd/errors.h"
#include "meshemd/mesh.h"
#include "meshemd/reconstruct/reconstruct.h"
#include "meshemd/transfer/correspondence.h"

namespace meshemd {

/// How the source's detail values and the reconstruction's position weights follow the
/// target's resolution through the correspondence (docs/transfer.md, "Resolution").
enum class DetailScaling {
  /// Default. With a = (mean vertex area of the target) / (mean vertex area of the base, or of
  /// the source if the target lies nearer to it on average), the interpolated detail is
  /// multiplied by a, and μ and ν of the target's reconstruction too.
  /// The signal is Δv·n = 4 A H (docs/method.md §2) and the energy of Eq. 16 on a finer mesh
  /// weighs its Laplacian rows by A² against the positions' μ², so both scale with A: a target
  /// of any resolution then gets the surface that a target of the source's resolution gets.
  /// (Per-vertex area ratios were measured and are worse: the base's and a remeshed target's
  /// vertex areas vary independently.)
  Resolution,
  /// The interpolated values as they are, μ and ν as given.
  None,
};
/// "resolution" / "none". \throw InvalidInput for other names.
DetailScaling parse_detail_scaling(const std::string& name);
const char* detail_scaling_name(DetailScaling scaling);

/// Which correspondence a transfer uses.
enum class TransferMapping {
  Auto,          ///< by vertex index when the faces are the same (Eq. 20-21), else closest points
  ClosestPoint,  ///< closest points always (also for the same connectivity)
};

struct TransferOptions {
  EmdOptions emd;  ///< the source's decomposition; emd.levels is k of Eq. 20
  ReconstructionOptions reconstruction;
  ReconstructionTarget target = ReconstructionTarget::Delta;
  MisfitOptions misfit;  ///< applies to the closest-point correspondence only
  DetailScaling scaling = DetailScaling::Resolution;
  TransferMapping mapping = TransferMapping::Auto;
  /// Empty if valid, else what is wrong (the first of emd, reconstruction, misfit).
  std::string validate() const;
};

/// Stages as they start ("operators", "signal", "emd", "base", "correspondence", "reconstruct") and
/// the decomposition's sifting steps, for progress and timings.
struct TransferProgress {
  std::function<void(const std::string&)> stage;
  EmdProgress emd;
};

struct TransferResult {
  Mesh mesh;                       ///< the target's faces, new positions
  Eigen::VectorXd signal;          ///< s'_2 on the target
  Eigen::VectorXd detail;          ///< d on the target (interpolated and scaled, or the source's own)
  Decomposition decomposition;     ///< of the source's signal
  bool same_connectivity = false;  ///< the vertex-by-vertex path (no correspondence) was taken
  /// Closest points: the source's base, the source rebuilt from its signal without the detail
  /// (s_1 - d), which the target's vertices are corresponded to (empty when same_connectivity).
  Mesh base;
  /// Of each target vertex against the nearer of the source and the base (its distance, in the
  /// source's diagonals, and the normal at its closest point); not measured when
  /// same_connectivity.
  MisfitReport misfit;
  /// Closest points: the target's mean vertex area over that of the base or, if the target
  /// lies nearer to the source on average, of the source (1 when same_connectivity).
  double area_ratio = 1;
  bool area_reference_is_source = false;  ///< which of the two area_ratio refers to
  /// The μ and ν the target was rebuilt with (options.reconstruction's, times area_ratio with
  /// DetailScaling::Resolution).
  double mu = 0, nu = 0;
};

/// The target does not fit the source (MisfitReport::aligned is false).
class MisfitError : public InvalidInput {
 public:
  MisfitError(const std::string& what, MisfitReport report) : InvalidInput(what), report_(std::move(report)) {}
  const MisfitReport& report() const { return report_; }

 private:
  MisfitReport report_;
};

/// True if the two meshes have the same number of vertices and the same faces.
bool same_connectivity(const Mesh& a, const Mesh& b);

/// Transfers the source's detail onto the target. The misfit is checked after the source's
/// decomposition and base (it is measured against the nearer of the source and the base).
/// \throw MisfitError if the closest-point correspondence is used and the target does not fit
/// (the message names the measured misfit and the threshold); InvalidInput for invalid meshes
/// or options; SolverError as the reconstruction does.
TransferResult transfer_detail(const Mesh& source, const Mesh& target, const TransferOptions& options = {},
                               const TransferProgress& progress = {});
/// The same with the source's decomposition given (one decomposition for many targets): an
/// emd() or fpmd() of the source's signal; options.emd is then used for its levels only.
/// \throw InvalidInput also if the decomposition is not of #V_source values.
TransferResult transfer_detail(const Mesh& source, const Decomposition& source_decomposition, const Mesh& target,
                               const TransferOptions& options = {}, const TransferProgress& progress = {});

}  // namespace meshemd
