#pragma once
/// \file
/// \brief Module header `btfx/render`: pictures of a BTF.
#include <btfx/render/texture_view.hpp>
