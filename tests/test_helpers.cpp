#include "test_helpers.h"

#include <filesystem>
#include <random>
#include <stdexcept>

namespace meshemd::test {

std::string data_path(const std::string& name) {
  const char* env = std::getenv("MESHEMD_DATA_DIR");
  const std::string dir = env ? env : MESHEMD_DATA_DIR;
  const std::string p = dir + "/" + name;
  if (!std::filesystem::exists(p))
    throw std::runtime_error("test mesh " + p + " is missing: run scripts/setup.sh first");
  return p;
}

Mesh load(const std::string& name) { return read_mesh(data_path(name)).mesh; }

std::string tmp_path(const std::string& name) {
  std::filesystem::create_directories(MESHEMD_TMP_DIR);
  return std::string(MESHEMD_TMP_DIR) + "/" + name;
}

Eigen::Matrix3d random_rotation(unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g;
  Eigen::Quaterniond q(g(rng), g(rng), g(rng), g(rng));
  q.normalize();
  return q.toRotationMatrix();
}

Mesh disjoint_union(const Mesh& a, const Mesh& b, double offset) {
  Mesh two;
  two.V.resize(a.V.rows() + b.V.rows(), 3);
  two.V << a.V, (b.V.array() + offset).matrix();
  two.F.resize(a.F.rows() + b.F.rows(), 3);
  two.F << a.F, (b.F.array() + static_cast<int>(a.V.rows())).matrix();
  return two;
}

Mesh jitter(const Mesh& m, double amount, unsigned seed, bool keep_z) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-amount, amount);
  Mesh out = m;
  for (Eigen::Index i = 0; i < out.V.rows(); ++i)
    for (int k = 0; k < (keep_z ? 2 : 3); ++k) out.V(i, k) += u(rng);
  return out;
}

}  // namespace meshemd::test
