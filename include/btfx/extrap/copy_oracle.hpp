#pragma once
/// \file
/// \brief The copy oracle: the best any texel-copying extrapolation (Eq. 6 and every mode beyond it) can do,
/// and the random copy it must beat, both as the relative error e of Sec. 4.1 (docs/fidelity.md).

#include <btfx/btf/relative_error.hpp>
#include <btfx/btf/tsvd_btf.hpp>
#include <btfx/extrap/default_search.hpp>
#include <btfx/extrap/pixel_extrapolator.hpp>
#include <btfx/extrap/random_search.hpp>

#include <Eigen/QR>

#include <cstdint>

BTFX_BEGIN_NAMESPACE

/// What the two bounds of a texel copy measure against a reference.
struct copy_bounds_result {
  double oracle_percent = 0;  ///< e of the copy oracle: each texel gets the sample texel of nearest ABRDF
  double random_percent = 0;  ///< e of copying a uniformly random sample texel per output texel
  match_result oracle;        ///< i(j) of the oracle; its distance is ‖ABRDF_ref(j) − ABRDF_sample(i)‖ minus
                              ///< the part of ABRDF_ref(j) outside the sample's span (the same for every i)
};

namespace detail {
/// The sample texels' VΣ rows and the reference texels' VΣ rows mapped into one space where Euclidean distance
/// is the ABRDF distance up to a per-reference constant: with [U_s U_r] = Q R, ‖U_s b − U_r a‖² =
/// ‖R_ss b − R_sr a‖² + ‖R_rr a‖², R_ss (k_s × k_s) and R_sr the top k_s rows. QR rather than normal equations:
/// nothing is inverted, so a rank-deficient or badly scaled U stays exact.
struct oracle_space {
  constraint_matrix sample, reference;
};
template <class Real>
oracle_space map_to_oracle_space(const tsvd_btf<Real>& reference, const tsvd_btf<Real>& sample) {
  if (reference.rows() != sample.rows())
    fail(errc::invalid_argument, "copy oracle: the reference has ", reference.rows(),
         " (channel, light, view) rows, the sample ", sample.rows(),
         "; both must be measured with the same directions and channels");
  if (!all_finite(reference.eigen_abrdfs()) || !all_finite(reference.eigen_textures()) ||
      !all_finite(sample.eigen_abrdfs()) || !all_finite(sample.eigen_textures()))
    fail(errc::invalid_input, "copy oracle: a BTF factor has non-finite values");
  const index_t ks = sample.components(), kr = reference.components();
  Eigen::MatrixXd uu(sample.rows(), ks + kr);
  uu << sample.eigen_abrdfs().template cast<double>(), reference.eigen_abrdfs().template cast<double>();
  Eigen::HouseholderQR<Eigen::MatrixXd> qr(uu);
  const index_t m = std::min(ks, sample.rows());
  const Eigen::MatrixXd rr = qr.matrixQR().topRows(m).template triangularView<Eigen::Upper>();
  oracle_space s;
  s.sample = (sample.eigen_textures().template cast<double>() * rr.leftCols(ks).transpose()).template cast<float>();
  s.reference = constraint_matrix(reference.texels(), m);
  constexpr index_t block = 4096;  // the reference may be large: map it a block at a time
  for (index_t t = 0; t < reference.texels(); t += block) {
    const index_t n = std::min(block, reference.texels() - t);
    s.reference.middleRows(t, n) =
        (reference.eigen_textures().middleRows(t, n).template cast<double>() * rr.rightCols(kr).transpose())
            .template cast<float>();
  }
  return s;
}

/// The best match `Search` finds for every reference texel among the sample's, in the oracle space.
template <class Search>
match_result nearest_in_oracle_space(const oracle_space& s, const search_params& p, Search search) {
  search.build(s.sample);
  match_result m;
  search.query(s.reference, p, m);
  return m;
}
}  // namespace detail

/// \brief i(j) of the copy oracle: for every texel j of `reference`, the texel of `sample` (same angular
/// sampling and channels) of nearest ABRDF, found exactly (`Search`, exact by default) in the sample's
/// eigen-texture space, never decompressing either BTF. `texel_copy(sample, m, …)` makes the copy.
/// \throws btfx::error `errc::invalid_argument` for different layouts, `errc::invalid_input` for non-finite factors.
template <class Search = default_search, class Real>
match_result copy_oracle_match(const tsvd_btf<Real>& reference, const tsvd_btf<Real>& sample,
                               const search_params& p = {}) {
  return detail::nearest_in_oracle_space(detail::map_to_oracle_space(reference, sample), p, Search{});
}

/// \brief i(j) of the random copy: a uniformly random texel of `sample` per texel of `reference` (`random_search`
/// with `random_seed`), its distances in the oracle's space. Throws as `copy_oracle_match`.
template <class Real>
match_result random_copy_match(const tsvd_btf<Real>& reference, const tsvd_btf<Real>& sample,
                               const search_params& p = {}, std::uint64_t random_seed = 1) {
  return detail::nearest_in_oracle_space(detail::map_to_oracle_space(reference, sample), p, random_search(random_seed));
}

/// The texel copy `m` describes: a `width` × `height` BTF with `sample`'s U and, at texel j, `sample`'s
/// eigen-texture row m.index[j].
template <class Real>
tsvd_btf<Real> texel_copy(const tsvd_btf<Real>& sample, const match_result& m, index_t width, index_t height) {
  return sample.with_eigen_textures(copy_eigen_texture_rows<Real>(sample.eigen_textures(), m), width, height);
}

/// \brief The copy oracle and the random copy of `sample`'s texels for every texel of `reference` (as
/// `copy_oracle_match` and `random_copy_match`, the oracle space mapped once), each with its e against
/// `reference`.
/// \throws btfx::error `errc::invalid_argument` for different layouts, `errc::invalid_input` for non-finite factors.
template <class Search = default_search, class Real>
copy_bounds_result copy_bounds(const tsvd_btf<Real>& reference, const tsvd_btf<Real>& sample,
                               const search_params& p = {}, std::uint64_t random_seed = 1) {
  const detail::oracle_space s = detail::map_to_oracle_space(reference, sample);
  copy_bounds_result r;
  r.oracle = detail::nearest_in_oracle_space(s, p, Search{});
  auto error_of = [&](const match_result& m) {
    return relative_error(reference, texel_copy(sample, m, reference.width(), reference.height())).percent;
  };
  r.oracle_percent = error_of(r.oracle);
  r.random_percent = error_of(detail::nearest_in_oracle_space(s, p, random_search(random_seed)));
  return r;
}

BTFX_END_NAMESPACE
