// mpi::convert_btf_file on the ranks of the job (mpirun -np 1 … 4): an FMF or DFMF as the source of a distributed
// conversion, each rank reading only its share of the eigen-texture rows, against the one-process btf_file::write.
#include "../test_support.hpp"
#include "mpi_support.hpp"

#include <btfx/btf.hpp>
#include <btfx/io/btf_file.hpp>
#include <btfx/mpi/distributed_conversion.hpp>

#include <catch2/catch.hpp>

#include <filesystem>
#include <string>
#include <vector>

using btfx::index_t;
namespace {
const btfx::mpi::communicator& conversion_world = btfx_mpi_test::world();
using btfx_mpi_test::file_bytes;

/// The linear values a file stands for (rows c + 3·(l + nL·v), one column per texel), whichever its layout.
Eigen::MatrixXd decoded_values(const btfx::btf_file& b) {
  Eigen::MatrixXd m;
  if (b.kind() == btfx::btf_kind::fmf) {
    const btfx::tsvd_linear_source<float> src(b.fmf());
    m.resize(src.rows(), src.cols());
    src.read_columns(0, src.cols(), m);
  } else {
    const btfx::dfmf_column_source<float> src(b.dfmf());
    m.resize(src.rows(), src.cols());
    src.read_columns(0, src.cols(), m);
  }
  return m;
}

/// `in` converted with `o` by one process (rank 0) and by all ranks; returns {one, many}.
std::pair<std::string, std::string> convert_both(const std::string& in, const btfx::btf_write_options& o,
                                                 const std::string& name) {
  const std::string one = in + "." + name + ".one", many = in + "." + name + ".many";
  if (conversion_world.rank() == 0) btfx::btf_file::read(in).write(one, o);
  btfx::mpi::convert_btf_file(conversion_world, in, many, o);
  conversion_world.barrier();
  return {one, many};
}
}  // namespace

TEST_CASE("convert_btf_file: a Bonn file converted on N ranks is the one-process file", "[mpi][io]") {
  const auto btf = btfx_mpi_test::leather_btf(11, 9, 6);
  const auto smp = btf.sampling();
  const std::string dir = btfx_mpi_test::shared_folder("conversion");
  const std::string fmf = dir + "/in.btf", rgb = dir + "/in_rgb.btf", ylog = dir + "/in_ylog.btf";
  if (conversion_world.rank() == 0) {
    btfx::write_fmf(btf, fmf);
    btfx::btf_write_options d;
    d.format = btfx::btf_kind::dfmf;
    btfx::btf_file(btf).write(rgb, d);
    d.colour = btfx::colour_model::ylog_u_over_y;
    btfx::btf_file(btf).write(ylog, d);
  }
  conversion_world.barrier();

  SECTION("a share read holds the whole read's rows of its texels") {
    const btfx::texel_share mine{conversion_world.rank(), conversion_world.size()};
    for (const std::string& f : {fmf, ylog}) {
      const btfx::btf_file whole = btfx::btf_file::read(f), share = btfx::btf_file::read(f, 0, mine);
      REQUIRE(share.width() * share.height() == mine.count(99));  // count × 1, or the whole 11 × 9 on one rank
      for (index_t b = 0; b < whole.blocks(); ++b)
        CHECK(share.eigen_textures(b) == whole.eigen_textures(b).middleRows(mine.first(99), mine.count(99)));
    }
  }
  SECTION("truncations and the exact DFMF -> FMF are row-local: the same bytes") {
    btfx::btf_write_options k3;
    k3.components = 3, k3.scalar_size = 2;
    btfx::btf_write_options to_fmf;
    to_fmf.format = btfx::btf_kind::fmf;
    for (const auto& [in, o, name] :
         {std::tuple{fmf, k3, "k3"}, std::tuple{ylog, k3, "k3"}, std::tuple{rgb, to_fmf, "fmf"}}) {
      const auto [one, many] = convert_both(in, o, name);
      CHECK(file_bytes(many) == file_bytes(one));
    }
  }
  SECTION("re-compressions and FMF -> DFMF (a TSQR across ranks) equal the one process to rounding") {
    btfx::btf_write_options to_rgb, to_ylog, to_fmf4, ylog_to_rgb;
    to_rgb.format = to_ylog.format = ylog_to_rgb.format = btfx::btf_kind::dfmf;
    to_ylog.colour = btfx::colour_model::ylog_u_over_y;
    ylog_to_rgb.colour = btfx::colour_model::rgb;
    to_fmf4.format = btfx::btf_kind::fmf, to_fmf4.components = 4;
    for (const auto& [in, o, name] : {std::tuple{fmf, to_rgb, "rgb"}, std::tuple{fmf, to_ylog, "ylog"},
                                      std::tuple{ylog, to_fmf4, "fmf4"}, std::tuple{ylog, ylog_to_rgb, "rgb"}}) {
      const auto [one, many] = convert_both(in, o, name);
      const btfx::btf_file a = btfx::btf_file::read(one), b = btfx::btf_file::read(many);
      REQUIRE(a.kind() == b.kind());
      REQUIRE(a.colour() == b.colour());
      const Eigen::MatrixXd va = decoded_values(a), vb = decoded_values(b);
      INFO(name << " from " << in);
      CHECK((va - vb).norm() <= 1e-5 * va.norm());
    }
  }
  SECTION("an f16 file whose S overflowed (stored as inf): Σ summed over the shares, the same bytes") {
    const double scale = 30000.0 / double(btf.eigen_textures().cwiseAbs().maxCoeff());
    const btfx::tsvd_btf<float> big(btf.eigen_abrdfs(), (btf.sigma().cast<double>() * scale).cast<float>(),
                                    (btf.eigen_textures().cast<double>() * scale).cast<float>(), smp, 11, 9, 3,
                                    btf.metadata());
    REQUIRE(big.sigma()(0) > 65504.0f);  // beyond f16: the file's S is +inf
    const std::string f16 = dir + "/in_f16.btf";
    btfx::fmf_write_options w;
    w.scalar_size = 2;
    if (conversion_world.rank() == 0) btfx::write_fmf(big, f16, w);
    conversion_world.barrier();
    btfx::btf_write_options k4;
    k4.components = 4;
    const auto [one, many] = convert_both(f16, k4, "k4");
    CHECK(file_bytes(many) == file_bytes(one));
    CHECK(btfx::read_fmf(one).sigma()(0) > 65504.0f);
  }
  SECTION("onto its own input: every rank refuses, the input untouched") {
    const std::vector<char> before = file_bytes(fmf);
    btfx::btf_write_options k2;
    k2.components = 2;
    CHECK_THROWS_AS(btfx::mpi::convert_btf_file(conversion_world, fmf, fmf, k2), btfx::mpi::agreed_error);
    CHECK_THROWS_WITH(btfx::mpi::convert_btf_file(conversion_world, dir + "/missing.btf", dir + "/x.btf", k2),
                      Catch::Contains("missing.btf"));
    conversion_world.barrier();
    CHECK(file_bytes(fmf) == before);
    CHECK_FALSE(std::filesystem::exists(dir + "/x.btf"));
  }
}
