#pragma once
/// \file
/// \brief Module header `btfx/features`: histogram alignment and feature extractors composed into constraint vectors.
#include <btfx/features/colour.hpp>
#include <btfx/features/colour_calibration.hpp>
#include <btfx/features/colour_checker_chart.hpp>
#include <btfx/features/feature_figures.hpp>
#include <btfx/features/feature_params.hpp>
#include <btfx/features/features.hpp>
#include <btfx/features/fine_lightness.hpp>
#include <btfx/features/histogram_alignment.hpp>
#include <btfx/features/principal_components.hpp>
#include <btfx/features/registration.hpp>
#include <btfx/features/surface_descriptor.hpp>
