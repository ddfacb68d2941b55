#include "meshemd/denoise/features.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>

#include "meshemd/core/errors.h"
#include "meshemd/io/atomic_file.h"
#include "meshemd/operators/vertex_normals.h"

namespace meshemd {

FeatureMethod parse_feature_method(const std::string& name) {
  if (name == "voting") return FeatureMethod::Voting;
  if (name == "dihedral") return FeatureMethod::Dihedral;
  throw InvalidInput("unknown feature method '" + name + "' (use voting or dihedral)");
}

std::string FeatureOptions::validate() const {
  if (!(dihedral_degrees > 0 && dihedral_degrees < 180)) return "dihedral angle must be in (0, 180) degrees";
  if (normal_iterations < 0) return "normal iterations must be >= 0";
  if (!(normal_sigma > 0)) return "normal sigma must be positive";
  if (min_support < 0) return "min support must be >= 0";
  return {};
}

std::vector<int> dihedral_features(const Mesh& mesh, const MeshTopology& t, double degrees,
                                   const Eigen::MatrixXd* normals) {
  const Eigen::MatrixXd N = normals ? *normals : face_normals(mesh);
  const double c = std::cos(degrees * std::numbers::pi / 180.0);
  std::vector<char> mark(static_cast<size_t>(mesh.num_vertices()), 0);
  for (int i = 0; i < mesh.num_vertices(); ++i)
    for (int j : t.neighbors(i)) {
      if (j < i) continue;
      // The faces shared by i and j.
      int f0 = -1, f1 = -1, count = 0;
      for (int f : t.faces_of(i)) {
        const bool has_j = mesh.F(f, 0) == j || mesh.F(f, 1) == j || mesh.F(f, 2) == j;
        if (!has_j) continue;
        (count == 0 ? f0 : f1) = f;
        ++count;
      }
      if (count == 2 && N.row(f0).dot(N.row(f1)) < c) mark[static_cast<size_t>(i)] = mark[static_cast<size_t>(j)] = 1;
    }
  std::vector<int> out;
  for (int i = 0; i < mesh.num_vertices(); ++i)
    if (mark[static_cast<size_t>(i)]) out.push_back(i);
  return out;
}

Eigen::MatrixXd filtered_face_normals(const Mesh& mesh, const MeshTopology& t, int iterations, double sigma) {
  Eigen::MatrixXd N = face_normals(mesh);
  const int nf = mesh.num_faces();
  Eigen::MatrixXd C(nf, 3);
  Eigen::VectorXd A(nf);
  for (int f = 0; f < nf; ++f) {
    const Eigen::Vector3d a = mesh.V.row(mesh.F(f, 0)), b = mesh.V.row(mesh.F(f, 1)), c = mesh.V.row(mesh.F(f, 2));
    C.row(f) = ((a + b + c) / 3).transpose();
    A[f] = 0.5 * (b - a).cross(c - a).norm();
  }
  const double h = mean_edge_length(mesh);
  // Face neighbours (sharing a vertex) and their area x spatial weights, once for all passes.
  std::vector<int> offsets(static_cast<size_t>(nf) + 1, 0), nbrs;
  std::vector<double> wspatial;
  std::vector<int> nb;
  for (int f = 0; f < nf; ++f) {
    nb.clear();
    for (int k = 0; k < 3; ++k)
      for (int g : t.faces_of(mesh.F(f, k))) nb.push_back(g);
    std::sort(nb.begin(), nb.end());
    nb.erase(std::unique(nb.begin(), nb.end()), nb.end());
    for (int g : nb) {
      nbrs.push_back(g);
      wspatial.push_back(A[g] * std::exp(-(C.row(f) - C.row(g)).squaredNorm() / (2 * h * h)));
    }
    offsets[static_cast<size_t>(f) + 1] = static_cast<int>(nbrs.size());
  }
  for (int it = 0; it < iterations; ++it) {
    Eigen::MatrixXd M(nf, 3);
    for (int f = 0; f < nf; ++f) {
      Eigen::RowVector3d s = Eigen::RowVector3d::Zero();
      for (int q = offsets[static_cast<size_t>(f)]; q < offsets[static_cast<size_t>(f) + 1]; ++q) {
        const int g = nbrs[static_cast<size_t>(q)];
        const double dr = (N.row(f) - N.row(g)).squaredNorm() / (2 * sigma * sigma);
        s += wspatial[static_cast<size_t>(q)] * std::exp(-dr) * N.row(g);
      }
      const double len = s.norm();
      M.row(f) = len > 0 ? Eigen::RowVector3d(s / len) : N.row(f);
    }
    N = M;
  }
  return N;
}

std::vector<int> detect_features(const Mesh& mesh, const MeshTopology& t, const FeatureOptions& o) {
  if (const std::string why = o.validate(); !why.empty()) throw InvalidInput(why);
  if (o.method == FeatureMethod::Dihedral) return dihedral_features(mesh, t, o.dihedral_degrees);
  return voting_features(mesh, t, filtered_face_normals(mesh, t, o.normal_iterations, o.normal_sigma), o);
}

std::vector<int> voting_features(const Mesh& mesh, const MeshTopology& t, const Eigen::MatrixXd& N,
                                 const FeatureOptions& o) {
  const int n = mesh.num_vertices();
  const double theta = o.dihedral_degrees * std::numbers::pi / 180.0;
  const double l2_edge = 0.5 * (1.0 - std::cos(theta)) * 0.5;  // half the value of a clean edge
  std::vector<char> cand(static_cast<size_t>(n), 0);
  for (int i = 0; i < n; ++i) {
    Eigen::Matrix3d T = Eigen::Matrix3d::Zero();
    for (int f : t.faces_of(i)) {
      const Eigen::Vector3d a = mesh.V.row(mesh.F(f, 0)), b = mesh.V.row(mesh.F(f, 1)), c = mesh.V.row(mesh.F(f, 2));
      const Eigen::Vector3d nf = N.row(f).transpose();
      T += 0.5 * (b - a).cross(c - a).norm() * nf * nf.transpose();
    }
    const double tr = T.trace();
    if (!(tr > 0)) continue;
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(T / tr, Eigen::EigenvaluesOnly);
    const Eigen::Vector3d l = es.eigenvalues();  // ascending
    if (l[1] > l2_edge) cand[static_cast<size_t>(i)] = 1;
  }
  // Neighbour supporting.
  std::vector<char> keep(static_cast<size_t>(n), 0);
  for (int i = 0; i < n; ++i) {
    int support = 0;
    for (int j : t.neighbors(i)) support += cand[static_cast<size_t>(j)];
    if (cand[static_cast<size_t>(i)] && support >= o.min_support) keep[static_cast<size_t>(i)] = 1;
    if (!cand[static_cast<size_t>(i)] && support >= 2) {
      // Gap: two candidate neighbours that are not adjacent to each other.
      const auto nb = t.neighbors(i);
      for (size_t a = 0; a < nb.size() && !keep[static_cast<size_t>(i)]; ++a)
        for (size_t b = a + 1; b < nb.size(); ++b) {
          if (!cand[static_cast<size_t>(nb[a])] || !cand[static_cast<size_t>(nb[b])]) continue;
          const auto na = t.neighbors(nb[a]);
          if (!std::binary_search(na.begin(), na.end(), nb[b])) {
            keep[static_cast<size_t>(i)] = 1;
            break;
          }
        }
    }
  }
  std::vector<int> out;
  for (int i = 0; i < n; ++i)
    if (keep[static_cast<size_t>(i)]) out.push_back(i);
  return out;
}

std::vector<int> read_vertex_list(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw IOError(path + ": cannot open vertex list");
  std::vector<int> v;
  std::string line;
  int lineno = 0;
  while (std::getline(in, line)) {
    ++lineno;
    if (const size_t h = line.find('#'); h != std::string::npos) line.resize(h);
    std::istringstream ss(line);
    std::string tok;
    while (ss >> tok) {
      size_t used = 0;
      long long x = -1;
      try {
        x = std::stoll(tok, &used);
      } catch (...) {
        used = 0;
      }
      if (used != tok.size() || x < 0 || x > 2147483647LL)
        throw IOError(path + ":" + std::to_string(lineno) + ": '" + tok + "' is not a vertex index");
      v.push_back(static_cast<int>(x));
    }
  }
  return v;
}

void write_vertex_list(const std::string& path, const std::vector<int>& vertices) {
  write_file_atomically(path, [&](std::ostream& out) {
    out << "# feature vertices (0-based), one per line\n";
    for (int v : vertices) out << v << '\n';
  });
}

}  // namespace meshemd
