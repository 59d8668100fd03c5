// btfx-mpi: the jobs of btfx that outgrow one machine, on the ranks of an MPI job (`mpirun -np N btfx-mpi …`),
// with exactly the arguments of their btfx counterparts (docs/scale-out.md):
//   extrapolate    the tiles split by rank, one output file written by all (btfx::mpi::extrapolate_to_file)
//   import-images  the texel columns split by rank (btfx::mpi::randomized_svd), one FMF written by all
//   convert        the texel rows of the input split by rank (btfx::mpi::convert_btf_file), one file written by all
// A failure is one line on rank 0's stderr naming the failed rank; nothing appears under the output's name.
#include "../btfx/convert_job.hpp"
#include "../btfx/extrapolate_job.hpp"
#include "../btfx/import_job.hpp"

#include <btfx/io/image_file.hpp>
#include <btfx/mpi/collective_btf_writer.hpp>
#include <btfx/mpi/distributed_conversion.hpp>
#include <btfx/mpi/distributed_extrapolation.hpp>
#include <btfx/mpi/distributed_svd.hpp>
#include <btfx/mpi/row_share.hpp>

#include <algorithm>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <thread>
#include <vector>

#include <sched.h>

namespace {

using btfx::index_t;
using btfx::mpi::communicator;

/// BTFX_MPI_INJECT=RANK:throw|kill: that rank fails after its first tile (the test suite's fault injection).
void inject_failure(const communicator& comm) {
  const char* spec = std::getenv("BTFX_MPI_INJECT");
  if (!spec) return;
  const std::string s = spec;
  const auto colon = s.find(':');
  if (colon == std::string::npos || std::atoi(s.substr(0, colon).c_str()) != comm.rank()) return;
  if (s.substr(colon + 1) == "kill") std::raise(SIGKILL);
  btfx::fail(btfx::errc::io, "injected failure (BTFX_MPI_INJECT=", s, ")");
}

/// Worker threads per rank when --threads is not given: the node's cores shared by its ranks, and no more than
/// the cores this rank may run on (OpenMPI binds each rank to one core unless `--bind-to none`).
unsigned threads_per_rank(const communicator& comm) {
  MPI_Comm node;
  MPI_Comm_split_type(comm.get(), MPI_COMM_TYPE_SHARED, comm.rank(), MPI_INFO_NULL, &node);
  int here = 1;
  MPI_Comm_size(node, &here);
  MPI_Comm_free(&node);
  unsigned share = std::max(1u, std::thread::hardware_concurrency() / unsigned(here));
  cpu_set_t mine;
  if (sched_getaffinity(0, sizeof mine, &mine) == 0) share = std::min(share, unsigned(std::max(1, CPU_COUNT(&mine))));
  return share;
}

int extrapolate(const communicator& comm, const std::vector<std::string>& argv) {
  cli::extrapolate_job job;
  comm.step("extrapolate", [&] { job = cli::parse_extrapolate_job(argv); });
  if (!job.threads_given) job.p.extrapolation.search.threads = threads_per_rank(comm);
  auto progress = std::move(job.out.progress);
  job.out.progress = [&, progress](btfx::index_t done, btfx::index_t total) {
    if (done == 1) inject_failure(comm);
    if (progress && comm.rank() == 0) progress(done, total);  // rank 0's own tiles
  };
  // Row shares: when the preparation is row-local, each rank reads only its rows of the scans (PNG, PGM/PPM, PFM).
  const btfx::scan_preparation_params& s = job.p.preparation;
  if (!s.register_scans && !s.scan_dpi && !s.fine_descriptors && !s.repair_defocus) {
    comm.step("extrapolate: the scans' size", [&] {
      const btfx::image_shape shape = btfx::read_image_shape(job.raw.files[0]);
      const index_t halo = job.p.extrapolation.features.radius +
                           btfx::detail::tiled_features<btfx::detail::pipeline_features>::footprint;
      const auto share = btfx::mpi::plan_row_share(shape.width, shape.height, job.p.extrapolation.tile_width,
                                                   job.p.extrapolation.tile_height, halo, comm.rank(), comm.size());
      job.first_row = share.first_row, job.whole_rows = shape.height;
      job.read_scan = [share](const std::string& f) {
        return btfx::read_image_rows(f, share.first_row, share.first_row + share.rows);
      };
    });
  }
  std::optional<cli::prepared_job> in;
  comm.step("extrapolate: reading and preparing the inputs",
            [&] { in.emplace(cli::read_and_prepare(job, comm.rank() == 0)); });
  const btfx::extrapolation_report r =
      btfx::mpi::extrapolate_to_file(comm, in->sample, std::move(in->prepared), job.p, job.out);
  if (comm.rank() == 0) {
    cli::print_extrapolation_summary(job, r);
    std::printf("%lld tiles on %d ranks, %u threads each\n", (long long)r.tile_count, comm.size(),
                job.p.extrapolation.search.threads);
    if (job.whole_rows > 0)
      std::printf("row shares: rank 0 read scan rows %lld to %lld of %lld\n", (long long)job.first_row,
                  (long long)(job.first_row + in->prepared.images[0].height()), (long long)job.whole_rows);
  }
  return 0;
}

int import_images(const communicator& comm, const std::vector<std::string>& argv) {
  cli::import_job job;
  comm.step("import-images", [&] {
    job = cli::parse_import_job(argv);
    if (job.o.format != btfx::btf_kind::fmf)
      btfx::fail(btfx::errc::invalid_argument,
                 "--format: btfx-mpi import-images writes FMF; convert the file with btfx convert --format dfmf");
  });
  std::optional<btfx::image_folder_source> src;
  comm.step("import-images: decoding this rank's texels", [&] {
    src.emplace(job.folder, job.scratch, btfx::texel_share{comm.rank(), comm.size()});
  });
  // Collective inside (sums and TSQR after every pass): a rank failing here ends the job through MPI_Abort.
  const btfx::svd_factors f = btfx::randomized_svd::compress(
      *src, job.p, btfx::mpi::column_split(comm, {src->first_texel(), src->cols()}, src->texels()));
  // The frame (header, S, U) from U and Σ alone; each rank writes the VΣ rows of its texels.
  const btfx::svd_factors frame{f.u, f.sigma, Eigen::MatrixXd(0, f.sigma.size())};
  const auto head = btfx::make_tsvd_btf<float>(frame, job.folder.sampling, 0, 0, 3, btfx::imported_metadata(job.meta));
  btfx::fmf_write_options o;
  o.scalar_size = job.o.scalar_size;
  btfx::mpi::collective_btf_writer file(comm, btfx::fmf_layout(head, src->width(), src->height(), o, job.out), job.out);
  std::exception_ptr failure;
  try {
    const Eigen::MatrixXf vs = (f.v * f.sigma.asDiagonal()).cast<float>();
    file.write_rows(0, src->first_texel(), vs);
  } catch (...) {
    failure = std::current_exception();
  }
  file.commit(failure);
  if (comm.rank() == 0) {
    cli::print_import_summary(job, src->width(), src->height(), f.sigma.size());
    std::printf("%lld texel columns on %d ranks\n", (long long)src->texels(), comm.size());
  }
  return 0;
}

int convert(const communicator& comm, const std::vector<std::string>& argv) {
  cli::convert_job job;
  comm.step("convert", [&] { job = cli::parse_convert_job(argv); });
  const btfx::mpi::btf_file_extent in = btfx::mpi::convert_btf_file(comm, job.in, job.out, job.o);
  if (comm.rank() == 0) {
    cli::print_convert_summary(job, in.kind, in.colour);
    std::printf("%lld texels on %d ranks\n", (long long)(in.width * in.height), comm.size());
  }
  return 0;
}

int exit_code(const btfx::error& e) { return e.code() == btfx::errc::invalid_argument ? 2 : 1; }

}  // namespace

int main(int argc, char** argv) {
  btfx::mpi::environment env(argc, argv);
  const communicator comm;
  const std::string cmd = argc > 1 ? argv[1] : "";
  const std::vector<std::string> rest(argv + std::min(argc, 2), argv + argc);
  if (cmd != "extrapolate" && cmd != "import-images" && cmd != "convert") {
    if (comm.rank() == 0)
      std::fprintf(cmd == "help" || cmd == "--help" ? stdout : stderr,
                   "usage: mpirun -np N btfx-mpi COMMAND [options]   (docs/scale-out.md)\n"
                   "  extrapolate %s\n  import-images %s\n  convert %s\n",
                   cli::extrapolate_usage, cli::import_usage, cli::convert_usage);
    return cmd == "help" || cmd == "--help" ? 0 : 2;
  }
  try {
    if (cmd == "convert") return convert(comm, rest);
    return cmd == "extrapolate" ? extrapolate(comm, rest) : import_images(comm, rest);
  } catch (const btfx::mpi::agreed_error& e) {  // the same on every rank: said once
    if (comm.rank() == 0) std::fprintf(stderr, "btfx-mpi: error: %s\n", e.what());
    return exit_code(e);
  } catch (const btfx::error& e) {  // this rank alone, inside a collective phase: the others cannot go on
    std::fprintf(stderr, "btfx-mpi %s: error: rank %d of %d failed: %s\n", cmd.c_str(), comm.rank(), comm.size(),
                 e.what());
    std::fflush(stderr);
    MPI_Abort(comm.get(), exit_code(e));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "btfx-mpi %s: error: rank %d of %d failed: %s\n", cmd.c_str(), comm.rank(), comm.size(),
                 e.what());
    std::fflush(stderr);
    MPI_Abort(comm.get(), 1);
  }
  return 1;
}
