#pragma once
/// \file
/// \brief Module header `btfx/core`: images, directions, angular samplings, colour, errors, threads.
#include <btfx/core/angular_sampling.hpp>
#include <btfx/core/atomic_file.hpp>
#include <btfx/core/colour.hpp>
#include <btfx/core/config.hpp>
#include <btfx/core/direction.hpp>
#include <btfx/core/error.hpp>
#include <btfx/core/half.hpp>
#include <btfx/core/image.hpp>
#include <btfx/core/parallel.hpp>
#include <btfx/core/random.hpp>
