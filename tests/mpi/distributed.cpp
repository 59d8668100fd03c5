// btfx/mpi on the ranks of the job that runs this program (mpirun -np 1 … 4): the collectives, the distributed
// randomized SVD against the one-process one, the collective file writer against write_fmf, failures, and the
// global statistics measured on row shares against one process's.
#include "../test_support.hpp"
#include "mpi_support.hpp"

#include <btfx/btf.hpp>
#include <btfx/extrap/global_statistics.hpp>
#include <btfx/extrap/tile.hpp>
#include <btfx/io/fmf.hpp>
#include <btfx/io/progressive_btf.hpp>
#include <btfx/mpi/collective_btf_writer.hpp>
#include <btfx/mpi/communicator.hpp>
#include <btfx/mpi/distributed_svd.hpp>
#include <btfx/mpi/row_share.hpp>
#include <btfx/sim/dome_simulator.hpp>
#include <btfx/sim/leather.hpp>
#include <btfx/sim/surface_map.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

using btfx::index_t;
namespace {
const btfx::mpi::communicator& world = btfx_mpi_test::world();
using btfx_mpi_test::file_bytes;
using btfx_mpi_test::shared_folder;

/// A matrix with a decaying spectrum and a noise floor (same on every rank: the seed fixes it).
Eigen::MatrixXd mpi_test_matrix(index_t rows, index_t cols, unsigned seed) {
  std::srand(seed);
  const index_t r = std::min(rows, cols);
  Eigen::HouseholderQR<Eigen::MatrixXd> qu(Eigen::MatrixXd::Random(rows, r)), qv(Eigen::MatrixXd::Random(cols, r));
  Eigen::VectorXd sigma(r);
  for (index_t i = 0; i < r; ++i) sigma(i) = std::pow(0.75, double(i)) + 1e-3;
  return (qu.householderQ() * Eigen::MatrixXd::Identity(rows, r)) * sigma.asDiagonal() *
         (qv.householderQ() * Eigen::MatrixXd::Identity(cols, r)).transpose();
}

/// The distributed factors of `src` against the one-process `randomized_svd` of the same source.
template <class Source>
void require_same_factors(const Source& src, const btfx::compression_params& p) {
  const btfx::svd_factors one = btfx::randomized_svd::compress(src, p);
  const btfx::svd_factors many = btfx::mpi::randomized_svd(world, src, p);
  const btfx::mpi::column_share mine = btfx::mpi::share_of(src.cols(), world.rank(), world.size());
  REQUIRE(many.u.rows() == one.u.rows());
  REQUIRE(many.u.cols() == one.u.cols());
  REQUIRE(many.v.rows() == mine.count);
  const double scale = one.sigma(0);
  CHECK((many.sigma - one.sigma).norm() <= 1e-10 * scale);
  CHECK((many.u - one.u).norm() <= 1e-8);
  CHECK((many.v - one.v.middleRows(mine.first, mine.count)).norm() <= 1e-8);
}

}  // namespace

TEST_CASE("communicator: sums are the same bits on every rank and do not depend on the MPI library", "[mpi]") {
  Eigen::MatrixXd m(3, 2);
  m << 1e16, world.rank(), 1.0 / 3.0, -1, 0.1 * world.rank(), 2;
  world.sum(m);
  const double n = world.size();
  CHECK(m(0, 0) == 1e16 * n);
  CHECK(m(0, 1) == Approx(n * (n - 1) / 2));
  CHECK(m(2, 1) == 2 * n);
  // The same bits everywhere: rank 0's matrix broadcast and compared.
  Eigen::MatrixXd root = m;
  world.broadcast(root.data(), std::size_t(root.size()), 0);
  CHECK(root == m);
  CHECK(world.max(double(world.rank())) == n - 1);
  CHECK(world.all_gather(std::vector<int>{world.rank(), 7}).size() == std::size_t(2 * world.size()));
  CHECK(world.broadcast(world.rank() == 0 ? std::string("from rank 0") : std::string(), 0) == "from rank 0");
}

TEST_CASE("communicator: one rank's failure is the same error on every rank, naming that rank", "[mpi]") {
  const int last = world.size() - 1;
  try {
    world.step("the step", [&] {
      if (world.rank() == last) btfx::fail(btfx::errc::invalid_input, "bad share");
    });
    FAIL("no rank threw");
  } catch (const btfx::mpi::agreed_error& e) {
    CHECK(e.code() == btfx::errc::invalid_input);
    CHECK(std::string(e.what()) ==
          "the step: rank " + std::to_string(last) + " of " + std::to_string(world.size()) + " failed: bad share");
  }
  CHECK_NOTHROW(world.step("a step that works", [] {}));
}

TEST_CASE("distributed randomized SVD equals the one-process result for any number of ranks", "[mpi][tsvd]") {
  btfx::compression_params p;
  p.components = 8, p.power_iterations = 2, p.seed = 11;
  SECTION("a matrix in memory, and streamed in blocks") {
    const Eigen::MatrixXd s = mpi_test_matrix(90, 260, 3);
    require_same_factors(btfx::make_matrix_source(s), p);
    p.block_columns = 17;
    require_same_factors(btfx::as_streamed(btfx::make_matrix_source(s)), p);
  }
  SECTION("fewer columns per rank than k + p (the TSQR's triangles are short)") {
    const Eigen::MatrixXd s = mpi_test_matrix(40, 23, 4);
    p.components = 5, p.power_iterations = 1;
    require_same_factors(btfx::make_matrix_source(s), p);
  }
  SECTION("a simulated measurement: the virtual dome over leather, texels split across ranks") {
    const auto smp = btfx::angular_sampling::coarse();
    const auto map = btfx::sim::surface_map::of(btfx::sim::leather{}, 0, 0, 12, 10);
    const btfx::sim::dome_simulator<> dome(map, smp, 1);
    p.components = 6;
    require_same_factors(dome, p);
  }
  SECTION("a non-finite value names its column in the whole matrix") {
    // A NaN in every rank's first column: each rank stops in its first pass, before any collective.
    Eigen::MatrixXd s = mpi_test_matrix(20, 40, 5);
    const btfx::mpi::column_share mine = btfx::mpi::share_of(40, world.rank(), world.size());
    btfx_test::fp_traps_off quiet;
    for (int r = 0; r < world.size(); ++r) s(3, btfx::mpi::share_of(40, r, world.size()).first) = std::nan("");
    const auto whole = btfx::make_matrix_source(s);
    const btfx::column_range<decltype(whole)> local(whole, mine.first, mine.count);
    CHECK_THROWS_WITH(btfx::randomized_svd::compress(local, p, btfx::mpi::column_split(world, mine, 40)),
                      Catch::Contains("texel column " + std::to_string(mine.first) + ";"));
  }
}

TEST_CASE("collective_btf_writer: every rank's rows in one file, byte for byte write_fmf's", "[mpi][io]") {
  const auto btf = btfx_mpi_test::leather_btf(9, 7, 5);
  const std::string dir = shared_folder("writer");
  if (world.rank() == 0) btfx::write_fmf(btf, dir + "/one.btf");
  btfx::fmf_write_options o;
  const btfx::btf_file_layout layout = btfx::fmf_layout(btf, 9, 7, o, dir + "/many.btf");
  SECTION("rows by texel share") {
    btfx::mpi::collective_btf_writer w(world, layout, dir + "/many.btf");
    const auto mine = btfx::mpi::share_of(63, world.rank(), world.size());
    w.write_rows(0, mine.first, btf.eigen_textures().middleRows(mine.first, mine.count));
    w.commit();
    world.barrier();
    CHECK(file_bytes(dir + "/many.btf") == file_bytes(dir + "/one.btf"));
  }
  SECTION("tiles by rank, gathered from source rows") {
    btfx::mpi::collective_btf_writer w(world, layout, dir + "/tiles.btf");
    const btfx::tile_grid grid(9, 7, 4, 3);
    const auto [first, last] = grid.range(world.rank() + 1, world.size());
    for (index_t i = first; i < last; ++i) {
      const btfx::tile t = grid[i];
      std::vector<index_t> rows;
      for (index_t j = 0; j < t.texels(); ++j) rows.push_back(t.x + j % t.width + 9 * (t.y + j / t.width));
      w.write_tile_rows(0, t.x, t.y, t.width, t.height, btf.eigen_textures(), rows);
    }
    w.commit();
    world.barrier();
    CHECK(file_bytes(dir + "/tiles.btf") == file_bytes(dir + "/one.btf"));
  }
  SECTION("a rank that fails, or a texel nobody wrote: every rank throws, nothing under the name, no temporary") {
    for (const bool fail_one : {true, false}) {
      INFO((fail_one ? "one rank fails" : "rank 0's rows are missing"));
      const std::string out = dir + (fail_one ? "/failed.btf" : "/short.btf");
      btfx::mpi::collective_btf_writer w(world, layout, out);
      const auto mine = btfx::mpi::share_of(63, world.rank(), world.size());
      std::exception_ptr failure;
      if (fail_one && world.rank() == world.size() - 1)
        failure = std::make_exception_ptr(btfx::error(btfx::errc::io, "disk full"));
      else if (fail_one || world.rank() != 0)
        w.write_rows(0, mine.first, btf.eigen_textures().middleRows(mine.first, mine.count));
      try {
        w.commit(failure);
        FAIL("commit did not throw");
      } catch (const btfx::error& e) {
        const std::string what = e.what();
        if (fail_one) CHECK(what.find("rank " + std::to_string(world.size() - 1) + " of") != std::string::npos);
        else CHECK(what.find("texel rows of 63") != std::string::npos);
      }
      world.barrier();
      CHECK_FALSE(std::filesystem::exists(out));
      CHECK_FALSE(std::filesystem::exists(w.temp_path()));
    }
  }
  SECTION("a folder that does not exist: a clear error on every rank") {
    try {
      btfx::mpi::collective_btf_writer w(world, layout, dir + "/no/such/folder.btf");
      FAIL("opened");
    } catch (const btfx::mpi::agreed_error& e) {
      CHECK(std::string(e.what()).find("cannot create") != std::string::npos);
    }
  }
}

TEST_CASE("row shares: the ranks measure the global statistics of the whole scans bit for bit", "[mpi][tiles]") {
  using F = btfx::features<btfx::surface_descriptor, btfx::colour>;
  const index_t w = 9, h = 300;
  std::srand(17);  // the same images on every rank
  btfx::image_set scans, topviews;
  for (size_t o = 0; o < 4; ++o) {
    scans[o] = btfx::image<float>(w, h, 3);
    scans[o].planes() = (Eigen::MatrixXf::Random(w * h, 3).array() * 0.4f + 0.5f).matrix();
    topviews[o] = btfx::image<float>(6, 5, 3);
    topviews[o].planes() = (Eigen::MatrixXf::Random(30, 3).array() * 0.3f + 0.4f).matrix();
  }
  btfx::feature_params p;
  p.radius = 1, p.w_s = 1, p.w_c = 3;
  const auto whole = btfx::measure_global_statistics<F>(topviews, scans, p, 1);
  const auto share = btfx::mpi::plan_row_share(w, h, 4, 5, p.radius, world.rank(), world.size());
  if (world.size() > 1) CHECK(share.rows < h);  // a share, not the whole
  btfx::image_set band;
  for (size_t o = 0; o < 4; ++o) {
    band[o] = btfx::image<float>(w, share.rows, 3);
    band[o].planes() = scans[o].planes().middleRows(share.first_row * w, share.rows * w);
  }
  band.first_row = share.first_row, band.whole_rows = h;
  const auto g = btfx::mpi::measure_global_statistics<F>(world, topviews, band, p, 1);
  CHECK(g.alignment == whole.alignment);
  for (int i = 0; i < 2; ++i) {
    CHECK(std::get<0>(g.features).mu[i] == std::get<0>(whole.features).mu[i]);
    CHECK(std::get<0>(g.features).sigma[i] == std::get<0>(whole.features).sigma[i]);
  }
  // Every tile of this rank's range reads only its rows and gets the whole scans' constraint vectors.
  const btfx::tile_grid grid(w, h, 4, 5);
  const auto [first, last] = grid.range(world.rank() + 1, world.size());
  for (index_t i = first; i < last; ++i)
    REQUIRE(btfx::tile_constraint_vectors(band, g, p, grid[i]) ==
            btfx::tile_constraint_vectors(scans, whole, p, grid[i]));
  // A tile outside the share is refused, not read past the rows held.
  if (share.first_row > 0) CHECK_THROWS_AS(btfx::tile_constraint_vectors(band, g, p, grid[0]), btfx::error);
}
