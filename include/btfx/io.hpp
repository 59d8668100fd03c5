#pragma once
/// \file
/// \brief Module header `btfx/io` (core part): Bonn FMF and DFMF files, the tile-by-tile writer and the JSON reader.
///
/// Image files (PNG, JPEG, PNM, PFM) and image folders (`btfx/io/image_folder.hpp`) need the `btfx::image_io` target
/// and `btfx/io/image_io.hpp`.
#include <btfx/io/btf_file.hpp>
#include <btfx/io/dfmf.hpp>
#include <btfx/io/fmf.hpp>
#include <btfx/io/gimp_pattern.hpp>
#include <btfx/io/json_reader.hpp>
#include <btfx/io/progressive_btf.hpp>
