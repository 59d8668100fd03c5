#include "support.hpp"

#include <btfx/io/json_reader.hpp>

#include <catch2/catch.hpp>

#include <filesystem>

namespace fs = std::filesystem;
using btfx_test::data_path;
using btfx_test::error_of;
using btfx_test::file_bytes;

namespace {
btfx::extrapolation_report run_to(const btfx::btf_file& sample, const std::string& path, btfx::pipeline_params p = {},
                                  std::optional<btfx::tile_part> tiles = std::nullopt,
                                  std::optional<btfx::btf_kind> format = std::nullopt) {
  p.extrapolation.tile_width = p.extrapolation.tile_height = 7;
  btfx::extrapolation_output out;
  out.path = path;
  out.tiles = tiles;
  out.format = format;
  return btfx::extrapolate_to_file(sample, btfx::prepare_scans(btfx_test::pipeline_scans(), sample, p), p, out);
}
}  // namespace

TEST_CASE("extrapolate_to_file writes what write_fmf writes for pixel_extrapolator::run", "[pipeline]") {
  const btfx::btf_file sample = btfx_test::pipeline_sample();
  btfx::pipeline_params p;
  p.extrapolation.features.radius = 1;
  p.extrapolation.features.w_s = 1;
  const auto r = run_to(sample, data_path("pipeline_fmf.btf"), p);
  const auto whole = btfx::pixel_extrapolator<>().run(sample.fmf(), btfx_test::pipeline_truth().scans, p.extrapolation);
  btfx::write_fmf(whole.btf, data_path("pipeline_fmf_run.btf"));
  CHECK(file_bytes(data_path("pipeline_fmf.btf")) == file_bytes(data_path("pipeline_fmf_run.btf")));
  CHECK(r.width == 30);
  CHECK(r.tile_count == 25);  // 30 / 7 → 5 × 5 tiles
  CHECK(r.dimensions == whole.dimensions);
  double max = 0;
  for (double d : whole.matches.distance) max = std::max(max, d);
  CHECK(r.distance_max == max);
}

TEST_CASE("a DFMF sample: run matches on its decoded topview images and copies every channel's rows", "[pipeline]") {
  const btfx::btf_file sample = btfx_test::pipeline_sample(true);
  REQUIRE(sample.kind() == btfx::btf_kind::dfmf);
  const btfx::dfmf_btf<float>& d = sample.dfmf();
  const auto& scans = btfx_test::pipeline_truth().scans;
  const auto r = btfx::pixel_extrapolator<>().run(d, scans);

  // The decode path by hand: match on the topview images, copy row i(j) of each channel.
  const btfx::topview_selection sel = btfx::find_topview(d.sampling(), 22.0);
  const btfx::match_report m = btfx::pixel_extrapolator<>().match(btfx::topview_images(d, sel), scans);
  CHECK(r.matches.index == m.matches.index);
  CHECK(r.matches.distance == m.matches.distance);
  REQUIRE(r.btf.channels() == d.channels());
  CHECK(r.btf.colour().model == d.colour().model);
  for (btfx::index_t c = 0; c < d.channels(); ++c) {
    CHECK(r.btf.components(c) == d.components(c));
    CHECK(r.btf.channel(c).eigen_abrdfs() == d.channel(c).eigen_abrdfs());
    CHECK(r.btf.channel(c).eigen_textures() ==
          btfx::copy_eigen_texture_rows<float>(d.channel(c).eigen_textures(), m.matches));
  }
  // And the file the pipeline streams is what write_dfmf writes for it.
  run_to(sample, data_path("pipeline_dfmf.btf"));
  btfx::write_dfmf(r.btf, data_path("pipeline_dfmf_run.btf"));
  CHECK(file_bytes(data_path("pipeline_dfmf.btf")) == file_bytes(data_path("pipeline_dfmf_run.btf")));
}

TEST_CASE("the parts of a split job merge into the bytes of the whole file", "[pipeline]") {
  for (const bool dfmf : {false, true}) {
    const btfx::btf_file sample = btfx_test::pipeline_sample(dfmf);
    run_to(sample, data_path("pipeline_whole.btf"));
    std::vector<std::string> parts;
    for (btfx::index_t i = 3; i >= 1; --i) {
      parts.push_back(data_path("pipeline_part" + std::to_string(i) + ".part"));
      const auto r = run_to(sample, parts.back(), {}, btfx::tile_part{i, 3});
      CHECK(r.split);
      CHECK(r.grid_tiles == 25);
    }
    btfx::merge_btf_parts(parts, data_path("pipeline_merged.btf"));
    CHECK(file_bytes(data_path("pipeline_merged.btf")) == file_bytes(data_path("pipeline_whole.btf")));
    // A part of another job (another radius) does not merge with them.
    btfx::pipeline_params other;
    other.extrapolation.features.radius = 1;
    run_to(sample, parts[1], other, btfx::tile_part{2, 3});
    CHECK_THAT(error_of([&] { btfx::merge_btf_parts(parts, data_path("pipeline_bad.btf")); }),
               Catch::Contains("different jobs"));
  }
}

TEST_CASE("a format conversion writes what btf_file::write writes for the result", "[pipeline]") {
  const btfx::btf_file sample = btfx_test::pipeline_sample();
  run_to(sample, data_path("pipeline_as_dfmf.btf"), {}, std::nullopt, btfx::btf_kind::dfmf);
  run_to(sample, data_path("pipeline_as_fmf.btf"));
  btfx::btf_write_options o;
  o.format = btfx::btf_kind::dfmf;
  btfx::btf_file::read(data_path("pipeline_as_fmf.btf")).write(data_path("pipeline_as_dfmf_convert.btf"), o);
  CHECK(file_bytes(data_path("pipeline_as_dfmf.btf")) == file_bytes(data_path("pipeline_as_dfmf_convert.btf")));
  CHECK_THAT(error_of([&] {
               run_to(sample, data_path("pipeline_bad.btf"), {}, btfx::tile_part{1, 2}, btfx::btf_kind::dfmf);
             }),
             Catch::Contains("--tiles writes the sample's format"));
}

TEST_CASE("extrapolate_to_file refuses an output that is one of its inputs and leaves the input as it was",
          "[pipeline]") {
  const btfx::btf_file sample = btfx_test::pipeline_sample();
  const std::string before = file_bytes(sample.path());
  const std::string sym = data_path("pipeline_sample_link.btf"), hard = data_path("pipeline_sample_hard.btf");
  fs::remove(sym);
  fs::remove(hard);
  fs::create_symlink(sample.path(), sym);
  fs::create_hard_link(sample.path(), hard);
  for (const std::string& out : {sample.path(), sym, hard}) {
    CHECK_THAT(error_of([&] { run_to(sample, out); }),
               Catch::Contains("is the input") && Catch::Contains("would destroy the input"));
    CHECK(file_bytes(sample.path()) == before);
  }
  // A report over a scan is refused too.
  const std::string scan = data_path("pipeline_scan.pfm");
  btfx::write_pfm(btfx_test::pipeline_truth().scans[0], scan);
  btfx::pipeline_params p;
  btfx::raw_scans raw = btfx_test::pipeline_scans();
  raw.files = {scan, scan, scan, scan};
  btfx::extrapolation_output out;
  out.path = data_path("pipeline_ok.btf");
  out.report = scan;
  CHECK_THAT(error_of([&] { btfx::extrapolate_to_file(sample, btfx::prepare_scans(raw, sample, p), p, out); }),
             Catch::Contains("is the input '" + scan + "'"));
  CHECK_FALSE(fs::exists(out.path));
}

TEST_CASE("the report: the CLI's JSON schema, the distance map beside it", "[pipeline]") {
  const btfx::btf_file sample = btfx_test::pipeline_sample();
  btfx::pipeline_params p;
  p.search = btfx::parse_search_choice("kd");
  btfx::extrapolation_output out;
  out.path = data_path("pipeline_report.btf");
  out.report = data_path("pipeline_report.json");
  const auto r = btfx::extrapolate_to_file(sample, btfx::prepare_scans(btfx_test::pipeline_scans(), sample, p), p, out);
  const btfx::json_value doc = btfx::read_json_file(out.report);
  CHECK(doc.find("parameters")->find("search")->as_string() == "kd");
  CHECK(doc.find("match_distance")->find("map")->as_string() == "pipeline_report.match_distance.pfm");
  CHECK(doc.find("match_distance")->find("max")->as_number() == Approx(r.distance_max));
  const btfx::image<float> map = btfx::read_pfm(btfx::match_distance_file(out.report));
  CHECK(map.planes() == r.distance_map.planes());
  CHECK_THAT(error_of([] { btfx::parse_search_choice("fast", "--search"); }),
             Catch::Contains("--search must be default, kd, brute"));
}
