#pragma once
/// \file operations/filter.h
/// Decomposition and filter design as the front door (`meshemd decompose`, `meshemd filter`,
/// Python `decompose(...).filter(...)`, the viewer's session): a DecomposedSurface holds one
/// decomposition of a mesh's signal (EMD, FPMD with the features held, or coordinate EMD) and
/// one factorisation of its reconstruction, and filters it any number of times (Eq. 19, Fig. 10;
/// docs/filters.md). Every parameter is declared once here (decomposition_parameters(),
/// filter_parameters()) and checked here.
#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "meshemd/decompose/coordinate_emd.h"
#include "meshemd/decompose/decomposition.h"
#include "meshemd/mesh.h"
#include "meshemd/operations/parameters.h"
#include "meshemd/reconstruct/reconstruct.h"

namespace meshemd {

/// The decomposition's parameters (method, its parameters, the features held, the reconstruction).
const std::vector<Parameter>& decomposition_parameters();
/// A filter's parameters: gains or presets (each may be given more than once: one result each),
/// and a region with the gains outside it.
const std::vector<Parameter>& filter_parameters();

/// Progress of a decomposition: the stage ("operators", "signal", "features", "emd", "fpmd",
/// "factorize"), and for emd/fpmd the IMF or level, the sifting iteration (1 for fpmd) and the
/// SD (the maxima for fpmd).
using DecompositionProgress = std::function<void(const std::string& stage, int level, int iteration, double value)>;

struct FilterResult {
  std::string name;              ///< the preset's name, or the gains as given ("1,2.5,1")
  std::vector<double> gains;     ///< the gains applied (inside the region, with a region)
  Eigen::MatrixXd V;             ///< the filtered positions (#V by 3)
  Eigen::VectorXd signal;        ///< the filtered signal (emd, fpmd: the gains actually applied)
  double mean_displacement = 0;  ///< of V from the input, in mean edge lengths
  int cg_iterations = 0;
};

class DecomposedSurface {
 public:
  /// Decomposes `mesh` as `arguments` say (decomposition_parameters(); the rest default).
  /// `features`: "auto" | "none" | vertex indices (fpmd). \throw InvalidArgument naming the
  /// parameter for a bad argument, InvalidInput for a bad mesh.
  DecomposedSurface(Mesh mesh, const Arguments& arguments, const DecompositionProgress& progress = {});
  ~DecomposedSurface();
  DecomposedSurface(DecomposedSurface&&) noexcept;
  DecomposedSurface& operator=(DecomposedSurface&&) noexcept;

  const Mesh& mesh() const;
  const std::string& method() const;
  /// The levels requested: every gain tuple has this many gains.
  int levels() const;
  const Eigen::VectorXd& signal() const;       ///< emd, fpmd
  const Decomposition& decomposition() const;  ///< emd, fpmd (\throw InvalidInput for coords)
  /// coords (\throw InvalidInput otherwise): of the coordinates minus offset().
  const CoordinateDecomposition& coordinates() const;
  const std::vector<int>& features() const;       ///< fpmd: the feature vertices
  const std::vector<int>& held_vertices() const;  ///< fpmd: the vertices held in place
  double mean_edge_length() const;
  /// The value of every decomposition parameter as it ran, by name.
  const std::vector<std::pair<std::string, std::string>>& settings() const;

  /// One result per --gains / --preset given, in the order given (filter_parameters()).
  /// \throw InvalidArgument for a bad argument (a gain count other than levels()).
  std::vector<FilterResult> filter(const Arguments& arguments) const;
  /// Positions rebuilt from an edited signal (emd, fpmd), with the decomposition's target
  /// unless one is given. The first call factorises; later ones solve only.
  Eigen::MatrixXd reconstruct(const Eigen::VectorXd& signal,
                              std::optional<ReconstructionTarget> target = std::nullopt) const;
  /// The meshes of Fig. 3: IMF k + the residue for each k, and the residue (emd, fpmd: rebuilt;
  /// coords: summed), with their signals (empty for coords).
  std::vector<std::pair<std::string, std::pair<Eigen::MatrixXd, Eigen::VectorXd>>> level_meshes() const;
  /// The reconstruction (its factorisation made on first use), of the mesh centred at its
  /// bounding box's centre: its positions are those of the results minus offset().
  const SurfaceReconstructor& reconstructor() const;
  /// What every result adds back: the input's bounding-box centre, which the decomposition and
  /// the reconstruction work without (translation invariance far from the origin).
  const Eigen::RowVector3d& offset() const;
  /// Numeric factorisations of the reconstruction so far (0 before the first filter of emd).
  std::int64_t factorizations() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace meshemd
