// Read -> operators -> mean-curvature signal -> EMD -> reconstruction on small meshes: results
// finite or one of the library's errors.
#include <cstdlib>

#include "fuzz_input.h"
#include "meshemd/decompose/emd.h"
#include "meshemd/errors.h"
#include "meshemd/io/mesh_io.h"
#include "meshemd/operators/signal.h"
#include "meshemd/operators/surface_operators.h"
#include "meshemd/reconstruct/reconstruct.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = meshemd::fuzz::input_file(data, size);
  try {
    const meshemd::MeshFile f = meshemd::read_mesh(path);
    const meshemd::Mesh& m = f.mesh;
    if (m.num_faces() == 0 || m.num_vertices() > 3000) return 0;  // small meshes keep runs fast
    const meshemd::SurfaceOperators ops = meshemd::build_surface_operators(m);
    const Eigen::VectorXd s = meshemd::mean_curvature_signal(ops, m.V);
    if (!s.allFinite()) std::abort();
    meshemd::EmdOptions o;
    o.levels = 2;
    o.max_sift = 10;
    o.execution.threads = 1;
    const meshemd::Decomposition d = meshemd::emd(ops, s, o);
    Eigen::VectorXd sum = d.residue;
    double largest = s.cwiseAbs().maxCoeff() + d.residue.cwiseAbs().maxCoeff();
    for (const auto& imf : d.imfs) {
      if (!imf.allFinite()) std::abort();
      sum += imf;
      largest += imf.cwiseAbs().maxCoeff();
    }
    // The decomposition is exact: the IMFs and the residue sum to the signal, up to the
    // rounding of the largest terms summed (on ill-conditioned meshes the IMFs can dwarf the
    // signal; the library notes that in its diagnostics).
    if (!((sum - s).cwiseAbs().maxCoeff() <= 1e-12 * (1.0 + largest))) std::abort();
    meshemd::ReconstructionOptions ro;
    ro.execution.threads = 1;
    const meshemd::SurfaceReconstructor rec(m, ops, ro);
    const Eigen::MatrixXd V = rec.reconstruct(s, meshemd::ReconstructionTarget::Delta);
    if (!V.allFinite()) std::abort();
  } catch (const meshemd::IOError&) {
  } catch (const meshemd::InvalidInput&) {
  } catch (const meshemd::SolverError&) {
  }
  return 0;
}
