#pragma once
/// \file
/// \brief Module header `btfx/pipeline`: the whole extrapolation job as a library call (on top of every module).
/// `btfx/pipeline/read_scans.hpp` (reading the scan files, binning large ones) needs btfx::image_io and is not
/// included here.
#include <btfx/pipeline/extrapolate_to_file.hpp>
#include <btfx/pipeline/extrapolation_report.hpp>
#include <btfx/pipeline/pipeline_params.hpp>
#include <btfx/pipeline/scan_preparation.hpp>
#include <btfx/pipeline/search_choice.hpp>
