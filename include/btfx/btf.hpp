#pragma once
/// \file
/// \brief Module header `btfx/btf`: the TSVD container, compression policies, topview extraction, error metrics.
#include <btfx/btf/colour_model.hpp>
#include <btfx/btf/column_source.hpp>
#include <btfx/btf/decoded_error.hpp>
#include <btfx/btf/dfmf_btf.hpp>
#include <btfx/btf/dfmf_evaluator.hpp>
#include <btfx/btf/evaluator.hpp>
#include <btfx/btf/exact_svd.hpp>
#include <btfx/btf/metadata.hpp>
#include <btfx/btf/mip_pyramid.hpp>
#include <btfx/btf/randomized_svd.hpp>
#include <btfx/btf/relative_error.hpp>
#include <btfx/btf/sampling.hpp>
#include <btfx/btf/svd_factors.hpp>
#include <btfx/btf/topview.hpp>
#include <btfx/btf/tsvd_btf.hpp>
