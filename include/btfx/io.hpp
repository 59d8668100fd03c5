#pragma once
/// \file
/// \brief Module header `btfx/io` (core part): Bonn FMF files and JSON reports.
///
/// Image files (PNG, PNM, PFM) need the `btfx::image_io` target and `btfx/io/image_io.hpp`.
#include <btfx/io/fmf.hpp>
#include <btfx/io/report.hpp>
