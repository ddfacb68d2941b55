// Geometry operators against independent computations and exact facts.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <map>
#include <random>
#include <set>
#include <utility>
#include <vector>

#include "test_helpers.h"
#include "util/spatial_order.h"

using namespace meshemd;

// The column-wise cotan Laplacian is the triplet one bit for bit: pattern (explicit zeros,
// nothing for skipped faces) and values, with boundaries, a degenerate face and a right angle.
TEST(Cotan, ColumnWiseAssemblyIsTheTripletMatrixExactly) {
  Mesh flat = test::jitter(icosphere(3), 0.02, 5);
  flat.V.row(flat.F(0, 2)) = 0.5 * (flat.V.row(flat.F(0, 0)) + flat.V.row(flat.F(0, 1)));  // zero area
  Mesh square;  // two right triangles: cot 90 deg = 0, an explicit zero
  square.V.resize(4, 3);
  square.V << 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0;
  square.F.resize(2, 3);
  square.F << 0, 1, 2, 0, 2, 3;
  for (const Mesh& m : {test::load("lion.off"), test::load("fandisk.off"), flat, square}) {
    const Eigen::SparseMatrix<double> a = cotan_laplacian(m), b = cotan_laplacian(m, build_topology(m));
    ASSERT_EQ(a.nonZeros(), b.nonZeros());
    EXPECT_TRUE(std::equal(a.outerIndexPtr(), a.outerIndexPtr() + a.cols() + 1, b.outerIndexPtr()));
    EXPECT_TRUE(std::equal(a.innerIndexPtr(), a.innerIndexPtr() + a.nonZeros(), b.innerIndexPtr()));
    EXPECT_EQ(std::memcmp(a.valuePtr(), b.valuePtr(), sizeof(double) * static_cast<size_t>(a.nonZeros())), 0);
  }
  EXPECT_EQ(count_degenerate_triangles(flat), 1);
}

TEST(Cotan, MatchesAngleFormulaSymmetricRowsSumToZero) {
  const Mesh m = test::jitter(icosphere(2), 0.03, 3);
  const Eigen::MatrixXd L = Eigen::MatrixXd(cotan_laplacian(m));
  // Independent: angles by acos, cot = 1 / tan.
  Eigen::MatrixXd ref = Eigen::MatrixXd::Zero(m.num_vertices(), m.num_vertices());
  for (int f = 0; f < m.num_faces(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int o = m.F(f, k), i = m.F(f, (k + 1) % 3), j = m.F(f, (k + 2) % 3);
      const Eigen::Vector3d a = (m.V.row(i) - m.V.row(o)).normalized(), b = (m.V.row(j) - m.V.row(o)).normalized();
      const double w = 1.0 / std::tan(std::acos(a.dot(b)));
      ref(i, j) += w;
      ref(j, i) += w;
      ref(i, i) -= w;
      ref(j, j) -= w;
    }
  EXPECT_LT((L - ref).cwiseAbs().maxCoeff(), 1e-10 * ref.cwiseAbs().maxCoeff());
  EXPECT_LT((L - L.transpose()).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_LT((L * Eigen::VectorXd::Ones(m.num_vertices())).cwiseAbs().maxCoeff(), 1e-12);
  // Negative semidefinite on this (Delaunay-like) mesh: x^T L x <= 0.
  const Eigen::VectorXd x = Eigen::VectorXd::Random(m.num_vertices());
  EXPECT_LE(x.dot(L * x), 0.0);
}

TEST(Cotan, DegenerateTrianglesGiveFiniteOperators) {
  // A fan with a zero-area triangle (collinear) and a needle sliver.
  Mesh m;
  m.V.resize(6, 3);
  m.V << 0, 0, 0, 1, 0, 0, 2, 0, 0, 1, 1, 0, 1, 1e-13, 0, 0, -1, 0;
  m.F.resize(4, 3);
  m.F << 0, 1, 3, 1, 2, 3, 0, 2, 4, 0, 5, 1;  // face 2 is collinear (0, 2 and 4 nearly)
  m.F.row(2) << 0, 1, 2;                      // exactly collinear: zero area
  const SurfaceOperators ops = build_surface_operators(m);
  EXPECT_TRUE(Eigen::MatrixXd(ops.L).allFinite());
  EXPECT_TRUE(ops.areas.allFinite());
  EXPECT_TRUE(ops.normals.allFinite());
  EXPECT_EQ(ops.degenerate_triangles, 1);
  EXPECT_TRUE(mean_curvature_signal(ops, m.V).allFinite());
  // The needle: a vertex 1e-13 away from an edge makes a huge cotangent; it is clamped.
  Mesh needle = m;
  needle.F.row(2) << 0, 4, 1;
  const Eigen::SparseMatrix<double> L = cotan_laplacian(needle);
  EXPECT_TRUE(Eigen::MatrixXd(L).allFinite());
  EXPECT_LE(Eigen::MatrixXd(L).cwiseAbs().maxCoeff(), 4 * CotanOptions{}.max_cot);
}

TEST(VoronoiAreas, SumToSurfaceAreaIncludingObtuseTriangles) {
  for (const Mesh& m : {icosphere(3), test::jitter(grid(12, 9, 2.0, 1.0), 0.06, 5, true), test::load("fandisk.off")}) {
    double total = 0;
    for (int f = 0; f < m.num_faces(); ++f) {
      const Eigen::Vector3d a = m.V.row(m.F(f, 0)), b = m.V.row(m.F(f, 1)), c = m.V.row(m.F(f, 2));
      total += 0.5 * (b - a).cross(c - a).norm();
    }
    const Eigen::VectorXd A = voronoi_areas(m);
    EXPECT_NEAR(A.sum(), total, 1e-12 * total);
    EXPECT_GT(A.minCoeff(), 0.0);
  }
}

TEST(VoronoiAreas, RegularGridHasCellAreas) {
  // Right triangles: the mixed area of an interior vertex of a unit-spacing grid is 1.
  const Mesh m = grid(6, 6, 6.0, 6.0);
  const Eigen::VectorXd A = voronoi_areas(m);
  EXPECT_NEAR(A[3 * 7 + 3], 1.0, 1e-14);
}

TEST(Normals, PointOutwardOnSpheres) {
  const Mesh m = icosphere(3, 2.0);
  const Eigen::MatrixXd N = vertex_normals(m);
  for (int i = 0; i < m.num_vertices(); ++i) {
    EXPECT_NEAR(N.row(i).norm(), 1.0, 1e-14);
    EXPECT_GT(N.row(i).dot(m.V.row(i).normalized()), 0.999);
  }
}

TEST(Topology, BoundaryLoopsComponentsGenus) {
  const Mesh d = disk(5, 24);
  const MeshTopology td = build_topology(d);
  ASSERT_EQ(td.boundary_loops.size(), 1u);
  EXPECT_EQ(td.boundary_loops[0].size(), 24u);
  EXPECT_EQ(genus(td), 0);
  for (int v : td.boundary_loops[0]) EXPECT_NEAR(d.V.row(v).norm(), 1.0, 1e-12);

  const MeshTopology tt = build_topology(torus(20, 12));
  EXPECT_EQ(tt.boundary_loops.size(), 0u);
  EXPECT_EQ(genus(tt), 1);
  EXPECT_EQ(tt.num_components, 1);
  EXPECT_EQ(tt.num_nonmanifold_edges, 0);
  EXPECT_EQ(tt.num_inconsistent_edges, 0);

  // Two spheres in one mesh: two components, genus 0 each.
  const Mesh a = icosphere(1);
  const Mesh two = test::disjoint_union(a, a, 5.0);
  const MeshTopology t2 = build_topology(two);
  EXPECT_EQ(t2.num_components, 2);
  EXPECT_EQ(genus(t2), 0);

  EXPECT_EQ(genus(build_topology(test::load("double-torus-example.off"))), 2);
  const MeshTopology lion = build_topology(test::load("lion.off"));
  EXPECT_EQ(lion.boundary_loops.size(), 5u);

  // A flipped face is counted as inconsistently oriented (3 edges).
  Mesh flipped = icosphere(1);
  std::swap(flipped.F(0, 1), flipped.F(0, 2));
  EXPECT_EQ(build_topology(flipped).num_inconsistent_edges, 3);
}

// The edge classification and the 1-ring against an independent count (an ordered map of
// undirected edges to their faces' directions), on meshes with boundaries, a flipped face, a
// fin of three faces on one edge and an isolated vertex.
// A Moebius strip: one boundary curve, which its faces' orientation runs along one way on one
// half and the other way on the other (the surface is not orientable). One loop of all 2N
// boundary vertices, each once; every edge along it joins neighbours of the loop.
TEST(Topology, MoebiusStripHasOneBoundaryLoop) {
  constexpr int N = 24;
  Mesh m;
  m.V.resize(2 * N, 3);
  for (int i = 0; i < N; ++i) {
    const double a = 2 * M_PI * i / N, h = 0.3;
    for (int side = 0; side < 2; ++side) {
      const double w = side == 0 ? -h : h;  // across the strip, turned by a / 2
      m.V.row(2 * i + side) << (1 + w * std::cos(a / 2)) * std::cos(a), (1 + w * std::cos(a / 2)) * std::sin(a),
          w * std::sin(a / 2);
    }
  }
  m.F.resize(2 * N, 3);
  for (int i = 0; i < N; ++i) {
    const int a0 = 2 * i, a1 = 2 * i + 1;
    // The last quad closes onto the first with its sides swapped: the half twist.
    const int b0 = i + 1 < N ? 2 * (i + 1) : 1, b1 = i + 1 < N ? 2 * (i + 1) + 1 : 0;
    m.F.row(2 * i) << a0, b0, a1;
    m.F.row(2 * i + 1) << a1, b0, b1;
  }
  const MeshTopology t = build_topology(m);
  EXPECT_EQ(t.num_boundary_edges, 2 * N);
  ASSERT_EQ(t.boundary_loops.size(), 1u);
  std::vector<int> loop = t.boundary_loops[0];
  ASSERT_EQ(loop.size(), static_cast<size_t>(2 * N));
  for (size_t k = 0; k < loop.size(); ++k) {  // consecutive loop vertices share a boundary edge
    const int a = loop[k], b = loop[(k + 1) % loop.size()];
    const auto nb = t.neighbors(a);
    EXPECT_NE(std::find(nb.begin(), nb.end(), b), nb.end()) << a << " " << b;
  }
  std::sort(loop.begin(), loop.end());
  EXPECT_EQ(std::unique(loop.begin(), loop.end()), loop.end());
}

TEST(Topology, EdgeCountsAndRingsMatchAnIndependentCount) {
  Mesh fin = test::load("lion.off");
  {
    const int a = fin.F(0, 0), b = fin.F(0, 1), v = fin.num_vertices();
    fin.V.conservativeResize(v + 2, 3);
    fin.V.row(v) = fin.V.row(a) + Eigen::RowVector3d(0, 0, 1);
    fin.V.row(v + 1) = Eigen::RowVector3d(9, 9, 9);  // isolated
    fin.F.conservativeResize(fin.num_faces() + 1, 3);
    fin.F.row(fin.num_faces() - 1) << a, b, v;  // a third face on the edge {a, b}
  }
  Mesh flipped = test::load("fandisk.off");
  std::swap(flipped.F(5, 1), flipped.F(5, 2));
  for (const Mesh& m : {fin, flipped, disk(5, 24), icosphere(6)}) {
    std::map<std::pair<int, int>, std::pair<int, int>> edge;  // {lo, hi} -> (faces, faces running lo -> hi)
    for (int f = 0; f < m.num_faces(); ++f)
      for (int k = 0; k < 3; ++k) {
        const int a = m.F(f, k), b = m.F(f, (k + 1) % 3);
        auto& e = edge[{std::min(a, b), std::max(a, b)}];
        ++e.first;
        e.second += a < b;
      }
    int boundary = 0, nonmanifold = 0, inconsistent = 0;
    std::vector<std::vector<int>> ring(static_cast<size_t>(m.num_vertices()));
    std::vector<char> on_boundary(static_cast<size_t>(m.num_vertices()), 0);
    for (const auto& [key, e] : edge) {
      ring[static_cast<size_t>(key.first)].push_back(key.second);
      ring[static_cast<size_t>(key.second)].push_back(key.first);
      if (e.first == 1) {
        ++boundary;
        on_boundary[static_cast<size_t>(key.first)] = on_boundary[static_cast<size_t>(key.second)] = 1;
      }
      if (e.first > 2) ++nonmanifold;
      if (e.first == 2 && e.second != 1) ++inconsistent;
    }
    const MeshTopology t = build_topology(m);
    EXPECT_EQ(t.num_edges, static_cast<int>(edge.size()));
    EXPECT_EQ(t.num_boundary_edges, boundary);
    EXPECT_EQ(t.num_nonmanifold_edges, nonmanifold);
    EXPECT_EQ(t.num_inconsistent_edges, inconsistent);
    EXPECT_EQ(t.is_boundary, on_boundary);
    size_t loop_vertices = 0;
    for (const auto& loop : t.boundary_loops) loop_vertices += loop.size();
    EXPECT_EQ(loop_vertices, static_cast<size_t>(boundary));  // one loop step per boundary edge
    for (int i = 0; i < m.num_vertices(); ++i) {
      std::sort(ring[static_cast<size_t>(i)].begin(), ring[static_cast<size_t>(i)].end());
      const auto nb = t.neighbors(i);
      EXPECT_TRUE(
          std::equal(nb.begin(), nb.end(), ring[static_cast<size_t>(i)].begin(), ring[static_cast<size_t>(i)].end()))
          << i;
    }
  }
  EXPECT_EQ(build_topology(fin).num_nonmanifold_edges, 1);
  EXPECT_EQ(build_topology(fin).num_isolated_vertices, 1);
  EXPECT_EQ(build_topology(flipped).num_inconsistent_edges, 3);
}

TEST(KRing, SizesOnRegularMeshAndWholeComponent) {
  const Mesh m = icosphere(3);  // valence 6 except the 12 original vertices (valence 5)
  const MeshTopology t = build_topology(m);
  KRingCollector kr(t);
  int v6 = -1;
  for (int i = 0; i < m.num_vertices(); ++i)
    if (t.neighbors(i).size() == 6) {
      // far from the valence-5 vertices: all 2-ring neighbours are valence 6
      bool regular = true;
      for (int j : kr.collect(i, 3))
        if (t.neighbors(j).size() != 6) regular = false;
      if (regular) {
        v6 = i;
        break;
      }
    }
  ASSERT_GE(v6, 0);
  EXPECT_EQ(kr.collect(v6, 1).size(), 6u);
  EXPECT_EQ(kr.collect(v6, 2).size(), 18u);
  EXPECT_EQ(kr.collect(v6, 3).size(), 36u);
  EXPECT_EQ(kr.collect(0, 1000).size(), static_cast<size_t>(m.num_vertices() - 1));
}

// The edge lengths averaged from the adjacency equal the sorted-edge-list value bit for bit
// (same edges, same order), with boundaries and on a closed mesh.
TEST(Topology, MeanEdgeLengthFromTheAdjacencyIsTheSortedEdgeValue) {
  for (const Mesh& m : {test::load("lion.off"), test::jitter(icosphere(4), 0.05, 7)}) {
    const MeshTopology t = build_topology(m);
    EXPECT_EQ(mean_edge_length(m, t), mean_edge_length(m));
    EXPECT_GT(mean_edge_length(m, t), 0.0);
  }
  // A regular tetrahedron of edge 2: every edge counted once.
  Mesh tet;
  tet.V.resize(4, 3);
  tet.V << 1, 1, 1, 1, -1, -1, -1, 1, -1, -1, -1, 1;
  tet.F.resize(4, 3);
  tet.F << 0, 1, 2, 0, 3, 1, 0, 2, 3, 1, 3, 2;
  EXPECT_NEAR(mean_edge_length(tet, build_topology(tet)), 2 * std::sqrt(2.0), 1e-15);
}

// The k-ring extrema of Algorithm 2 (split between the cores) against an independent count:
// graph distances by a plain BFS per vertex, on a mesh large enough for several chunks, with
// ties (a quantised signal) so that both comparisons of the rule are exercised.
TEST(KRing, ExtremaMatchABruteForceCountOfTheKRing) {
  const Mesh m = icosphere(6);  // 40,962 vertices: both functions split them in two
  const MeshTopology t = build_topology(m);
  const int n = m.num_vertices();
  Eigen::VectorXd g(n);
  for (int i = 0; i < n; ++i)
    g[i] = std::round(8 * (std::sin(5 * m.V(i, 0)) + std::cos(3 * m.V(i, 1)) * m.V(i, 2))) / 8;
  for (int k = 1; k <= 3; ++k)
    for (double frac : {0.6, 0.8, 1.0}) {
      std::vector<int> maxima, minima;
      std::vector<int> dist(static_cast<size_t>(n), -1);
      for (int i = 0; i < n; ++i) {
        std::vector<int> seen{i}, ring;
        dist[static_cast<size_t>(i)] = 0;
        for (size_t q = 0; q < seen.size(); ++q) {
          const int v = seen[q];
          if (dist[static_cast<size_t>(v)] == k) continue;
          for (int w : t.neighbors(v))
            if (dist[static_cast<size_t>(w)] < 0) {
              dist[static_cast<size_t>(w)] = dist[static_cast<size_t>(v)] + 1;
              seen.push_back(w);
              ring.push_back(w);
            }
        }
        for (int v : seen) dist[static_cast<size_t>(v)] = -1;
        int ge = 0, le = 0;
        for (int j : ring) {
          ge += g[i] >= g[j];
          le += g[i] <= g[j];
        }
        if (ge >= frac * static_cast<double>(ring.size())) maxima.push_back(i);
        if (le >= frac * static_cast<double>(ring.size())) minima.push_back(i);
      }
      const Extrema e = kring_extrema(t, g, k, frac, 0.0);
      EXPECT_EQ(e.maxima, maxima) << "k " << k << " t " << frac;
      EXPECT_EQ(e.minima, minima) << "k " << k << " t " << frac;
      if (k == 1 && frac == 1.0) {  // t = 1 on the 1-ring is the plain extremum of Algorithm 1
        const Extrema plain = find_extrema(t, g, 0.0);
        EXPECT_EQ(plain.maxima, maxima);
        EXPECT_EQ(plain.minima, minima);
      }
    }
}

TEST(Subdivision, VertexCountsAndShape) {
  const Mesh oct = midpoint_subdivide(octahedron(), 5);
  EXPECT_EQ(oct.num_vertices(), 4098);  // the paper's Fig. 4 model
  EXPECT_EQ(oct.num_faces(), 8192);
  const Mesh ico = icosphere(2);
  const Mesh loop = loop_subdivide(ico, 1);
  const MeshTopology t = build_topology(loop);
  EXPECT_EQ(loop.num_vertices(), ico.num_vertices() + build_topology(ico).num_edges);
  EXPECT_EQ(genus(t), 0);
  EXPECT_EQ(t.num_boundary_edges, 0);
  // Loop subdivision shrinks a sphere slightly but keeps it round.
  const Eigen::VectorXd r = loop.V.rowwise().norm();
  EXPECT_LT(r.maxCoeff() - r.minCoeff(), 0.02);
  EXPECT_LT(r.maxCoeff(), 1.0);
  // Open meshes keep one boundary loop.
  EXPECT_EQ(build_topology(loop_subdivide(disk(3, 12), 2)).boundary_loops.size(), 1u);
}

TEST(Mesh, MeanEdgeLengthAndValidation) {
  const Mesh g = grid(4, 4, 4.0, 4.0);
  // 40 axis edges of length 1, 16 diagonals of length sqrt 2.
  EXPECT_NEAR(mean_edge_length(g), (40 + 16 * std::sqrt(2.0)) / 56, 1e-14);
  Mesh bad = g;
  bad.F(0, 0) = 99;
  EXPECT_THROW(validate_mesh(bad), InvalidInput);
  bad = g;
  bad.V(0, 0) = std::nan("");
  EXPECT_THROW(build_surface_operators(bad), InvalidInput);
}

// The Morton order of the points of a 4 x 4 x 4 grid, given shuffled: a permutation in
// which every aligned 2 x 2 x 2 block fills eight consecutive positions (the curve's
// recursion), whatever the input order; identical points keep their order; rows with a
// non-finite coordinate come last.
TEST(SpatialOrder, MortonOrderVisitsAlignedBlocksContiguously) {
  std::vector<Eigen::Vector3d> grid;
  for (int x = 0; x < 4; ++x)
    for (int y = 0; y < 4; ++y)
      for (int z = 0; z < 4; ++z) grid.emplace_back(x, y, z);
  std::vector<int> shuffle(grid.size());
  for (size_t i = 0; i < shuffle.size(); ++i) shuffle[i] = static_cast<int>(i);
  std::shuffle(shuffle.begin(), shuffle.end(), std::mt19937(7));
  Eigen::MatrixXd P(static_cast<Eigen::Index>(grid.size()) + 2, 3);
  for (size_t i = 0; i < grid.size(); ++i)
    P.row(static_cast<Eigen::Index>(i)) = grid[static_cast<size_t>(shuffle[i])].transpose();
  P.row(64) << NAN, 0, 0;
  P.row(65) << 1, INFINITY, 1;
  const std::vector<int> order = morton_order(P);
  ASSERT_EQ(order.size(), 66u);
  std::vector<int> sorted = order;
  std::sort(sorted.begin(), sorted.end());
  for (int i = 0; i < 66; ++i) EXPECT_EQ(sorted[static_cast<size_t>(i)], i);
  EXPECT_EQ(order[64], 64);
  EXPECT_EQ(order[65], 65);
  for (int b = 0; b < 8; ++b) {
    std::set<std::array<int, 3>> block;
    for (int k = 0; k < 8; ++k) {
      const Eigen::RowVector3d p = P.row(order[static_cast<size_t>(8 * b + k)]);
      block.insert({static_cast<int>(p[0]) / 2, static_cast<int>(p[1]) / 2, static_cast<int>(p[2]) / 2});
    }
    EXPECT_EQ(block.size(), 1u) << "block " << b;
  }
  const Eigen::MatrixXd same = Eigen::MatrixXd::Ones(5, 3);
  EXPECT_EQ(morton_order(same), (std::vector<int>{0, 1, 2, 3, 4}));
  EXPECT_TRUE(morton_order(Eigen::MatrixXd(0, 3)).empty());
}

TEST(Topology, PinchedVerticesAreNonManifoldVertices) {
  // A bow-tie: two triangles sharing vertex 0 only.
  Mesh bowtie;
  bowtie.V.resize(5, 3);
  bowtie.V << 0, 0, 0, 1, 0, 0, 1, 1, 0, -1, 0, 0, -1, -1, 0;
  bowtie.F.resize(2, 3);
  bowtie.F << 0, 1, 2, 0, 3, 4;
  EXPECT_EQ(build_topology(bowtie).num_nonmanifold_vertices, 1);
  EXPECT_EQ(build_topology(bowtie).num_nonmanifold_edges, 0);
  // Two closed octahedra sharing one vertex: every edge has two faces, one vertex is pinched.
  const Mesh a = octahedron();
  Mesh two;
  two.V.resize(2 * a.num_vertices() - 1, 3);
  two.V.topRows(a.num_vertices()) = a.V;
  two.V.bottomRows(a.num_vertices() - 1) = a.V.bottomRows(a.num_vertices() - 1).rowwise() + Eigen::RowVector3d(0, 0, 2);
  two.F.resize(2 * a.num_faces(), 3);
  two.F.topRows(a.num_faces()) = a.F;
  for (int f = 0; f < a.num_faces(); ++f)
    for (int k = 0; k < 3; ++k)  // vertex 0 shared, the others shifted
      two.F(a.num_faces() + f, k) = a.F(f, k) == 0 ? 0 : a.F(f, k) + a.num_vertices() - 1;
  const MeshTopology t = build_topology(two);
  EXPECT_EQ(t.num_nonmanifold_vertices, 1);
  EXPECT_EQ(t.num_nonmanifold_edges, 0);
  EXPECT_EQ(t.num_boundary_edges, 0);
  // Manifold meshes, closed and open, have none.
  for (const Mesh& m : {icosphere(3), disk(4, 16), test::load("fandisk.off")})
    EXPECT_EQ(build_topology(m).num_nonmanifold_vertices, 0);
}
