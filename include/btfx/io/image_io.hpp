#pragma once
/// \file
/// \brief Module header `btfx/io/image_io` (CMake target btfx::image_io): PNG, JPEG (read), binary PGM/PPM, PFM,
/// image folders and images binned as they are read (`read_binned_image`).
///
/// Images in memory hold linear values; integer files map v ↔ v / maxval, and `write_png_srgb8` is the one
/// display-encoded writer (for renderings). Every writer is atomic (`btfx::atomic_file`).
#include <btfx/io/binned_image.hpp>
#include <btfx/io/image_file.hpp>
#include <btfx/io/image_folder.hpp>
#include <btfx/io/jpeg.hpp>
#include <btfx/io/pfm.hpp>
#include <btfx/io/png.hpp>
#include <btfx/io/pnm.hpp>
