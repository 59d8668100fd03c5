#pragma once
/// \file
/// \brief `mpi::collective_btf_writer`: one FMF or DFMF file written by every rank of a job through MPI-IO, each
/// rank its own tiles (or texel rows) at their offsets in the layout (io/progressive_btf.hpp), under a temporary
/// name that becomes the file's only when every rank has written its share (`commit`).

#include <btfx/io/progressive_btf.hpp>
#include <btfx/mpi/communicator.hpp>

#include <cstdio>
#include <cstring>
#include <exception>
#include <string>
#include <utility>
#include <vector>

#include <unistd.h>

BTFX_BEGIN_NAMESPACE
namespace mpi {

/// \brief The ranks of `comm` write one Bonn file of `layout` together. Constructing it and `commit` are
/// collective; the writes are independent (any rank, any order, each texel once). Rank 0 writes the frame.
/// Bytes: those `progressive_btf_writer` writes for the same rows.
class collective_btf_writer {
 public:
  /// Opens `path` + ".tmp-mpi-<pid of rank 0>" on every rank. \throws btfx::error (on every rank) when it cannot.
  collective_btf_writer(communicator comm, btf_file_layout layout, std::string path)
      : comm_(comm), layout_(std::move(layout)), path_(std::move(path)) {
    const std::string mine = path_ + ".tmp-mpi-" + std::to_string(::getpid());
    if (comm_.rank() == 0) std::remove(mine.c_str());  // a stale one
    temp_ = comm_.broadcast(mine, 0);                  // rank 0's name, after the removal
    const int rc = MPI_File_open(comm_.get(), temp_.c_str(), MPI_MODE_CREATE | MPI_MODE_WRONLY, MPI_INFO_NULL, &file_);
    std::exception_ptr failure;
    try {
      if (rc != MPI_SUCCESS)
        btfx::fail(errc::io, "cannot create '", temp_, "' (for '", path_, "'): ", detail::error_string(rc),
                   "; check the folder exists and is writable on every node");
      open_ = true;
      if (comm_.rank() == 0)
        for (const auto& s : layout_.frame) put(s.offset, s.bytes.data(), s.bytes.size());
    } catch (...) {
      failure = std::current_exception();
    }
    comm_.agree(failure, "open " + path_);
  }
  collective_btf_writer(const collective_btf_writer&) = delete;
  collective_btf_writer& operator=(const collective_btf_writer&) = delete;
  /// Not collective: a writer never committed (its job is going down) leaves only its temporary.
  ~collective_btf_writer() = default;

  const btf_file_layout& layout() const noexcept { return layout_; }
  const std::string& path() const noexcept { return path_; }
  const std::string& temp_path() const noexcept { return temp_; }

  /// Tile (x, y, w, h) of block `block` whose texel j is row `index[j]` of `source` (as
  /// `progressive_btf_writer::write_tile_rows`), one write per image row of the tile.
  template <class Derived>
  void write_tile_rows(index_t block, index_t x, index_t y, index_t w, index_t h,
                       const Eigen::MatrixBase<Derived>& source, const std::vector<index_t>& index) {
    const std::uint64_t row_bytes = btfx::detail::tile_row_bytes(layout_, block, x, y, w, h, path_);
    btfx::detail::require_row_shape(layout_, row_bytes, w, h, index_t(index.size()), source.cols(), path_);
    for (index_t j : index)
      if (j < 0 || j >= source.rows())
        btfx::fail(errc::invalid_argument, path_, ": source row ", j, " of ", source.rows());
    if constexpr (bool(Derived::Flags & Eigen::DirectAccessBit)) {  // each source row encoded once
      const std::uint8_t* base = rows_.rows(block, source, index, layout_.scalar_size, row_bytes, path_);
      bytes_.resize(index.size() * std::size_t(row_bytes));
      for (std::size_t t = 0; t < index.size(); ++t)
        std::memcpy(bytes_.data() + t * std::size_t(row_bytes), base + std::size_t(index[t]) * std::size_t(row_bytes),
                    std::size_t(row_bytes));
    } else {
      btfx::detail::encode_gathered_rows(source, index, layout_.scalar_size, row_bytes, path_, bytes_);
    }
    const auto& b = layout_.blocks[size_t(block)];
    const std::size_t line = std::size_t(w) * std::size_t(row_bytes);
    for (index_t r = 0; r < h; ++r)
      put(b.offset + (std::uint64_t(x) + std::uint64_t(layout_.width) * std::uint64_t(y + r)) * row_bytes,
          bytes_.data() + std::size_t(r) * line, line);
    written_ += std::uint64_t(w) * std::uint64_t(h);
  }
  /// Texels [first, first + rows.rows()) (raster order) of block `block`: `rows` one per texel (compression).
  template <class Derived>
  void write_rows(index_t block, index_t first, const Eigen::MatrixBase<Derived>& rows) {
    const index_t n = rows.rows();
    if (n == 0) return;
    const index_t texels = layout_.width * layout_.height;
    if (block < 0 || block >= index_t(layout_.blocks.size()) || first < 0 || first > texels - n)
      btfx::fail(errc::invalid_argument, path_, ": texels [", first, ", ", first + n, ") of block ", block,
                 " are not a part of the ", layout_.width, "x", layout_.height, " output");
    const auto& b = layout_.blocks[size_t(block)];
    btfx::detail::require_row_shape(layout_, b.row_bytes, n, 1, n, rows.cols(), path_);
    bytes_.resize(std::size_t(n) * std::size_t(b.row_bytes));
    btfx::detail::byte_cursor cursor{bytes_.data()};
    btfx::detail::encode_rows(cursor, rows.derived(), layout_.scalar_size, "SxV", path_);
    put(b.offset + std::uint64_t(first) * b.row_bytes, bytes_.data(), bytes_.size());
    written_ += std::uint64_t(n);
  }

  /// \brief Collective end of the job: `failure` is this rank's exception (null when its share is written).
  /// When every rank succeeded and every texel of every block was written, rank 0 renames the file onto its
  /// name; otherwise the temporary is deleted and every rank throws the same error, naming the failed rank.
  void commit(std::exception_ptr failure = nullptr) {
    if (open_) {
      const int rc = MPI_File_close(&file_);
      open_ = false;
      if (rc != MPI_SUCCESS && !failure)
        failure = error_of("closing '" + temp_ + "' failed: " + detail::error_string(rc));
    }
    std::exception_ptr last;
    try {
      comm_.agree(failure, "write " + path_);
      const double all = comm_.sum(double(written_));
      const double need = double(layout_.width) * double(layout_.height) * double(layout_.blocks.size());
      if (all != need)
        btfx::fail(errc::invalid_input, path_, ": the ranks wrote ", all, " texel rows of ", need,
                   "; nothing was written under that name");
      std::exception_ptr renamed;
      if (comm_.rank() == 0 && std::rename(temp_.c_str(), path_.c_str()) != 0)
        renamed = error_of("cannot rename '" + temp_ + "' to '" + path_ + "'");
      comm_.agree(renamed, "commit " + path_);
      return;
    } catch (...) {
      last = std::current_exception();
    }
    if (comm_.rank() == 0) std::remove(temp_.c_str());
    std::rethrow_exception(last);
  }

 private:
  static std::exception_ptr error_of(const std::string& what) {
    return std::make_exception_ptr(btfx::error(errc::io, what));
  }
  void put(std::uint64_t at, const std::uint8_t* p, std::size_t n) {
    while (n > 0) {
      const int chunk = int(std::min<std::size_t>(n, std::size_t(1) << 30));
      MPI_Status st;
      const int rc = MPI_File_write_at(file_, MPI_Offset(at), p, chunk, MPI_BYTE, &st);
      if (rc != MPI_SUCCESS)
        btfx::fail(errc::io, "writing '", temp_, "' failed: ", detail::error_string(rc), " (disk full?)");
      p += chunk, n -= std::size_t(chunk), at += std::uint64_t(chunk);
    }
  }

  communicator comm_;
  btf_file_layout layout_;
  std::string path_, temp_;
  MPI_File file_ = MPI_FILE_NULL;
  bool open_ = false;
  std::uint64_t written_ = 0;  ///< texel rows written by this rank, all blocks
  std::vector<std::uint8_t> bytes_;
  btfx::detail::source_row_bytes rows_{layout_.blocks.size()};
};

}  // namespace mpi
BTFX_END_NAMESPACE
