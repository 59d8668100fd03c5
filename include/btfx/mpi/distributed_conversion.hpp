#pragma once
/// \file
/// \brief `mpi::convert_btf_file`: a Bonn file converted (layout, colour model, components) on the ranks of an MPI
/// job, an FMF or DFMF as the distributed compression's source. Each rank reads only its share of the input's
/// eigen-texture rows, converts it (`btf_file::converted` with `mpi::column_split`) and writes its rows of the one
/// output file (docs/scale-out.md).

#include <btfx/core/atomic_file.hpp>
#include <btfx/core/mapped_file.hpp>
#include <btfx/io/btf_file.hpp>
#include <btfx/mpi/collective_btf_writer.hpp>
#include <btfx/mpi/communicator.hpp>
#include <btfx/mpi/distributed_svd.hpp>

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <optional>
#include <string>
#include <vector>

BTFX_BEGIN_NAMESPACE
namespace mpi {

/// The whole input of a distributed conversion as its header states it.
struct btf_file_extent {
  btf_kind kind = btf_kind::fmf;
  colour_model colour = colour_model::rgb;
  index_t width = 0, height = 0;
  std::vector<bool> sigma_stored;  ///< per block: S is usable (else Σ comes from the SxV column norms)
};

namespace detail {

/// Width, height and, per block, whether the stored S is usable: from the header and S alone.
template <class = void>
btf_file_extent read_extent(const std::string& path) {
  const mapped_file file(path);
  btf_file_extent e;
  if (btf_file::kind_of(path) == btf_kind::dfmf) {
    const dfmf_info h = decode_dfmf_info(file.data(), file.size(), path);
    e.kind = btf_kind::dfmf, e.colour = h.colour.model;
    e.width = h.width, e.height = h.height;
    for (const dfmf_channel_info& ch : h.channel_blocks)
      e.sigma_stored.push_back(
          btfx::detail::sigma_block_usable<float>(file.data(), ch.data_offset, ch.components, ch.scalar_size));
    return e;
  }
  const fmf_info h = decode_fmf_info(file.data(), file.size(), path);
  e.width = h.width, e.height = h.height;
  e.sigma_stored.push_back(
      btfx::detail::sigma_block_usable<float>(file.data(), h.data_offset, h.components, h.scalar_size));
  return e;
}

/// `plane` with Σ = the norms of the whole SxV's columns, summed over the ranks' shares (collective): what one
/// process's reader takes when the file's S is not usable (btflib writes f16 overflow as inf).
template <class = void>
tsvd_btf<float> with_summed_sigma(const communicator& comm, const tsvd_btf<float>& plane) {
  Eigen::VectorXd sq = plane.eigen_textures().cast<double>().colwise().squaredNorm().transpose();
  comm.sum(sq);
  tsvd_btf<float>::vector sigma(sq.size());
  for (index_t i = 0; i < sq.size(); ++i)
    sigma(i) = float(std::min(std::sqrt(sq(i)), double(std::numeric_limits<float>::max())));
  return tsvd_btf<float>(plane.eigen_abrdfs(), std::move(sigma), plane.eigen_textures(), plane.sampling(),
                         plane.width(), plane.height(), plane.channels(), plane.metadata());
}

}  // namespace detail

/// \brief `btf_file::read(in).write(out, o)` on the ranks of `comm`. Rank r reads the eigen-texture rows of
/// `texel_share{r, N}` only (plus U and Σ); the re-compressions (`randomized_svd` over those columns) and the
/// exact FMF → DFMF (a TSQR of VΣ) run across the ranks; each rank writes its texels' rows, rank 0 the frame.
///
/// Truncations and the exact DFMF → FMF are row-local and write the bytes of the one-process `write`; the
/// re-compressions and FMF → DFMF equal it to rounding, for any number of ranks. `out` appears only when every
/// rank has written its share (`collective_btf_writer`). Collective.
/// Returns what the input's header says.
/// \throws mpi::agreed_error (on every rank) when a rank cannot read its share or write its rows, or `out` is `in`.
template <class = void>
btf_file_extent convert_btf_file(const communicator& comm, const std::string& in, const std::string& out,
                                 const btf_write_options& o) {
  const texel_share mine{comm.rank(), comm.size()};
  btf_file_extent whole;
  std::optional<btf_file> share;
  comm.step("convert: reading " + in, [&] {
    require_not_an_input(out, {in});
    whole = detail::read_extent(in);
    share.emplace(btf_file::read(in, 0, mine));
  });
  const index_t texels = whole.width * whole.height;
  const column_split split(comm, {mine.first(texels), mine.count(texels)}, texels);
  if (std::find(whole.sigma_stored.begin(), whole.sigma_stored.end(), false) != whole.sigma_stored.end()) {
    if (share->kind() == btf_kind::fmf) {
      share.emplace(detail::with_summed_sigma(comm, share->fmf()));
    } else {
      const dfmf_btf<float>& d = share->dfmf();
      std::vector<tsvd_btf<float>> planes;
      for (index_t c = 0; c < d.channels(); ++c)
        planes.push_back(whole.sigma_stored[size_t(c)] ? d.channel(c) : detail::with_summed_sigma(comm, d.channel(c)));
      share.emplace(dfmf_btf<float>(std::move(planes), d.colour(), d.metadata()));
    }
  }
  // Collective inside (the sums and TSQRs of a re-compression): a rank failing here ends the job through its
  // program (btfx-mpi calls MPI_Abort), as in distributed compression.
  const btf_file result = share->written_as_is(o) ? std::move(*share) : share->converted(o, split);
  share.reset();
  collective_btf_writer file(comm, result.layout(whole.width, whole.height, o.scalar_size, out), out);
  std::exception_ptr failure;
  try {
    for (index_t b = 0; b < result.blocks(); ++b) file.write_rows(b, mine.first(texels), result.eigen_textures(b));
  } catch (...) {
    failure = std::current_exception();
  }
  file.commit(failure);
  return whole;
}

}  // namespace mpi
BTFX_END_NAMESPACE
