#pragma once
/// \file
/// \brief Module header `btfx/sim`: procedural material scenes, shading effects and the dome simulator.
#include <btfx/sim/catalogue.hpp>
#include <btfx/sim/dome_simulator.hpp>
#include <btfx/sim/ground_truth.hpp>
#include <btfx/sim/leather.hpp>
#include <btfx/sim/noise.hpp>
#include <btfx/sim/shading.hpp>
#include <btfx/sim/surface_map.hpp>
#include <btfx/sim/surface_point.hpp>
