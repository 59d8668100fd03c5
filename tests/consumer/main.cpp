// Builds against the installed btfx and checks that a truncated SVD reproduces a rank-2 matrix.
#include <btfx/btfx.hpp>

#include <cstdio>

int main() {
  Eigen::MatrixXd s = Eigen::MatrixXd::Random(30, 2) * Eigen::MatrixXd::Random(2, 40);
  btfx::compression_params p;
  p.components = 2;
  const auto f = btfx::exact_svd::compress(btfx::make_matrix_source(s), p);
  const double err = (s - f.u * f.sigma.asDiagonal() * f.v.transpose()).norm() / s.norm();
  std::printf("btfx consumer: relative reconstruction error %.3g\n", err);
  return err < 1e-10 ? 0 : 1;
}
