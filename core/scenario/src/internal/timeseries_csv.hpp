#pragma once
// timeseries.csv and faces.csv: their headers, how a row is printed, and how a printed row is read
// back. Shared by the files (run_files.cpp) and the statistics (run_summary.cpp), which are built
// from the rows as printed.

#include "umbra/scenario/run_summary.hpp"
#include "umbra/scenario/simulation.hpp"
#include "umbra/scenario/spacecraft_srp.hpp"

#include <charconv>
#include <cstdio>
#include <string>
#include <string_view>
#include <vector>

namespace umbra::internal {

inline constexpr const char* kSeriesHeader =
    "time_utc,t_s,spacecraft,panel,sunlit_fraction,sun_gcrf_x,sun_gcrf_y,sun_gcrf_z,"
    "sc_gcrf_x_m,sc_gcrf_y_m,sc_gcrf_z_m,sun_body_x,sun_body_y,sun_body_z,"
    "sun_panel_incidence_deg,hinge_deg,hinge2_deg,shadow_area_m2,lit_area_m2,lit_fraction,"
    "irradiance_w_m2,power_w,power_ideal_w\n";
inline constexpr const char* kFacesHeader =
    "time_utc,t_s,spacecraft,face,area_m2,sun_incidence_deg,lit_area_m2,lit_fraction,absorbed_flux_w_m2\n";
inline constexpr const char* kSrpHeader =
    "time_utc,t_s,spacecraft,force_body_x_N,force_body_y_N,force_body_z_N,torque_body_x_Nm,torque_body_y_Nm,"
    "torque_body_z_Nm,force_gcrf_x_N,force_gcrf_y_N,force_gcrf_z_N,torque_gcrf_x_Nm,torque_gcrf_y_Nm,torque_gcrf_z_Nm,"
    "accel_gcrf_x_m_s2,accel_gcrf_y_m_s2,accel_gcrf_z_m_s2\n";

// One CSV line, its numbers written by std::to_chars with a precision, which the standard
// specifies as printf's %.<p>g / %.<p>f: the same bytes as snprintf, 5-10x faster. Formatting
// with snprintf was 60 % of a year-long run (perf: __printf_fp_l, hack_digit, __mpn_divrem), more
// than solving the year with the projection solver.
class CsvLine {
 public:
  void clear() {
    text_.clear();
    first_ = true;
  }
  CsvLine& text(std::string_view v) {
    separator();
    text_.append(v);
    return *this;
  }
  CsvLine& general(double v, int precision) { return number(v, std::chars_format::general, precision); }
  CsvLine& fixed(double v, int precision) { return number(v, std::chars_format::fixed, precision); }
  CsvLine& integer(size_t v);
  /// The line without its newline (for parsing it back) and with it (for the file).
  std::string_view fields() const { return text_; }
  void write_to(std::FILE* file);

 private:
  void separator() {
    if (!first_) text_.push_back(',');
    first_ = false;
  }
  CsvLine& number(double v, std::chars_format format, int precision);
  std::string text_;
  bool first_ = true;
};

/// Prints panel `panel`'s row of one step into `line` (without the newline). An empty `utc` is a
/// fixed-Sun run's: no time, so the inertial-frame fields are left empty too.
void format_series_row(CsvLine& line, const std::string& utc, const StepState& state, const std::string& spacecraft,
                       size_t panel, const PanelIllumination& result);

/// Reads a printed timeseries row back (the fields the statistics use).
TimeseriesRow parse_series_row(std::string_view line, size_t spacecraft, size_t panel, double step_s);

/// A body face receiver's row of faces.csv; absorbed_flux_w_m2 is empty without optical properties.
void format_face_row(CsvLine& line, const std::string& utc, const StepState& state, const std::string& spacecraft,
                     const FaceIllumination& face, const std::optional<OpticalProperties>& optical);
FaceRow parse_face_row(std::string_view line, size_t spacecraft, size_t face, double step_s);

/// A spacecraft's row of srp.csv; the GCRF fields are empty for a fixed Sun, the acceleration
/// without a mass.
void format_srp_row(CsvLine& line, const std::string& utc, const StepState& state, const std::string& spacecraft,
                    const StepSrp& srp);
SrpRow parse_srp_row(std::string_view line, size_t spacecraft, double step_s);

}  // namespace umbra::internal
