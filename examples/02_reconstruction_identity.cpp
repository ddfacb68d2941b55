// Example 2: how far each reconstruction target moves a mesh when the signal is left
// unchanged (s' = s), with and without the projected boundary rows, and how much the boundary
// moves with ν = 1 against ν = μ (docs/method.md §5). Prints a Markdown table; docs/reconstruction.md
// quotes it. Usage: meshemd_example_reconstruction MESH...
#include <cstdio>

#include "meshemd/meshemd.h"

int main(int argc, char** argv) {
  using namespace meshemd;
  std::printf("| mesh | #V | #B | target | boundary rows | ν | mean | max | boundary mean | boundary max | CG it. |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (int a = 1; a < argc; ++a) {
    const MeshFile file = read_mesh(argv[a]);
    const SurfaceOperators ops = build_surface_operators(file.mesh);
    const double h = ops.mean_edge_length;
    std::string name = argv[a];
    name = name.substr(name.find_last_of('/') + 1);
    for (ReconstructionTarget target : {ReconstructionTarget::Delta, ReconstructionTarget::Paper})
      for (BoundaryRows proj : {BoundaryRows::NormalPlane, BoundaryRows::NormalLine, BoundaryRows::Plain})
        for (double nu : {1.0, 0.1}) {
          if (ops.boundary_vertices.empty() && (proj != BoundaryRows::NormalPlane || nu != 1.0)) continue;
          ReconstructionOptions o;
          o.boundary_rows = proj;
          o.nu = nu;
          const SurfaceReconstructor rec(file.mesh, ops, o);
          const Eigen::MatrixXd V = rec.reconstruct(rec.signal(), target);
          const DisplacementStats d = displacement_stats(file.mesh.V, V, ops.boundary_vertices);
          std::printf("| %s | %d | %zu | %s | %s | %.2g | %.3g | %.3g | %.3g | %.3g | %d |\n", name.c_str(),
                      file.mesh.num_vertices(), ops.boundary_vertices.size(), target_name(target),
                      boundary_rows_name(proj), nu, d.mean / h, d.max / h, d.boundary_mean / h, d.boundary_max / h,
                      rec.last_stats().cg_iterations);
        }
  }
  return 0;
}
