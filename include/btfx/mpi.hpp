#pragma once
/// \file
/// \brief Module header `btfx/mpi` (target `btfx::mpi`, not in the umbrella `btfx/btfx.hpp`): distributed
/// compression, conversion and extrapolation over MPI, one output file written by every rank (docs/scale-out.md).
#include <btfx/mpi/collective_btf_writer.hpp>
#include <btfx/mpi/communicator.hpp>
#include <btfx/mpi/distributed_conversion.hpp>
#include <btfx/mpi/distributed_extrapolation.hpp>
#include <btfx/mpi/distributed_svd.hpp>
#include <btfx/mpi/row_share.hpp>
