#include "host_work.h"

#include <cmath>

#include "meshemd/meshemd.h"

namespace meshemd_host {

namespace {
double checksum(const meshemd::Decomposition& d) {
  double c = 0;
  for (std::size_t k = 0; k < d.imfs.size(); ++k)
    for (Eigen::Index i = 0; i < d.imfs[k].size(); ++i) c += static_cast<double>((i % 97) + 1) * (k + 1) * d.imfs[k][i];
  return c;
}
double sum_error(const meshemd::Decomposition& d) {
  Eigen::VectorXd sum = d.residue;
  for (const Eigen::VectorXd& f : d.imfs) sum += f;
  return (sum - d.input).cwiseAbs().maxCoeff() / d.input.cwiseAbs().maxCoeff();
}
}  // namespace

WorkResult run_work(const std::string& mesh_path) {
  using namespace meshemd;
  const Mesh mesh = loop_subdivide(read_mesh(mesh_path).mesh, 1);
  const SurfaceOperators ops = build_surface_operators(mesh);
  const Eigen::VectorXd s = mean_curvature_signal(ops, mesh.V);
  WorkResult r;
  r.vertices = mesh.num_vertices();
  const Decomposition e = emd(ops, s);
  r.emd_sum_error = sum_error(e);
  r.emd_checksum = checksum(e);
  FpmdOptions fo;
  fo.tau = 0.3;
  const Decomposition f = fpmd(ops, s, detect_features(mesh, ops.topology), fo);
  r.fpmd_sum_error = sum_error(f);
  r.fpmd_checksum = checksum(f);
  const SurfaceReconstructor rec(mesh, ops);
  const Eigen::MatrixXd V = rec.reconstruct(f.residue, ReconstructionTarget::Delta);
  r.reconstruction_checksum = V.sum();
  return r;
}

}  // namespace meshemd_host
