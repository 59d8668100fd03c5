#pragma once
/// \file
/// \brief Module header `btfx/core`: images and image sets (the four scans, their frame, resampling, montage),
/// directions, angular samplings, colour, errors, threads, files and JSON writing.
#include <btfx/core/angular_sampling.hpp>
#include <btfx/core/atomic_file.hpp>
#include <btfx/core/colour.hpp>
#include <btfx/core/config.hpp>
#include <btfx/core/direction.hpp>
#include <btfx/core/error.hpp>
#include <btfx/core/half.hpp>
#include <btfx/core/image.hpp>
#include <btfx/core/image_montage.hpp>
#include <btfx/core/image_set.hpp>
#include <btfx/core/json_writer.hpp>
#include <btfx/core/parallel.hpp>
#include <btfx/core/plot.hpp>
#include <btfx/core/random.hpp>
#include <btfx/core/resample.hpp>
#include <btfx/core/scan_frame.hpp>
