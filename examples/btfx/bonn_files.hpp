// Reading and writing either Bonn layout (FMF or DFMF) for the btfx commands (convert, extrapolate, error, info).
#pragma once

#include "cli.hpp"

#include <btfx/btf/decoded_error.hpp>
#include <btfx/btf/dfmf_btf.hpp>
#include <btfx/io/dfmf.hpp>

#include <string>

namespace cli {

/// A .btf file as read: `kind` says which member holds it.
struct any_btf {
  std::string kind;  ///< "fmf" or "dfmf"
  btfx::tsvd_btf<float> tsvd;
  btfx::dfmf_btf<float> dfmf;
};

/// Reads FMF or DFMF by the file's signature (at most k components per channel; 0 = all).
inline any_btf read_any_btf(const std::string& path, index_t k = 0) {
  any_btf b;
  b.kind = btfx::bonn_file_kind(path);
  if (b.kind == "dfmf") {
    btfx::dfmf_read_options o;
    o.max_components = k;
    b.dfmf = btfx::read_dfmf<float>(path, o);
  } else {  // the FMF reader names what it found in anything else
    btfx::fmf_read_options o;
    o.max_components = k;
    b.tsvd = btfx::read_fmf<float>(path, o);
    b.kind = "fmf";
  }
  return b;
}

/// 2, 4 or 8 from "f16", "f32", "f64".
inline int parse_precision(const std::string& s) {
  if (s == "f16") return 2;
  if (s == "f32") return 4;
  if (s == "f64") return 8;
  btfx::detail::fail(btfx::errc::invalid_argument, "--precision must be f16, f32 or f64, got '", s, "'");
}

inline btfx::colour_model parse_colour_model(const std::string& s) {
  if (s == "rgb" || s == "0") return btfx::colour_model::rgb;
  if (s == "ylog_u_over_y" || s == "11") return btfx::colour_model::ylog_u_over_y;
  btfx::detail::fail(btfx::errc::invalid_argument, "--colour must be rgb (0) or ylog_u_over_y (11), got '", s, "'");
}

/// Writes `b` as `format` ("fmf" or "dfmf"), converting when it is held in the other layout
/// (`to_dfmf` / `to_tsvd`: exact for RGB, a re-compression otherwise; see docs/formats.md).
inline void write_any_btf(const any_btf& b, const std::string& path, const std::string& format, int scalar_size,
                          btfx::colour_model colour = btfx::colour_model::rgb, index_t k = 0) {
  if (format == "fmf") {
    btfx::fmf_write_options o;
    o.scalar_size = scalar_size;
    if (b.kind == "fmf") {
      btfx::tsvd_btf<float> t = b.tsvd;
      if (k > 0) t.truncate(k);
      return btfx::write_fmf(t, path, o);
    }
    btfx::dfmf_conversion_params p;
    p.components = k;
    return btfx::write_fmf(btfx::to_tsvd(b.dfmf, p), path, o);
  }
  if (format == "dfmf") {
    btfx::dfmf_write_options o;
    o.scalar_size = scalar_size;
    if (b.kind == "dfmf" && colour == b.dfmf.colour().model) {
      btfx::dfmf_btf<float> d = b.dfmf;
      if (k > 0) d.truncate(k);
      return btfx::write_dfmf(d, path, o);
    }
    btfx::dfmf_conversion_params p;
    p.colour.model = colour;
    p.components = k;
    const btfx::tsvd_btf<float> t = b.kind == "dfmf" ? btfx::to_tsvd(b.dfmf) : b.tsvd;
    return btfx::write_dfmf(btfx::to_dfmf(t, p), path, o);
  }
  btfx::detail::fail(btfx::errc::invalid_argument, "--format must be fmf or dfmf, got '", format, "'");
}

}  // namespace cli
