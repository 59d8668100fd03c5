#pragma once
/// \file
/// \brief Module header `btfx/extrap`: search policies and extrapolators.
#include <btfx/extrap/brute_force_search.hpp>
#include <btfx/extrap/copy_oracle.hpp>
#include <btfx/extrap/default_search.hpp>
#include <btfx/extrap/defocus_repair.hpp>
#include <btfx/extrap/global_statistics.hpp>
#include <btfx/extrap/kd_search.hpp>
#include <btfx/extrap/knn_regression.hpp>
#include <btfx/extrap/naive_search.hpp>
#include <btfx/extrap/pca_reduced.hpp>
#include <btfx/extrap/pca_search.hpp>
#include <btfx/extrap/pixel_extrapolator.hpp>
#include <btfx/extrap/random_search.hpp>
#include <btfx/extrap/search.hpp>
#include <btfx/extrap/texture_optimisation.hpp>
#include <btfx/extrap/tile.hpp>
