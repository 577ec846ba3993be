#pragma once
// Warnings for panels placed where the user probably did not mean them.

#include "umbra/scenario/scenario.hpp"

namespace umbra::internal {

/// Panels the user probably did not mean, at their scenario poses: a lit face buried in a closed
/// body part (always lit fraction 0), or two panels on top of each other facing the same way (a
/// shadow ray leaves a panel's plane before it could meet the other, so both are lit: the area
/// counts twice). Both are accepted silently by the solvers; they may still be meant (a stowed
/// panel, a copy for a second electrical model), so they are warnings, not errors.
void check_panel_placement(Scenario& s);

}  // namespace umbra::internal
