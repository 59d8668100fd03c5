// Tiles: the grid, tiled extrapolation against untiled (bit for bit), the progressive writer against the whole-file
// writers (byte for byte), and split jobs through part files and merge_btf_parts.
#include <btfx/btfx.hpp>
#include <btfx/io/progressive_btf.hpp>

#include "../test_support.hpp"

#include <catch2/catch.hpp>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <stdexcept>

using btfx::index_t;

namespace {
btfx::sim::ground_truth<float> truth() {
  btfx::sim::ground_truth_params p;
  p.size = 37;  // no tile size below divides it
  p.sample_size = 20;
  p.compression.components = 6;
  p.compression.block_columns = 512;
  return btfx::sim::simulate_ground_truth(btfx::sim::leather{}, p);
}
const btfx::sim::ground_truth<float>& shared_truth() {
  static const auto g = truth();
  return g;
}
btfx::extrapolation_params params(index_t radius, index_t tw, index_t th) {
  btfx::extrapolation_params p;
  p.features.radius = radius;
  p.features.w_s = 1.0;  // the surface descriptor: μ, σ of Eq. 4 must be global
  p.tile_width = tw;
  p.tile_height = th;
  p.search.threads = 2;
  return p;
}
std::vector<std::uint8_t> bytes_of(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}
template <class Matrix>
bool same_bits(const Matrix& a, const Matrix& b) {
  return a.rows() == b.rows() && a.cols() == b.cols() &&
         std::memcmp(a.data(), b.data(), sizeof(typename Matrix::Scalar) * size_t(a.size())) == 0;
}
}  // namespace

TEST_CASE("tile_grid covers the output once, ranges split it in order", "[extrap][tiles]") {
  const btfx::tile_grid g(37, 23, 8, 5);
  REQUIRE(g.size() == 5 * 5);
  std::vector<int> hits(37 * 23, 0);
  for (index_t i = 0; i < g.size(); ++i) {
    const btfx::tile t = g[i];
    CHECK(t.width >= 1);
    CHECK(t.width <= 8);
    CHECK(t.height <= 5);
    for (index_t j = 0; j < t.texels(); ++j) ++hits[size_t(t.texel_of(j, 37))];
    CHECK(t.texel_of(t.texels() - 1, 37) == t.x + t.width - 1 + 37 * (t.y + t.height - 1));
  }
  for (int h : hits) REQUIRE(h == 1);
  CHECK(g[24] == btfx::tile{32, 20, 5, 3});
  index_t next = 0;
  for (index_t part = 1; part <= 4; ++part) {
    const auto [a, b] = g.range(part, 4);
    CHECK(a == next);
    next = b;
  }
  CHECK(next == g.size());
  CHECK(g[0].halo(2, 37, 23) == btfx::tile{0, 0, 10, 7});
  CHECK(g[12].halo(1, 37, 23) == btfx::tile{15, 9, 10, 7});
  CHECK_THROWS_AS(g.range(0, 4), btfx::error);
  CHECK_THROWS_AS(btfx::tile_grid(37, 23, 0, 5), btfx::error);
}

TEST_CASE("tiled extrapolation equals untiled bit for bit", "[extrap][tiles]") {
  const auto& g = shared_truth();
  for (index_t radius : {0, 1, 2}) {
    btfx::pixel_extrapolator<> whole;
    const auto ref = whole.run(g.sample, g.scans, params(radius, 37, 37));  // one tile
    REQUIRE(ref.btf.width() == 37);
    for (auto [tw, th] : {std::pair<index_t, index_t>{8, 5}, {3, 7}, {1, 1}, {36, 2}}) {
      if (radius > 0 && tw == 1) continue;  // 1369 one-texel tiles: slow under sanitizers; R > 0 is covered by 3×7
      INFO("R = " << radius << ", tiles " << tw << "x" << th);
      btfx::pixel_extrapolator<> tiled;
      const auto r = tiled.run(g.sample, g.scans, params(radius, tw, th));
      CHECK(r.matches.index == ref.matches.index);
      CHECK(r.matches.distance == ref.matches.distance);
      CHECK(same_bits(r.btf.eigen_textures(), ref.btf.eigen_textures()));
    }
    // One tile alone, after prepare: the rows of that region of the whole run.
    btfx::pixel_extrapolator<> one;
    const auto p = params(radius, 8, 5);
    one.prepare(g.sample, g.scans, p);
    const btfx::tile t{29, 31, 8, 6};
    const auto part = one.run(g.sample, g.scans, t, p);
    CHECK(same_bits(part.btf.eigen_textures(), ref.btf.crop(t.x, t.y, t.width, t.height).eigen_textures()));
  }
}

TEST_CASE("tile constraint vectors equal the whole image's, from global statistics", "[extrap][tiles]") {
  const auto& g = shared_truth();
  using F = btfx::features<btfx::surface_descriptor, btfx::colour>;
  const btfx::image_set topviews = btfx::topview_images(g.sample, g.topview);
  for (index_t radius : {0, 1}) {
    auto p = params(radius, 8, 5).features;
    // The independent reference: the features module on the whole aligned scans (Eq. 1–5, Sec. 3.2.4).
    btfx::image_set aligned = g.scans;
    btfx::apply_histogram_alignment(aligned, btfx::histogram_alignment_factors(topviews, g.scans));
    const btfx::constraint_matrix whole = F::compute(aligned, p);
    const auto stats = btfx::measure_global_statistics<F>(topviews, g.scans, p, 2, 3);
    const auto stats1 = btfx::measure_global_statistics<F>(topviews, g.scans, p, 1, 37);
    CHECK(std::get<0>(stats.features).mu[0] == Approx(std::get<0>(stats1.features).mu[0]).epsilon(1e-12));
    const btfx::tile t{5, 9, 11, 6};
    const btfx::constraint_matrix c = btfx::tile_constraint_vectors(g.scans, stats, p, t);
    REQUIRE(c.cols() == whole.cols());
    double worst = 0;
    for (index_t j = 0; j < t.texels(); ++j) {
      const index_t at = t.x + j % t.width + 37 * (t.y + j / t.width);
      worst = std::max(worst, double((c.row(j) - whole.row(at)).cwiseAbs().maxCoeff()));
    }
    CHECK(worst < 1e-5);  // μ, σ summed in another order: the last bits may differ
    // Colour alone has no global statistics besides f_c: exactly the features module's values.
    p.w_s = 0;
    const auto colour_stats = btfx::measure_global_statistics<F>(topviews, g.scans, p);
    const btfx::constraint_matrix cc = btfx::tile_constraint_vectors(g.scans, colour_stats, p, t);
    const btfx::constraint_matrix wc = F::compute(aligned, p);
    for (index_t j = 0; j < t.texels(); ++j) REQUIRE(cc.row(j) == wc.row(t.x + j % t.width + 37 * (t.y + j / t.width)));
  }
}

TEST_CASE("tiles crop a set's given lightness with its images (L* computed before downsampling)", "[extrap][tiles]") {
  const auto& g = shared_truth();
  using F = btfx::features<btfx::surface_descriptor, btfx::colour>;
  const btfx::image_set topviews = btfx::topview_images(g.sample, g.topview);
  const auto f = btfx::histogram_alignment_factors(topviews, g.scans);
  btfx::image_set scans = g.scans;
  for (size_t o = 0; o < 4; ++o) {
    scans.lightness[o] = btfx::lightness_image(g.scans[o], &f);
    for (index_t t = 0; t < scans.lightness[o].texels(); ++t)
      scans.lightness[o].planes()(t, 0) += float((t * 7 + index_t(o)) % 5);
  }
  btfx::image_set aligned = scans;
  btfx::apply_histogram_alignment(aligned, f);
  const auto p = params(1, 8, 5).features;
  const btfx::constraint_matrix whole = F::compute(aligned, p);
  const auto stats = btfx::measure_global_statistics<F>(topviews, scans, p, 2, 3);
  const btfx::tile t{5, 9, 11, 6};
  const btfx::constraint_matrix c = btfx::tile_constraint_vectors(scans, stats, p, t);
  double worst = 0;
  for (index_t j = 0; j < t.texels(); ++j)
    worst = std::max(
        worst, double((c.row(j) - whole.row(t.x + j % t.width + 37 * (t.y + j / t.width))).cwiseAbs().maxCoeff()));
  CHECK(worst < 1e-5);
  // The perturbed lightness is what they used: without it the descriptor columns differ.
  const btfx::constraint_matrix own = F::compute(
      [&] {
        btfx::image_set a = aligned;
        a.lightness = {};
        return a;
      }(),
      p);
  CHECK((own - whole).cwiseAbs().maxCoeff() > 0.1f);
}

TEST_CASE("run_tiles hands results over in tile order for any thread count", "[extrap][tiles]") {
  const btfx::tile_grid g(37, 23, 8, 5);
  for (unsigned threads : {1u, 2u, 3u, 7u, 40u}) {
    std::vector<index_t> seen;
    std::atomic<int> inner_max{0};
    btfx::run_tiles(
        g, 3, 22, threads,
        [&](const btfx::tile& t, unsigned inner) {
          inner_max = std::max(inner_max.load(), int(inner));
          return t.x + 1000 * t.y;
        },
        [&](const btfx::tile& t, index_t v) {
          CHECK(v == t.x + 1000 * t.y);
          seen.push_back(v);
        });
    REQUIRE(seen.size() == 19);
    for (index_t i = 3; i < 22; ++i) CHECK(seen[size_t(i - 3)] == g[i].x + 1000 * g[i].y);
    CHECK(inner_max.load() >= 1);
  }
  // An empty range does nothing; an exception in work or sink reaches the caller after the workers stop.
  btfx::run_tiles(
      g, 5, 5, 2, [](const btfx::tile&, unsigned) { return 0; }, [](const btfx::tile&, int) { FAIL("sink called"); });
  CHECK_THROWS_WITH(btfx::run_tiles(
                        g, 0, g.size(), 2,
                        [](const btfx::tile& t, unsigned) {
                          if (t.y == 10) throw std::runtime_error("tile failed");
                          return 0;
                        },
                        [](const btfx::tile&, int) {}),
                    "tile failed");
  int sunk = 0;
  CHECK_THROWS_WITH(btfx::run_tiles(
                        g, 0, g.size(), 2, [](const btfx::tile&, unsigned) { return 0; },
                        [&](const btfx::tile&, int) {
                          if (++sunk == 4) throw std::runtime_error("disk full");
                        }),
                    "disk full");
  CHECK(sunk == 4);
}

TEST_CASE("match_tiles gives the same matches for 1, 2 and 3 threads", "[extrap][tiles]") {
  const auto& g = shared_truth();
  for (index_t radius : {0, 2}) {
    std::vector<btfx::match_result> per_threads;
    for (unsigned threads : {1u, 2u, 3u}) {
      auto p = params(radius, 8, 5);
      p.search.threads = threads;
      btfx::pixel_extrapolator<> ex;
      ex.prepare(g.sample, g.scans, p);
      btfx::match_result all;
      index_t next = 0;
      ex.match_tiles(g.scans, 0, ex.grid(p).size(), p, [&](const btfx::tile& t, const btfx::match_result& m) {
        CHECK(t == ex.grid(p)[next++]);
        all.index.insert(all.index.end(), m.index.begin(), m.index.end());
        all.distance.insert(all.distance.end(), m.distance.begin(), m.distance.end());
      });
      CHECK(next == ex.grid(p).size());
      per_threads.push_back(std::move(all));
    }
    for (const auto& m : per_threads) {
      CHECK(m.index == per_threads[0].index);
      CHECK(m.distance == per_threads[0].distance);
    }
  }
}

TEST_CASE("tiled random assignment is position-addressed", "[extrap][tiles]") {
  const auto& g = shared_truth();
  btfx::pixel_extrapolator<btfx::features<btfx::surface_descriptor, btfx::colour>, btfx::random_search> a, b;
  const auto ra = a.run(g.sample, g.scans, params(0, 37, 37));
  const auto rb = b.run(g.sample, g.scans, params(0, 6, 4));
  CHECK(ra.matches.index == rb.matches.index);
}

TEST_CASE("the progressive writer writes what write_fmf and write_dfmf write", "[extrap][tiles][io]") {
  const auto& g = shared_truth();
  btfx::pixel_extrapolator<> ex;
  const auto p = params(1, 8, 5);
  const auto whole = ex.run(g.sample, g.scans, p);
  const btfx::tile_grid grid(37, 37, 8, 5);
  for (int ss : {2, 4}) {
    btfx::fmf_write_options o;
    o.scalar_size = ss;
    const std::string ref = btfx_test::data_path("tiles_ref.btf"), out = btfx_test::data_path("tiles_prog.btf");
    btfx::write_fmf(whole.btf, ref, o);
    {
      btfx::progressive_btf_writer w(btfx::fmf_layout(g.sample, 37, 37, o, out), out);
      for (index_t i = grid.size() - 1; i >= 0; --i) {  // any order
        const auto t = ex.run(g.sample, g.scans, grid[i], p);
        w.write_tile(0, grid[i].x, grid[i].y, grid[i].width, grid[i].height, t.btf.eigen_textures());
      }
      w.commit();
    }
    CHECK(bytes_of(out) == bytes_of(ref));
  }
  // DFMF: one block per channel, each copying the same texel's rows.
  const auto d = btfx::to_dfmf(g.sample);
  std::vector<btfx::dfmf_btf<float>::matrix> rows;
  for (index_t c = 0; c < d.channels(); ++c)
    rows.push_back(btfx::copy_eigen_texture_rows<float>(d.channel(c).eigen_textures(), whole.matches));
  const std::string ref = btfx_test::data_path("tiles_ref.dfmf"), out = btfx_test::data_path("tiles_prog.dfmf");
  btfx::write_dfmf(d.with_eigen_textures(rows, 37, 37), ref);
  {
    btfx::progressive_btf_writer w(btfx::dfmf_layout(d, 37, 37, {}, out), out);
    for (index_t i = 0; i < grid.size(); ++i) {
      const btfx::tile t = grid[i];
      btfx::match_result m;
      for (index_t j = 0; j < t.texels(); ++j) {
        const auto at = size_t(t.x + j % t.width + 37 * (t.y + j / t.width));
        m.index.push_back(whole.matches.index[at]);
      }
      for (index_t c = 0; c < d.channels(); ++c)
        w.write_tile(c, t.x, t.y, t.width, t.height,
                     btfx::copy_eigen_texture_rows<float>(d.channel(c).eigen_textures(), m));
    }
    w.commit();
  }
  CHECK(bytes_of(out) == bytes_of(ref));
}

TEST_CASE("gathered tiles (write_tile_rows) write what write_fmf writes, at every precision", "[extrap][tiles][io]") {
  const auto& g = shared_truth();
  btfx::pixel_extrapolator<> ex;
  const auto p = params(0, 8, 5);
  const auto whole = ex.run(g.sample, g.scans, p);
  const btfx::tile_grid grid(37, 37, 8, 5);
  const auto wide = g.sample.with_storage<double>();  // the same values as double rows
  for (int ss : {2, 4, 8}) {  // f16 and f64 from float rows are encoded, f32 from float and f64 from double gathered
    btfx::fmf_write_options o;
    o.scalar_size = ss;
    const std::string ref = btfx_test::data_path("gather_ref.btf"), out = btfx_test::data_path("gather_prog.btf"),
                      out_wide = btfx_test::data_path("gather_wide.btf");
    btfx::write_fmf(whole.btf, ref, o);
    {
      btfx::progressive_btf_writer w(btfx::fmf_layout(g.sample, 37, 37, o, out), out);
      btfx::progressive_btf_writer w_wide(btfx::fmf_layout(g.sample, 37, 37, o, out_wide), out_wide);
      for (index_t i = grid.size() - 1; i >= 0; --i) {
        const btfx::tile t = grid[i];
        std::vector<index_t> index;
        for (index_t j = 0; j < t.texels(); ++j)
          index.push_back(whole.matches.index[size_t(t.x + j % t.width + 37 * (t.y + j / t.width))]);
        w.write_tile_rows(0, t.x, t.y, t.width, t.height, g.sample.eigen_textures(), index);
        w_wide.write_tile_rows(0, t.x, t.y, t.width, t.height, wide.eigen_textures(), index);
      }
      w.commit();
      w_wide.commit();
    }
    CHECK(bytes_of(out) == bytes_of(ref));
    CHECK(bytes_of(out_wide) == bytes_of(ref));
  }
  SECTION("a non-finite source row, a row out of range and a wrong row count are refused; no file is left") {
    const std::string out = btfx_test::data_path("gather_bad.btf");
    std::filesystem::remove(out);
    btfx::tsvd_btf<float>::matrix vs = g.sample.eigen_textures();
    vs(3, 1) = std::numeric_limits<float>::quiet_NaN();
    {
      btfx::progressive_btf_writer w(btfx::fmf_layout(g.sample, 2, 1, {}, out), out);
      CHECK_THROWS_WITH(w.write_tile_rows(0, 0, 0, 2, 1, vs, {0, 3}), Catch::Contains("source row 3 is not finite"));
      CHECK_THROWS_WITH(w.write_tile_rows(0, 0, 0, 2, 1, vs, {0, vs.rows()}), Catch::Contains("source row"));
      CHECK_THROWS_WITH(w.write_tile_rows(0, 0, 0, 2, 1, vs, {0}), Catch::Contains("tile needs 2 rows"));
      w.write_tile_rows(0, 0, 0, 2, 1, vs, {0, 1});
      btfx::fmf_write_options o16;
      o16.scalar_size = 2;
      btfx::progressive_btf_writer w16(btfx::fmf_layout(g.sample, 2, 1, o16, out), out);
      CHECK_THROWS_WITH(w16.write_tile_rows(0, 0, 0, 2, 1, vs, {3, 0}),
                        Catch::Contains("row 3, component 1 is not finite"));
      vs(2, 0) = 1e5f;  // beyond f16: named by its source row, encoded or not
      CHECK_THROWS_WITH(w16.write_tile_rows(0, 0, 0, 2, 1, vs, {0, 2}),
                        Catch::Contains("row 2, component 0 = 100000 exceeds the range of f16"));
    }
    CHECK_FALSE(std::filesystem::exists(out));
    CHECK(btfx_test::temporaries("gather_bad").empty());
  }
}

TEST_CASE("the progressive writer refuses gaps and overlaps and leaves no file", "[extrap][tiles][io]") {
  const auto& g = shared_truth();
  const std::string out = btfx_test::data_path("tiles_gap.btf");
  std::filesystem::remove(out);
  const btfx::tsvd_btf<float>::matrix rows = btfx::tsvd_btf<float>::matrix::Zero(4, g.sample.components());
  {
    btfx::progressive_btf_writer w(btfx::fmf_layout(g.sample, 4, 2, {}, out), out);
    w.write_tile(0, 0, 0, 2, 2, rows);
    CHECK_THROWS_WITH(w.write_tile(0, 1, 0, 2, 2, rows), Catch::Contains("written twice"));
    CHECK_THROWS_WITH(w.write_tile(0, 3, 0, 2, 2, rows), Catch::Contains("is not a part of the 4x2 output"));
    CHECK_THROWS_WITH(w.commit(), Catch::Contains("texel (2, 0)") && Catch::Contains("never written"));
  }
  CHECK_FALSE(std::filesystem::exists(out));
  CHECK(btfx_test::temporaries("tiles_gap").empty());
}

TEST_CASE("a job split into parts merges into the one-process file", "[extrap][tiles][io]") {
  const auto& g = shared_truth();
  const auto p = params(1, 8, 5);
  btfx::pixel_extrapolator<> ex;
  const auto whole = ex.run(g.sample, g.scans, p);
  const std::string ref = btfx_test::data_path("parts_ref.btf");
  btfx::write_fmf(whole.btf, ref);
  const btfx::tile_grid grid(37, 37, 8, 5);
  std::vector<std::string> parts;
  for (index_t part = 1; part <= 3; ++part) {
    parts.push_back(btfx_test::data_path("parts_" + std::to_string(part) + ".part"));
    btfx::pixel_extrapolator<> worker;  // each process measures the global statistics itself
    worker.prepare(g.sample, g.scans, p);
    btfx::btf_part_writer w(btfx::fmf_layout(g.sample, 37, 37, {}, parts.back()), parts.back(), part, 3, "R=1 job");
    const auto [first, last] = grid.range(part, 3);
    for (index_t i = first; i < last; ++i) {
      const btfx::tile t = grid[i];
      w.write_tile(0, t.x, t.y, t.width, t.height, worker.run(g.sample, g.scans, t, p).btf.eigen_textures());
    }
    w.commit();
  }
  const std::string out = btfx_test::data_path("parts_merged.btf");
  std::filesystem::remove(out);
  btfx::merge_btf_parts({parts[2], parts[0], parts[1]}, out);  // any order
  CHECK(bytes_of(out) == bytes_of(ref));
  CHECK(btfx::read_fmf(out).eigen_textures() == whole.btf.eigen_textures());

  std::filesystem::remove(out);
  CHECK_THROWS_WITH(btfx::merge_btf_parts({parts[0], parts[2]}, out), Catch::Contains("part 2 of 3 is missing"));
  CHECK_THROWS_WITH(btfx::merge_btf_parts({parts[0], parts[1], parts[1]}, out), Catch::Contains("given twice"));
  const std::string other = btfx_test::data_path("parts_other.part");
  {
    btfx::btf_part_writer w(btfx::fmf_layout(g.sample, 37, 37, {}, other), other, 2, 3, "R=0 job");
    w.commit();
  }
  CHECK_THROWS_WITH(btfx::merge_btf_parts({parts[0], other, parts[2]}, out), Catch::Contains("different jobs"));
  const auto bytes = bytes_of(parts[1]);
  const std::string cut = btfx_test::data_path("parts_cut.part");
  std::ofstream(cut, std::ios::binary)
      .write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size() - 9));
  CHECK_THROWS_WITH(btfx::merge_btf_parts({parts[0], cut, parts[2]}, out),
                    Catch::Contains("not a complete btfx part file"));
  CHECK_THROWS_WITH(btfx::merge_btf_parts({ref}, out), Catch::Contains("signature !BTFXPART1 missing"));
  CHECK_FALSE(std::filesystem::exists(out));
  CHECK(btfx_test::temporaries("parts_merged").empty());
}

namespace {
/// Reads one texel left and right (edges clamped), and says so: tiles give it a one-texel halo.
struct horizontal_difference {
  static constexpr index_t footprint = 1;
  static const char* name() noexcept { return "horizontal_difference"; }
  static double weight(const btfx::feature_params&) noexcept { return 1.0; }
  static index_t dimensions(const btfx::image_set&) noexcept { return 1; }
  static void compute(const btfx::image_set& s, Eigen::Ref<btfx::constraint_matrix> out) {
    const index_t w = s[0].width();
    for (index_t t = 0; t < s[0].texels(); ++t) {
      const index_t x = t % w, y = t / w;
      out(t, 0) = s[0](std::min(x + 1, w - 1), y, 0) - s[0](std::max<index_t>(x - 1, 0), y, 0);
    }
  }
};
/// Depends on the whole image (its mean) and does not declare a footprint: computed on the whole output.
struct mean_removed {
  static const char* name() noexcept { return "mean_removed"; }
  static double weight(const btfx::feature_params&) noexcept { return 1.0; }
  static index_t dimensions(const btfx::image_set&) noexcept { return 1; }
  static void compute(const btfx::image_set& s, Eigen::Ref<btfx::constraint_matrix> out) {
    out.col(0) = s[1].plane(1).array() - s[1].plane(1).mean();
  }
};
template <class Features>
void check_tiling_invariance(index_t radius) {
  const auto& g = shared_truth();
  btfx::pixel_extrapolator<Features, btfx::naive_search> whole, tiled;
  const auto a = whole.run(g.sample, g.scans, params(radius, 37, 37));
  const auto b = tiled.run(g.sample, g.scans, params(radius, 5, 3));
  CHECK(a.matches.index == b.matches.index);
  CHECK(a.matches.distance == b.matches.distance);
}
}  // namespace

TEST_CASE("extractors that read neighbours or the whole image tile without seams", "[extrap][tiles]") {
  using btfx::colour;
  using btfx::features;
  STATIC_REQUIRE(btfx::tile_statistics<horizontal_difference>::footprint == 1);
  STATIC_REQUIRE(btfx::tile_statistics<mean_removed>::footprint == -1);
  STATIC_REQUIRE(btfx::detail::tiled_features<features<colour, horizontal_difference>>::footprint == 1);
  STATIC_REQUIRE(btfx::detail::tiled_features<features<colour, mean_removed>>::footprint == -1);
  check_tiling_invariance<features<horizontal_difference, colour>>(0);
  check_tiling_invariance<features<horizontal_difference, colour>>(1);
  check_tiling_invariance<features<colour, mean_removed>>(1);
  // The footprint matters: computed on bare tiles, the difference would see the tile's edge as the image's.
  const auto& g = shared_truth();
  using F = features<horizontal_difference>;
  const btfx::image_set topviews = btfx::topview_images(g.sample, g.topview);
  const auto p = params(0, 5, 3).features;
  const auto st = btfx::measure_global_statistics<F>(topviews, g.scans, p);
  const btfx::tile t{10, 10, 5, 3};
  const btfx::constraint_matrix c = btfx::tile_constraint_vectors(g.scans, st, p, t);
  btfx::image_set bare = btfx::crop(g.scans, t);
  btfx::apply_histogram_alignment(bare, st.alignment);
  CHECK(c != F::compute(bare, p));
}
