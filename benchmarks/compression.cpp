// Compression: time and error against the optimal rank-k error, on matrices S = Q1 diag(σ) Q2ᵀ with a known,
// slowly decaying spectrum (so the optimal error √(Σ_{i>k} σ_i²) / ‖S‖ is known exactly), plus a baseline:
// the same randomized algorithm written plainly with Eigen GEMM + HouseholderQR on the in-memory matrix.
//
// Sizes (issue 3): exact on 4096 × 2048, randomized on 16384 × 8192. BTFX_BENCH_SCALE=s divides both
// dimensions by s (the shared machine measures s = 4). "[.streaming]" compresses a Dome-I-sized procedural
// source (68 403 × 262 144, 72 GB as float) block by block; BTFX_STREAMING_COLS reduces its column count.
#include <btfx/btf.hpp>
#include <btfx/core/random.hpp>

#include "known_matrix.hpp"

#include <catch2/catch.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

namespace {
using bench::btf_like_spectrum;
using bench::known_matrix;
using bench::random_orthonormal;
using btfx::index_t;

index_t env_index(const char* name, index_t fallback) {
  const char* v = std::getenv(name);
  return v ? index_t(std::atoll(v)) : fallback;
}

/// The baseline: HMT with power iterations, written plainly on the in-memory matrix.
btfx::svd_factors plain_randomized(const Eigen::MatrixXd& s, index_t k, index_t p, int q, std::uint64_t seed) {
  const index_t l = k + p;
  Eigen::MatrixXd omega(s.cols(), l);
  for (index_t j = 0; j < s.cols(); ++j)
    for (index_t i = 0; i < l; ++i) omega(j, i) = btfx::normal01(seed, std::uint64_t(j * l + i));
  auto basis = [](const Eigen::MatrixXd& a) {
    Eigen::HouseholderQR<Eigen::MatrixXd> qr(a);
    return Eigen::MatrixXd(qr.householderQ() * Eigen::MatrixXd::Identity(a.rows(), a.cols()));
  };
  Eigen::MatrixXd y = s * omega;
  Eigen::MatrixXd qm = basis(y);
  for (int it = 0; it < q; ++it) {
    const Eigen::MatrixXd z = basis(s.transpose() * qm);
    qm = basis(s * z);
  }
  const Eigen::MatrixXd bt = s.transpose() * qm;  // Bᵀ, cols × l
  Eigen::HouseholderQR<Eigen::MatrixXd> qr(bt);
  const Eigen::MatrixXd qb = qr.householderQ() * Eigen::MatrixXd::Identity(bt.rows(), l);
  const Eigen::MatrixXd rt = qr.matrixQR().topRows(l).triangularView<Eigen::Upper>().transpose();
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(rt, Eigen::ComputeFullU | Eigen::ComputeFullV);
  return {qm * svd.matrixU().leftCols(k), svd.singularValues().head(k), qb * svd.matrixV().leftCols(k)};
}

void report(const char* what, const known_matrix& m, const btfx::svd_factors& f, index_t k) {
  const double e = m.error_percent(f), opt = m.optimal_percent(k);
  std::printf("error %-44s e = %.4f %%, optimal %.4f %%, e - optimal = %.4f pp\n", what, e, opt, e - opt);
}
}  // namespace

TEST_CASE("compression: exact vs randomized vs a plain GEMM + QR baseline, known spectrum", "[compression]") {
  const index_t scale = std::max<index_t>(1, env_index("BTFX_BENCH_SCALE", 1));
  const index_t k = 100;
  btfx::compression_params cp;
  cp.components = k;
  cp.oversampling = env_index("BTFX_OVERSAMPLING", btfx::auto_oversampling);  // default: the library's
  const index_t p = btfx::oversampling_for(cp, k);
  {
    const known_matrix m(4096 / scale, 2048 / scale, std::min<index_t>(1024, 2048 / scale), 1);
    std::printf("exact: %td x %td, rank %td, k = %td\n", m.s.rows(), m.s.cols(), m.sigma.size(), k);
    const auto src = btfx::make_matrix_source(m.s);
    report("exact BDCSVD", m, btfx::exact_svd::compress(src, cp), k);
    BENCHMARK("exact BDCSVD, 4096/s x 2048/s, k = 100") { return btfx::exact_svd::compress(src, cp); };
  }
  const known_matrix m(16384 / scale, 8192 / scale, std::min<index_t>(1024, 8192 / scale), 2);
  std::printf("randomized: %td x %td, rank %td, k = %td, p = %td\n", m.s.rows(), m.s.cols(), m.sigma.size(), k, p);
  const auto src = btfx::make_matrix_source(m.s);
  for (int q : {0, 1, 2, 4}) {
    cp.power_iterations = q;
    const std::string name = "randomized_svd q = " + std::to_string(q) + ", 16384/s x 8192/s";
    report(name.c_str(), m, btfx::randomized_svd::compress(src, cp), k);
    BENCHMARK(name.c_str()) { return btfx::randomized_svd::compress(src, cp); };
    if (q == 2) {
      report("baseline plain GEMM + HouseholderQR q = 2", m, plain_randomized(m.s, k, p, 2, cp.seed), k);
      BENCHMARK("baseline plain GEMM + HouseholderQR q = 2, 16384/s x 8192/s") {
        return plain_randomized(m.s, k, p, 2, cp.seed);
      };
      const auto streamed = btfx::as_streamed(src);
      static_assert(btfx::has_column_view_v<decltype(src)> && !btfx::has_column_view_v<decltype(streamed)>);
      BENCHMARK("randomized_svd q = 2 through read_columns (block copies), 16384/s x 8192/s") {
        return btfx::randomized_svd::compress(streamed, cp);
      };
    }
  }
  // The oversampling choice: error above optimal and one run's wall time for p × q (not a BENCHMARK: one
  // sample each, for the table in docs/performance.md).
  for (index_t po : {10, 20, 30, 50, 75, 100})
    for (int q : {1, 2, 3}) {
      cp.oversampling = po, cp.power_iterations = q;
      const auto t0 = std::chrono::steady_clock::now();
      const auto f = btfx::randomized_svd::compress(src, cp);
      const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      const std::string name =
          "sweep p = " + std::to_string(po) + ", q = " + std::to_string(q) + " (" + std::to_string(s) + " s)";
      report(name.c_str(), m, f, k);
    }
}

namespace {
/// A Dome-I-sized measurement matrix made on demand: S = A diag(σ) B with A (rows × r) orthonormal in memory
/// and B's rows the first r DCT-II basis vectors over the columns (orthonormal, computed per block), so the
/// spectrum is σ exactly and no block is ever stored twice.
class procedural_source {
 public:
  procedural_source(index_t rows, index_t cols, index_t rank)
      : a_(random_orthonormal(rows, rank, 7)), sigma_(btf_like_spectrum(rank)), cols_(cols) {
    a_ = a_ * sigma_.asDiagonal();
  }
  index_t rows() const { return a_.rows(); }
  index_t cols() const { return cols_; }
  void read_columns(index_t first, index_t count, Eigen::Ref<Eigen::MatrixXd> out) const {
    const auto t0 = std::chrono::steady_clock::now();
    Eigen::MatrixXd b(a_.cols(), count);
    const double n = double(cols_), norm0 = std::sqrt(1 / n), norm = std::sqrt(2 / n);
    for (index_t j = 0; j < count; ++j)
      for (index_t i = 0; i < a_.cols(); ++i)
        b(i, j) = (i == 0 ? norm0 : norm) * std::cos(btfx::pi * double(i) * (double(first + j) + 0.5) / n);
    out.noalias() = a_ * b;
    seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  const Eigen::VectorXd& sigma() const { return sigma_; }
  /// Wall time spent making blocks (the stand-in for reading them from disk), so far.
  double seconds() const { return seconds_; }

 private:
  Eigen::MatrixXd a_;
  Eigen::VectorXd sigma_;
  index_t cols_;
  mutable double seconds_ = 0;
};
}  // namespace

TEST_CASE("streaming compression of a Dome-I-sized procedural source (68 403 x 262 144)", "[.streaming]") {
  const index_t cols = env_index("BTFX_STREAMING_COLS", 262144), k = 100;
  const procedural_source src(3 * 151 * 151, cols, 256);
  btfx::compression_params cp;
  cp.components = k;
  cp.power_iterations = 2;
  cp.block_columns = 2048;
  cp.progress = [](int pass, int passes) { std::printf("pass %d / %d\n", pass, passes), std::fflush(stdout); };
  std::printf("streaming: %td x %td (%.1f GB as float), working memory about %.2f GB\n", src.rows(), src.cols(),
              4e-9 * double(src.rows()) * double(src.cols()),
              8e-9 * double((src.rows() + src.cols()) * 3 * (k + btfx::oversampling_for(cp, k)) +
                            src.rows() * cp.block_columns));
  // One timed run, not a BENCHMARK: at full size a run takes tens of minutes and Catch2 would repeat it.
  const auto t0 = std::chrono::steady_clock::now();
  const btfx::svd_factors f = btfx::randomized_svd::compress(src, cp);
  const double total = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("streaming: %.1f s wall, of which %.1f s making the source's blocks, %.1f s compressing\n", total,
              src.seconds(), total - src.seconds());
  // The factors' error from the known spectrum: ‖S‖² − ‖UᵀS‖² with S's spectrum exact (U orthonormal).
  const double s2 = src.sigma().squaredNorm(), tail = src.sigma().tail(src.sigma().size() - k).squaredNorm();
  const double captured = f.sigma.squaredNorm();  // = ‖UᵀS V‖² ≤ ‖S‖²
  std::printf("streaming: e = %.4f %%, optimal %.4f %%\n", 100 * std::sqrt(std::max(0.0, s2 - captured) / s2),
              100 * std::sqrt(tail / s2));
}
