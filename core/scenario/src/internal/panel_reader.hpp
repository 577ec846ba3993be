#pragma once
// The scenario's panels: a `panels` entry and its steering, the names a panel may have, and the
// cells of a panel that a mesh part becomes ("panels_from_mesh").

#include "internal/json_reader.hpp"
#include "umbra/flight/attitude.hpp"
#include "umbra/model/spacecraft.hpp"

#include <string>
#include <vector>

namespace umbra::internal {

/// Whether `s` may name a panel or a spacecraft: 1-64 of [A-Za-z0-9_.-], not "." or "..".
bool is_safe_name(const std::string& s);

/// A mesh node's name as a panel name. Panel names become file names (masks/<name>.png): keep
/// [A-Za-z0-9_.-], replace the rest by '_', cut at 64; an empty name becomes "panel<index>".
std::string sanitized_panel_name(const std::string& raw, size_t index);

/// Beyond this size along a side [m], a body part or a panel is most likely in the wrong unit (a
/// file in millimetres read as metres, a length in mm): said in a warning, not refused, since a
/// large antenna or a station may be meant.
inline constexpr double kLargeSize_m = 100.0;

/// The warning for something of `size_m` along its longest side at `where` ("body[0] (mesh
/// 'bus.stl')", "panels[1] (panel 'wing')"), when it exceeds kLargeSize_m; `hint` ends it.
void warn_if_large(double size_m, const std::string& where, const std::string& hint,
                   std::vector<std::string>& warnings);

/// panels[i] (all but its "steering" and "electrical" keys).
Panel parse_panel(const JsonNode& node);

/// panels[i].steering of `panel`.
Steering parse_steering(const JsonNode& node, const Panel& panel);

/// Cells of a mesh panel: "cells": [M, N] (M along u, the rectangle's longer side) or
/// "cells_per_m": [cu, cv] (M = round(length * cu), N = round(width * cv), at least 1 each). `mesh`
/// is the body entry: a density gives too many cells mostly because the panel is far larger than
/// meant (a file in millimetres read as metres, or a "scale" the wrong way up), so the error names
/// the panel's size and blames "scale" when there is one.
void set_mesh_panel_cells(const JsonNode& mesh, const JsonNode& pfm, Panel& p);

}  // namespace umbra::internal
