// Surface reconstruction (paper §5, docs/method.md §5): identity cases, an independent dense solve,
// minimality of the energy, boundary weights and reuse of the factorisation.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cstdio>
#include <random>

#include "test_helpers.h"

using namespace meshemd;

namespace {

struct Case {
  Mesh mesh;
  SurfaceOperators ops;
};

Case make(const Mesh& m) { return {m, build_surface_operators(m)}; }

double identity_error(const Case& c, ReconstructionTarget target, BoundaryRows rows, double nu = 1.0,
                      DisplacementStats* stats = nullptr) {
  ReconstructionOptions o;
  o.boundary_rows = rows;
  o.nu = nu;
  const SurfaceReconstructor rec(c.mesh, c.ops, o);
  const Eigen::MatrixXd V = rec.reconstruct(rec.signal(), target);
  const DisplacementStats d = displacement_stats(c.mesh.V, V, c.ops.boundary_vertices);
  if (stats) *stats = d;
  return d.mean / c.ops.mean_edge_length;
}

// E(V') of the header, evaluated directly.
double energy(const Case& c, const ReconstructionOptions& o, const Eigen::MatrixXd& targets, const Eigen::MatrixXd& V) {
  Eigen::MatrixXd R = c.ops.L * V - targets;
  project_boundary_rows(c.ops, o.boundary_rows, R);
  double e = R.squaredNorm();
  for (int i = 0; i < c.mesh.num_vertices(); ++i) {
    const double w = c.ops.topology.is_boundary[static_cast<size_t>(i)] ? o.nu : o.mu;
    e += w * w * (V.row(i) - c.mesh.V.row(i)).squaredNorm();
  }
  return e;
}

}  // namespace

TEST(Reconstruct, DeltaTargetGivesTheMeshBack) {
  for (const char* name : {"fandisk.off", "lion.off", "nefertiti.off", "mannequin-devil.off"}) {
    const Case c = make(test::load(name));
    for (BoundaryRows rows : {BoundaryRows::NormalPlane, BoundaryRows::NormalLine, BoundaryRows::Plain}) {
      DisplacementStats d;
      const double mean = identity_error(c, ReconstructionTarget::Delta, rows, 1.0, &d);
      EXPECT_LT(mean, 1e-9) << name << " " << boundary_rows_name(rows);
      EXPECT_LT(d.max / c.ops.mean_edge_length, 1e-8) << name << " " << boundary_rows_name(rows);
    }
  }
  const Case h = make(test::jitter(hemisphere(12, 48), 0.01, 4));
  EXPECT_LT(identity_error(h, ReconstructionTarget::Delta, BoundaryRows::NormalPlane), 1e-9);
  // A vertex in no face: only its position weight pins it, and it stays where it is.
  Mesh iso = test::load("fandisk.off");
  iso.V.conservativeResize(iso.V.rows() + 1, 3);
  iso.V.row(iso.V.rows() - 1) << 9, 9, 9;
  const Case ci = make(iso);
  const SurfaceReconstructor rec(ci.mesh, ci.ops, ReconstructionOptions{});
  const Eigen::MatrixXd V = rec.reconstruct(rec.signal(), ReconstructionTarget::Delta);
  ASSERT_TRUE(V.allFinite());
  EXPECT_LT((V - ci.mesh.V).cwiseAbs().maxCoeff() / ci.ops.mean_edge_length, 1e-8);
}

TEST(Reconstruct, PaperTargetDisplacementAndBoundaryRows) {
  // With s' = s the paper's target s n drops the tangential part of Delta(v): the mesh moves.
  // Reported (docs/method.md §5 prototype: 0.07 / 0.5 / 1.5 mean edge lengths on fandisk / lion /
  // nefertiti). Normal-line boundary rows remove the boundary's tangential part and with it
  // most of the error on open meshes; the normal-plane rows of docs/method.md §2 do not (they keep the
  // inward component), which this test reports rather than asserts.
  std::printf("  mesh                 rows           mean      max  (mean edge lengths)\n");
  const Case fandisk = make(test::load("fandisk.off"));
  DisplacementStats d;
  const double ef = identity_error(fandisk, ReconstructionTarget::Paper, BoundaryRows::NormalPlane, 1.0, &d);
  std::printf("  %-20s %-12s %8.4f %8.4f\n", "fandisk.off", "(closed)", ef, d.max / fandisk.ops.mean_edge_length);
  EXPECT_GT(ef, 0.01);
  EXPECT_LT(ef, 0.2);
  for (const char* name : {"lion.off", "nefertiti.off", "mesh_with_border.off", "mannequin-devil.off"}) {
    const Case c = make(test::load(name));
    double e[3];
    int k = 0;
    for (BoundaryRows rows : {BoundaryRows::Plain, BoundaryRows::NormalPlane, BoundaryRows::NormalLine}) {
      e[k] = identity_error(c, ReconstructionTarget::Paper, rows, 1.0, &d);
      std::printf("  %-20s %-12s %8.4f %8.4f\n", name, boundary_rows_name(rows), e[k], d.max / c.ops.mean_edge_length);
      ++k;
    }
    EXPECT_LT(e[2], 0.5 * e[0]) << name << ": normal-line rows should lower the paper-target error";
    EXPECT_LT(e[1], 1.1 * e[0]) << name;
  }
}

TEST(Reconstruct, BoundaryMovesLessWithNuOneThanWithNuEqualMu) {
  for (const char* name : {"nefertiti.off", "lion.off", "mesh_with_border.off"}) {
    const Case c = make(test::load(name));
    for (ReconstructionTarget target : {ReconstructionTarget::Paper, ReconstructionTarget::Delta}) {
      // An edited signal: band enhancement of the whole signal (s' = 1.8 s).
      auto boundary_motion = [&](double nu) {
        ReconstructionOptions o;
        o.nu = nu;
        const SurfaceReconstructor rec(c.mesh, c.ops, o);
        const Eigen::MatrixXd V = rec.reconstruct(1.8 * rec.signal(), target);
        return displacement_stats(c.mesh.V, V, c.ops.boundary_vertices).boundary_mean;
      };
      const double with_nu = boundary_motion(1.0), with_mu = boundary_motion(0.1);
      std::printf("  %-20s %-6s boundary mean: nu=1 %.4g, nu=mu %.4g\n", name, target_name(target),
                  with_nu / c.ops.mean_edge_length, with_mu / c.ops.mean_edge_length);
      EXPECT_LT(with_nu, 0.5 * with_mu) << name << " " << target_name(target);
    }
  }
}

TEST(Reconstruct, MatchesIndependentDenseLeastSquares) {
  // nefertiti (299 vertices, open): build the full 3n-unknown least-squares problem with the
  // coupled projected boundary rows and solve it densely with a QR factorisation.
  const Case c = make(test::load("nefertiti.off"));
  for (BoundaryRows rows : {BoundaryRows::NormalPlane, BoundaryRows::NormalLine}) {
    ReconstructionOptions o;
    o.boundary_rows = rows;
    o.max_woodbury_directions = 0;  // CG with M^{-1} alone
    const SurfaceReconstructor rec(c.mesh, c.ops, o);
    const Eigen::VectorXd s_new =
        rec.signal() + 0.3 * Eigen::VectorXd::Random(c.mesh.num_vertices()) * rec.signal().cwiseAbs().mean();
    const Eigen::MatrixXd targets = c.ops.normals.array().colwise() * s_new.array();
    const Eigen::MatrixXd V = rec.solve_targets(targets);

    const int n = c.mesh.num_vertices();
    const Eigen::MatrixXd L = Eigen::MatrixXd(c.ops.L);
    std::vector<Eigen::Matrix3d> P(static_cast<size_t>(n), Eigen::Matrix3d::Identity());
    const auto proj = boundary_projectors(c.ops, rows);
    for (size_t b = 0; b < proj.size(); ++b) P[static_cast<size_t>(c.ops.boundary_vertices[b])] = proj[b];
    Eigen::MatrixXd A = Eigen::MatrixXd::Zero(6 * n, 3 * n);  // unknown index: 3 * j + d
    Eigen::VectorXd b = Eigen::VectorXd::Zero(6 * n);
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector3d pt = P[static_cast<size_t>(i)] * targets.row(i).transpose();
      for (int cc = 0; cc < 3; ++cc) {
        for (int j = 0; j < n; ++j)
          if (L(i, j) != 0)
            for (int d = 0; d < 3; ++d) A(3 * i + cc, 3 * j + d) = L(i, j) * P[static_cast<size_t>(i)](cc, d);
        b[3 * i + cc] = pt[cc];
        const double w = c.ops.topology.is_boundary[static_cast<size_t>(i)] ? o.nu : o.mu;
        A(3 * n + 3 * i + cc, 3 * i + cc) = w;
        b[3 * n + 3 * i + cc] = w * c.mesh.V(i, cc);
      }
    }
    const Eigen::VectorXd x = A.colPivHouseholderQr().solve(b);
    double err = 0;
    for (int i = 0; i < n; ++i)
      for (int d = 0; d < 3; ++d) err = std::max(err, std::abs(x[3 * i + d] - V(i, d)));
    EXPECT_LT(err / c.ops.mean_edge_length, 1e-8) << boundary_rows_name(rows);
    EXPECT_GT(rec.last_stats().cg_iterations, 2);  // PCG with M^{-1} needs many steps here
    // Default options: the first direct solve has not converged, so the Woodbury capacitance
    // is built, and from then on the solve is exact at once.
    ReconstructionOptions d;
    d.boundary_rows = rows;
    const SurfaceReconstructor wb(c.mesh, c.ops, d);
    const Eigen::MatrixXd Vf = wb.solve_targets(targets);
    EXPECT_LE(wb.last_stats().cg_iterations, d.woodbury_after_cg_iterations + 2);
    EXPECT_LT((Vf - V).cwiseAbs().maxCoeff() / c.ops.mean_edge_length, 1e-8) << boundary_rows_name(rows);
    const Eigen::MatrixXd Vw = wb.solve_targets(targets);
    EXPECT_LE(wb.last_stats().cg_iterations, 2);
    EXPECT_LT(wb.last_stats().relative_residual, 1e-12);
    EXPECT_LT((Vw - V).cwiseAbs().maxCoeff() / c.ops.mean_edge_length, 1e-8) << boundary_rows_name(rows);
    EXPECT_EQ(wb.factorizations(), 1);
    // Capacitance after three CG steps with M^{-1}: then exact at once.
    d.woodbury_after_cg_iterations = 3;
    const SurfaceReconstructor later(c.mesh, c.ops, d);
    EXPECT_LT((later.solve_targets(targets) - V).cwiseAbs().maxCoeff() / c.ops.mean_edge_length, 1e-8);
    EXPECT_LE(later.last_stats().cg_iterations, 3 + 2);
    EXPECT_GE(later.last_stats().cg_iterations, 3);
  }
}

TEST(Reconstruct, SolutionMinimisesTheEnergy) {
  const Case c = make(test::load("lion.off"));
  ReconstructionOptions o;
  const SurfaceReconstructor rec(c.mesh, c.ops, o);
  const Eigen::VectorXd s_new = 2.5 * rec.signal();
  const Eigen::MatrixXd targets = c.ops.normals.array().colwise() * s_new.array();
  const Eigen::MatrixXd V = rec.solve_targets(targets);
  const double e0 = energy(c, o, targets, V);
  std::mt19937 rng(1);
  std::normal_distribution<double> g;
  for (int trial = 0; trial < 5; ++trial) {
    Eigen::MatrixXd dV(V.rows(), 3);
    for (Eigen::Index i = 0; i < dV.size(); ++i) dV.data()[i] = g(rng);
    dV *= 1e-4 * c.ops.mean_edge_length;
    EXPECT_GT(energy(c, o, targets, V + dV), e0);
    EXPECT_GT(energy(c, o, targets, V - dV), e0);
  }
  // First-order optimality: the gradient at V is ~0 relative to the gradient at the input.
  const Eigen::MatrixXd V0 = c.mesh.V;
  auto grad_norm = [&](const Eigen::MatrixXd& X) {
    Eigen::MatrixXd R = c.ops.L * X - targets;
    project_boundary_rows(c.ops, o.boundary_rows, R);
    Eigen::MatrixXd G = c.ops.L.transpose() * R;
    for (int i = 0; i < c.mesh.num_vertices(); ++i) {
      const double w = c.ops.topology.is_boundary[static_cast<size_t>(i)] ? o.nu : o.mu;
      G.row(i) += w * w * (X.row(i) - c.mesh.V.row(i));
    }
    return G.norm();
  };
  EXPECT_LT(grad_norm(V), 1e-10 * grad_norm(V0 + 0.01 * c.ops.mean_edge_length * Eigen::MatrixXd::Ones(V0.rows(), 3)));
}

TEST(Reconstruct, FactorisationIsReusedAcrossSignals) {
  const Case c = make(test::load("fandisk.off"));
  const SurfaceReconstructor rec(c.mesh, c.ops);
  EXPECT_EQ(rec.factorizations(), 1);
  const Eigen::MatrixXd a = rec.reconstruct(rec.signal(), ReconstructionTarget::Delta);
  const Eigen::MatrixXd b = rec.reconstruct(2.0 * rec.signal(), ReconstructionTarget::Delta);
  const Eigen::MatrixXd p = rec.reconstruct(0.5 * rec.signal(), ReconstructionTarget::Paper);
  EXPECT_EQ(rec.factorizations(), 1);
  EXPECT_GE(rec.solves(), 3);
  EXPECT_GT((b - a).norm(), 0.0);
}

TEST(Reconstruct, RejectsBadInput) {
  const Case c = make(icosphere(2));
  ReconstructionOptions o;
  o.mu = -1;
  EXPECT_THROW(SurfaceReconstructor(c.mesh, c.ops, o), InvalidInput);
  const SurfaceReconstructor rec(c.mesh, c.ops);
  EXPECT_THROW(rec.reconstruct(Eigen::VectorXd::Zero(3), ReconstructionTarget::Paper), InvalidInput);
  Eigen::VectorXd nan = rec.signal();
  nan[0] = std::nan("");
  EXPECT_THROW(rec.reconstruct(nan, ReconstructionTarget::Paper), InvalidInput);
}

TEST(Reconstruct, TheDecompositionsContextServesTheReconstruction) {
  // EMD and FPMD leave their envelopes' symbolic analysis (2-ring pattern of L^T L) in a
  // DecompositionContext; a reconstructor given it copies it instead of analysing M, with the
  // same result.
  for (const std::string name : {"fandisk.off", "lion.off"}) {
    const Case c = make(test::load(name));
    const Eigen::VectorXd s = mean_curvature_signal(c.ops, c.mesh.V);
    DecompositionContext emd_context, fpmd_context;
    EXPECT_FALSE(emd_context.has_analysis());
    const Decomposition emd_d = emd(c.ops, s, {}, {}, &emd_context);
    const Decomposition fpmd_d = fpmd(c.ops, s, {}, {}, {}, &fpmd_context);
    const std::pair<const Decomposition*, const DecompositionContext*> runs[] = {{&emd_d, &emd_context},
                                                                                 {&fpmd_d, &fpmd_context}};
    for (const auto& [d, context] : runs) {
      ASSERT_TRUE(context->has_analysis()) << name;
      const SurfaceReconstructor own(c.mesh, c.ops), shared(c.mesh, c.ops, {}, context);
      EXPECT_EQ(own.analyses(), 1);
      EXPECT_EQ(shared.analyses(), 0) << name << " " << d->method;  // the pattern matched
      const Eigen::MatrixXd a = own.reconstruct(d->residue, ReconstructionTarget::Delta);
      const Eigen::MatrixXd b = shared.reconstruct(d->residue, ReconstructionTarget::Delta);
      EXPECT_LT((a - b).cwiseAbs().maxCoeff() / c.ops.mean_edge_length, 1e-9) << name << " " << d->method;
    }
  }
  // A pattern that is not M's is ignored (analysed afresh).
  const Case small = make(icosphere(2)), other = make(icosphere(3));
  DecompositionContext context;
  emd(other.ops, mean_curvature_signal(other.ops, other.mesh.V), {}, {}, &context);
  const SurfaceReconstructor r(small.mesh, small.ops, {}, &context);
  EXPECT_EQ(r.analyses(), 1);
}
