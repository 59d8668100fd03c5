// Pictures shared by btfx render, compare, error, extrapolate --debug-dir and demo.
#include "pictures.hpp"

#include <btfx/core/plot.hpp>
#include <btfx/features/feature_figures.hpp>
#include <btfx/features/histogram_alignment.hpp>
#include <btfx/render/tone_mapping.hpp>

#include <algorithm>

namespace cli {

void write_rendering(const btfx::image<float>& linear, const std::string& path, const btfx::tone_mapping_params& tone) {
  btfx::write_png_srgb8(btfx::tone_map(linear, tone), path);
}

std::vector<std::pair<std::string, std::string>> write_feature_figures(const std::string& dir,
                                                                       const btfx::image_set& topviews,
                                                                       const btfx::image_set& scans) {
  std::vector<std::pair<std::string, std::string>> written;
  btfx::image_set aligned = scans;
  btfx::apply_histogram_alignment(aligned, btfx::histogram_alignment_factors(topviews, scans));
  for (index_t c = 0; c < std::min<index_t>(3, scans[0].channels()); ++c) {
    btfx::histogram_figure_params hp;
    hp.channel = c;
    const std::string stem = "histograms_" + std::string(1, "rgb"[c]);
    const btfx::plot fig = btfx::histogram_plot(topviews, scans, aligned, hp);
    btfx::write_png_srgb8(btfx::plot_image(fig), dir + "/" + stem + ".png");
    write_text(dir + "/" + stem + ".svg", btfx::plot_svg(fig));
    written.emplace_back(
        stem + ".svg", std::string("Fig. 2, channel ") + "RGB"[c] +
                           ": histograms of the BTF's topview images, the scans before and after alignment (Eq. 1–2)");
  }
  btfx::write_png_srgb8(btfx::descriptor_figure(aligned), dir + "/descriptors_scans.png");
  written.emplace_back("descriptors_scans.png", "Fig. 3, scans: I₀ | n₁ | n₂ (Eq. 3–4)");
  btfx::write_png_srgb8(btfx::descriptor_figure(topviews), dir + "/descriptors_sample.png");
  written.emplace_back("descriptors_sample.png", "Fig. 3, sample topview images: I₀ | n₁ | n₂ (Eq. 3–4)");
  return written;
}

}  // namespace cli
