#pragma once
/// \file
/// \brief Umbrella header: every btfx module that needs only Eigen and nanoflann.
///
/// Optional parts have their own headers and CMake targets: `btfx/io/image_io.hpp` (btfx::image_io).
#include <btfx/btf.hpp>
#include <btfx/core.hpp>
#include <btfx/device.hpp>
#include <btfx/extrap.hpp>
#include <btfx/features.hpp>
#include <btfx/io.hpp>
#include <btfx/pipeline.hpp>
#include <btfx/render.hpp>
#include <btfx/sim.hpp>
