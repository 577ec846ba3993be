#pragma once
// Shadow-mask images through OpenImageIO: one PNG (8-bit, white = lit) and one EXR (float lit
// fraction) per panel, M pixels wide and N high, pixel (i, j) = cell (i, j), j = 0 the top row.

#include "umbra/model/error.hpp"
#include "umbra/model/illumination.hpp"

#include <filesystem>
#include <stdexcept>
#include <vector>

namespace umbra {

/// Writes `<dir>/<panel>.png` and `<dir>/<panel>.exr` for every panel; creates `dir`. Requires
/// per-cell results. Returns the files written. Throws OutputError with OpenImageIO's message.
std::vector<std::filesystem::path> write_masks(const Illumination& result, const std::filesystem::path& dir);

}  // namespace umbra
