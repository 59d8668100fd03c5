#pragma once
/// \file
/// \brief Opt-in explicit instantiation of the pipeline's entry points, `prepare_scans` and
/// `extrapolate_to_file`: what a program that calls them from several translation units compiles once.
///
/// The entry points are templates (`template <class = void>`) so that the library stays header-only; each TU
/// that calls one instantiates the whole pipeline — every search policy, the extractors, the writers — which
/// is most of that TU's compile time (docs/performance.md#compile-time). To compile it once instead, define
/// `BTFX_EXTERN_PIPELINE` for every TU of the program (the headers then declare the instantiations
/// `extern`) and include this header in exactly one TU, compiled with the same flags as the others (notably
/// `-march`: the one instantiation serves them all). btfx's own CLI, btfx-mpi and the pipeline example share
/// one such TU (examples/pipeline_instances.cpp, target btfx_pipeline_instances).

#include <btfx/pipeline/extrapolate_to_file.hpp>
#include <btfx/pipeline/scan_preparation.hpp>

BTFX_BEGIN_NAMESPACE
template extrapolation_report extrapolate_to_file<>(const btf_file&, prepared_scans, const pipeline_params&,
                                                    const extrapolation_output&);
template prepared_scans prepare_scans<>(raw_scans, const btf_file&, const pipeline_params&);
BTFX_END_NAMESPACE
