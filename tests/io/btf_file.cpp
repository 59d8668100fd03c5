#include <btfx/io/btf_file.hpp>
#include <btfx/sim/ground_truth.hpp>
#include <btfx/sim/leather.hpp>

#include "../test_support.hpp"

#include <catch2/catch.hpp>

TEST_CASE("btf_file reads either layout by its signature and writes either, converting", "[io][btf_file]") {
  btfx::sim::ground_truth_params gp;
  gp.size = 12, gp.sample_size = 8, gp.compression.components = 4;
  const auto g = btfx::sim::simulate_ground_truth(btfx::sim::leather{}, gp);
  const std::string fmf = btfx_test::data_path("btf_file.fmf.btf"), dfmf = btfx_test::data_path("btf_file.dfmf.btf");
  const btfx::btf_file t(g.sample);
  btfx::btf_write_options o;
  t.write(fmf);
  o.format = btfx::btf_kind::dfmf;
  t.write(dfmf, o);
  CHECK(btfx::btf_file::kind_of(fmf) == btfx::btf_kind::fmf);
  CHECK(btfx::btf_file::kind_of(dfmf) == btfx::btf_kind::dfmf);

  const btfx::btf_file a = btfx::btf_file::read(fmf), b = btfx::btf_file::read(dfmf);
  CHECK(a.kind() == btfx::btf_kind::fmf);
  CHECK(a.path() == fmf);
  CHECK(a.blocks() == 1);
  CHECK(b.kind() == btfx::btf_kind::dfmf);
  CHECK(b.blocks() == 3);
  CHECK(b.width() == a.width());
  CHECK_THROWS_AS(a.dfmf(), btfx::error);
  CHECK_THROWS_AS(b.fmf(), btfx::error);
  // RGB DFMF ↔ FMF is exact up to float rounding: the same topview images.
  const auto sel = btfx::find_topview(a.sampling(), 22.0);
  const auto ta = a.topview_images(sel), tb = b.topview_images(sel);
  for (size_t i = 0; i < 4; ++i) CHECK((ta[i].planes() - tb[i].planes()).cwiseAbs().maxCoeff() < 1e-4f);
  // Truncation on write; the kind by name.
  o.format = btfx::btf_kind::fmf;
  o.components = 2;
  a.write(btfx_test::data_path("btf_file.k2.btf"), o);
  CHECK(btfx::btf_file::read(btfx_test::data_path("btf_file.k2.btf")).fmf().components() == 2);
  CHECK(btfx::parse_btf_kind("dfmf") == btfx::btf_kind::dfmf);
  CHECK_THROWS_WITH(btfx::parse_btf_kind("exr", "--format"),
                    Catch::Contains("--format must be fmf or dfmf, got 'exr'"));
}
