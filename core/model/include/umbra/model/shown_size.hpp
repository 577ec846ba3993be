#pragma once
// How a size is shown to a user (the snapshot's area_m2, Python's panel dicts).

namespace umbra {

/// `v` rounded to 7 significant digits, what a float32 holds. Meshes store float32 vertices, so a
/// 0.1 x 0.3 m panel read from one is 0.02999999940395348 m^2 in double; shown, it is 0.03. Only
/// the display rounds: the solvers keep the value they computed with. Non-finite values come back
/// as they are.
double shown_size(double v);

}  // namespace umbra
