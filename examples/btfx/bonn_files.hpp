// Options of the btfx commands that read or write .btf files (convert, extrapolate, import-images, …):
// the files themselves are btfx::btf_file.
#pragma once

#include "cli.hpp"

#include <btfx/io/btf_file.hpp>

#include <string>
#include <variant>

namespace cli {

/// 2, 4 or 8 from "f16", "f32", "f64".
inline int parse_precision(const std::string& s) {
  if (s == "f16") return 2;
  if (s == "f32") return 4;
  if (s == "f64") return 8;
  btfx::fail(btfx::errc::invalid_argument, "--precision must be f16, f32 or f64, got '", s, "'");
}

inline btfx::colour_model parse_colour_model(const std::string& s) {
  if (s == "rgb" || s == "0") return btfx::colour_model::rgb;
  if (s == "ylog_u_over_y" || s == "11") return btfx::colour_model::ylog_u_over_y;
  btfx::fail(btfx::errc::invalid_argument, "--colour must be rgb (0) or ylog_u_over_y (11), got '", s, "'");
}

/// A TSVD or a DFMF BTF, not owned: what a command compares or shows, used through std::visit as the kind it
/// is (no conversion).
using btf_pointer = std::variant<const btfx::tsvd_btf<float>*, const btfx::dfmf_btf<float>*>;
inline btf_pointer pointer_to(const btfx::btf_file& f) {
  if (f.kind() == btfx::btf_kind::dfmf) return &f.dfmf();
  return &f.fmf();
}

/// `--format fmf|dfmf` when given.
inline std::optional<btfx::btf_kind> parse_format(const args& a) {
  if (!a.has("format")) return std::nullopt;
  return btfx::parse_btf_kind(a.get("format", ""), "--format");
}

}  // namespace cli
