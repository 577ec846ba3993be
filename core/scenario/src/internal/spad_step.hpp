#pragma once
// The SPAD file's one rule on the grid, shared by the table's check and its writer.

namespace umbra::internal {

/// Throws InputError (--format spad) unless `step_deg` is a whole number of degrees: GMAT and STK
/// read integer steps only.
void check_spad_step(double step_deg);

}  // namespace umbra::internal
