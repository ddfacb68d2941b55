#pragma once
// The state of one `meshemd view` session, without HTTP: the mesh and one decomposition of its
// signal with its reconstruction's factorisation (meshemd/operations/filter.h), built once;
// each filter request is then solves only. Not thread-safe: the server serialises the calls.
#include <Eigen/Core>
#include <string>
#include <utility>
#include <vector>

#include "meshemd/execution_policy.h"
#include "meshemd/mesh.h"
#include "meshemd/operations/filter.h"
#include "meshemd/operations/parameters.h"
#include "view/requests.h"

namespace meshemd::view {

struct SessionOptions {
  Arguments decomposition;    // decomposition_parameters() by name (method emd or fpmd); the rest default
  Arguments filter_defaults;  // filter_parameters() a request gets unless it names them (`view --blend-width`)
  ExecutionPolicy execution = ExecutionPolicy::owning_process();  // installed around every call
};

// What the last filter or denoise request cost.
struct SolveStats {
  double seconds = 0;     // inside the session (gains, reconstruction)
  int cg_iterations = 0;  // of the reconstruction (0 for denoising)
  double noise_kept = 1;  // denoising: the share of its move the noise bound kept (DenoiseResult::kept)
  std::string note;       // denoising: the library's note where the result is not the method's own
};

class Session {
 public:
  // Decomposes the mesh (the work of `meshemd filter` before its first filter) and filters
  // once with unit gains so that the first request costs what every later one does. \throw
  // InvalidArgument naming the parameter, InvalidInput, SolverError, ResourceError.
  Session(Mesh mesh, const SessionOptions& options);

  const Mesh& input() const { return surface_.mesh(); }
  // Positions of the surface shown: the input until a filter or denoise request succeeds.
  const Eigen::MatrixXd& positions() const { return positions_; }
  // The mesh shown (current positions, the input's faces).
  Mesh current() const { return Mesh{positions_, input().F}; }
  int levels() const { return static_cast<int>(decomposition().imfs.size()); }
  double mean_edge_length() const { return surface_.mean_edge_length(); }
  const SessionOptions& options() const { return options_; }
  const DecomposedSurface& surface() const { return surface_; }
  const Decomposition& decomposition() const { return surface_.decomposition(); }
  // The decomposition's parameters as they ran, by name.
  const std::vector<std::pair<std::string, std::string>>& settings() const { return surface_.settings(); }

  // A painted region's blend width unless a request gives one (mean edge lengths).
  double blend_width() const;

  // Field names: "signal", "imf1".."imfK", "residue".
  std::vector<std::string> field_names() const;
  // \throw RequestError for another name.
  const Eigen::VectorXd& field(const std::string& name) const;

  // Presets (meshemd/filter/filter.h) for this decomposition's IMF count.
  std::vector<std::pair<std::string, std::vector<double>>> presets() const;

  // New positions for one filter (filter_parameters() by name: gains or a preset, target, a
  // region with outside gains), with the session's filter_defaults it does not name. \throw
  // InvalidArgument for a bad argument or more than one filter. On an exception the state is
  // unchanged.
  const Eigen::MatrixXd& filter(const Arguments& arguments);
  // The input denoised (meshemd denoise with these arguments) becomes the surface shown. Filters still
  // act on the input's decomposition.
  const Eigen::MatrixXd& denoise(const Arguments& arguments);
  // The input's positions again.
  const Eigen::MatrixXd& reset();
  const SolveStats& last_stats() const { return stats_; }

 private:
  SessionOptions options_;
  DecomposedSurface surface_;
  Eigen::MatrixXd positions_;
  SolveStats stats_;
};

}  // namespace meshemd::view
