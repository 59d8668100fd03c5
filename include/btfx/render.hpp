#pragma once
/// \file
/// \brief Module header `btfx/render`: pictures of a BTF — texture views, a small ray-casting renderer (cameras,
/// shapes, lights, tone mapping), Monte Carlo environment lighting (BTF sampling, light sampling, MIS), per-texel error
/// and heat maps, SSIM of renderings, charts (plot) and the textures of the WebGL viewer (viewer_data).
#include <btfx/render/camera.hpp>
#include <btfx/render/environment_lighting.hpp>
#include <btfx/render/heat_map.hpp>
#include <btfx/render/light.hpp>
#include <btfx/render/perceptual_error.hpp>
#include <btfx/render/renderer.hpp>
#include <btfx/render/shape.hpp>
#include <btfx/render/ssim.hpp>
#include <btfx/render/texel_error.hpp>
#include <btfx/render/texture_view.hpp>
#include <btfx/render/tone_mapping.hpp>
#include <btfx/render/viewer_data.hpp>
