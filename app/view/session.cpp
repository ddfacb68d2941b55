#include "view/session.h"

#include <chrono>

#include "meshemd/errors.h"
#include "meshemd/filter/filter.h"
#include "meshemd/operations/denoise.h"

namespace meshemd::view {

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// The decomposition under the session's policy (the member is made before the body runs).
DecomposedSurface decompose_for_view(Mesh mesh, const SessionOptions& options) {
  const ScopedExecutionPolicy policy(options.execution);
  if (const Value* m = find_argument(options.decomposition, "method");
      m && std::holds_alternative<std::string>(*m) && std::get<std::string>(*m) == "coords")
    throw InvalidArgument("method", "coords is not shown by the viewer (it filters the signal: emd or fpmd)");
  return DecomposedSurface(std::move(mesh), options.decomposition);
}

}  // namespace

Session::Session(Mesh mesh, const SessionOptions& options)
    : options_(options), surface_(decompose_for_view(std::move(mesh), options)) {
  // The filter defaults are checked as a request's are (a region of one vertex); the first
  // solve may build the Woodbury capacitance (open meshes): paid here, not by the first request.
  filter({{"gains", std::vector<double>(static_cast<std::size_t>(levels()), 1.0)},
          {"region_vertices", std::vector<int>{0}}});
  reset();
}

double Session::blend_width() const {
  const Parameter& p = find_parameter(filter_parameters(), "blend_width");
  if (const Value* w = find_argument(options_.filter_defaults, "blend_width")) return real_value(p, *w);
  return std::stod(p.default_text);
}

std::vector<std::string> Session::field_names() const {
  std::vector<std::string> names{"signal"};
  for (int k = 1; k <= levels(); ++k) names.push_back("imf" + std::to_string(k));
  names.push_back("residue");
  return names;
}

const Eigen::VectorXd& Session::field(const std::string& name) const {
  const Decomposition& d = decomposition();
  if (name == "signal") return d.input;
  if (name == "residue") return d.residue;
  for (int k = 1; k <= levels(); ++k)
    if (name == "imf" + std::to_string(k)) return d.imfs[static_cast<std::size_t>(k - 1)];
  throw RequestError("unknown field '" + name + "' (signal, imf1..imf" + std::to_string(levels()) + ", residue)");
}

std::vector<std::pair<std::string, std::vector<double>>> Session::presets() const {
  std::vector<std::pair<std::string, std::vector<double>>> out;
  for (const std::string& name : preset_names()) out.emplace_back(name, preset_gains(name, levels()));
  return out;
}

const Eigen::MatrixXd& Session::filter(const Arguments& arguments) {
  Arguments args = arguments;
  for (const Argument& a : options_.filter_defaults)
    if (!find_argument(args, a.name)) args.push_back(a);
  const auto t0 = std::chrono::steady_clock::now();
  const ScopedExecutionPolicy policy(options_.execution);
  std::vector<FilterResult> results = surface_.filter(args);
  if (results.size() != 1) throw InvalidArgument("gains", "the viewer shows one filter at a time: give one");
  positions_ = std::move(results.front().V);
  stats_ = {seconds_since(t0), results.front().cg_iterations, 1.0, std::string()};
  return positions_;
}

const Eigen::MatrixXd& Session::denoise(const Arguments& arguments) {
  const auto t0 = std::chrono::steady_clock::now();
  const ScopedExecutionPolicy policy(options_.execution);
  DenoiseOutcome out = meshemd::denoise(input(), arguments);
  if (out.mesh.V.rows() != input().V.rows() || out.mesh.F != input().F)
    throw SolverError("denoising changed the mesh's connectivity");  // the page keeps the faces
  positions_ = std::move(out.mesh.V);
  stats_ = {seconds_since(t0), 0, out.pipeline.kept, out.notes.empty() ? std::string() : out.notes.front()};
  return positions_;
}

const Eigen::MatrixXd& Session::reset() {
  positions_ = input().V;
  stats_ = {};
  return positions_;
}

}  // namespace meshemd::view
