// Pictures shared by btfx render, compare, error and demo: tone-mapped PNGs and the comparison page.
#pragma once

#include "bonn_files.hpp"

#include <btfx/render/perceptual_error.hpp>
#include <btfx/render/tone_mapping.hpp>
#include <btfx/render/viewer_data.hpp>

#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace cli {

/// Tone-maps a linear rendering and writes it as an 8-bit sRGB PNG.
void write_rendering(const btfx::image<float>& linear, const std::string& path, const btfx::tone_mapping_params& tone);

/// Writes Fig. 2 (histograms_{r,g,b}.png: BTF topview images | scans before | after histogram alignment) and
/// Fig. 3 (descriptors_{scans,sample}.png: I₀ | n₁ | n₂) into `dir`; returns (file, caption) of each.
std::vector<std::pair<std::string, std::string>> write_feature_figures(const std::string& dir,
                                                                       const btfx::image_set& topviews,
                                                                       const btfx::image_set& scans);

/// What `write_viewer` shows: one BTF, or two (A | B) with the per-texel error of B against A.
struct viewer_input {
  const btfx::tsvd_btf<float>* a = nullptr;
  const btfx::tsvd_btf<float>* b = nullptr;  ///< optional
  std::string a_name, b_name;
  const btfx::image<float>* error = nullptr;  ///< optional, A's size: texel_relative_error(A, B)
  btfx::viewer_lod_params lod;
};

/// Writes the WebGL2 viewer into `dir` (index.html, btf_a.js, btf_b.js; docs/viewer.md); returns a one-line summary
/// of the level of detail.
std::string write_viewer(const std::string& dir, const viewer_input& in);

/// What `write_comparison` shows.
struct comparison_input {
  btf_pointer reference, test;  ///< FMF or DFMF, any pair; the interactive viewer shows a DFMF as `to_tsvd` of it
  std::string reference_name, test_name;
  std::optional<btfx::image<float>> match_distance;                ///< per texel of the test, when known
  std::string match_note;                                          ///< why it is missing, for the page
  std::vector<std::pair<std::string, std::string>> extra_images;   ///< (file in the folder, caption), shown first
  std::vector<std::pair<std::string, std::string>> extra_numbers;  ///< (name, value) rows of the summary table
  unsigned threads = 0;
};

/// The numbers of a comparison.
struct comparison_summary {
  double relative_error_percent = 0;
  btfx::perceptual_result perceptual;
  double texel_error_median_percent = 0, texel_error_p99_percent = 0;
};

/// Writes into `dir`: view_<i>.png (reference | test under the standard conditions), sphere.png and cylinder.png
/// (reference | test under two lights), error_map.png, match_distance.png (when given), the viewer of both in
/// viewer/ (`write_viewer`) and index.html, which links it.
comparison_summary write_comparison(const std::string& dir, const comparison_input& in);

}  // namespace cli
