// The SRP table's two files: srp_table.csv and the SPAD file (srp_table.hpp).
//
// SPAD, as GMAT's SPADFileReader reads it (src/gmatutil/util/SPADFileReader.cpp) and STK documents
// it ("Tabulated Area Vector File Format"): header lines `keyword : value` (split at the one colon;
// GMAT needs "Analysis Type : Area" and ignores what it does not know), two `Motion` blocks (1:
// Azimuth, 2: Elevation, Method Step, Minimum, Maximum, an integer Step, the ranges exactly -180 ...
// 180 and -90 ... 90), a line holding END, "Record count : N" with N = (360 / step + 1) (180 / step
// + 1), then a title line beginning with "Azimuth", a units line beginning with "degrees" (the
// force's unit, m^2), a dashed line, and one record per line: azimuth, elevation, the area vector's
// x, y, z, azimuth outer and elevation inner. GMAT looks a record up by the Sun's direction from the
// spacecraft in the body frame (az = atan2(y, x), el = atan2(z, sqrt(x^2 + y^2))) and accelerates
// the spacecraft by P(r) A / m with the area vector A = F / P: the force's own direction.

#include "internal/spad_step.hpp"
#include "internal/row_schema.hpp"
#include "umbra/model/error.hpp"
#include "umbra/model/output_file.hpp"
#include "umbra/model/srp.hpp"
#include "umbra/scenario/srp_table.hpp"

#include <charconv>
#include <cmath>
#include <string>
#include <system_error>

namespace umbra {

namespace {

using internal::CsvLine;

constexpr const char* kCsvHeader =
    "azimuth_deg,elevation_deg,force_x_N_per_W_m2,force_y_N_per_W_m2,force_z_N_per_W_m2,torque_x_Nm_per_W_m2,"
    "torque_y_Nm_per_W_m2,torque_z_Nm_per_W_m2,lit_area_m2,cross_section_m2\n";

// Significant digits of the CSV's numbers: the table is read by tools that interpolate it, and 12
// digits keep it far below any interpolation error while staying readable.
constexpr internal::Format kCsvDigits = internal::general(12);
// Decimals of the SPAD areas [m^2]: fixed notation, as SPAD and GMAT's own files write it, to 1e-12 m^2.
constexpr int kSpadAreaDecimals = 12;

void fixed(std::string& out, double v, int decimals, int width) {
  char buf[352];
  const auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed, decimals);
  UMBRA_CHECK(r.ec == std::errc());
  const auto length = static_cast<int>(r.ptr - buf);
  if (length < width) out.append(static_cast<size_t>(width - length), ' ');
  out.append(buf, r.ptr);
}

// A header value may not hold the colon that separates it from its keyword.
std::string without_colons(std::string text) {
  for (char& c : text) {
    if (c == ':' || c == '\n' || c == '\r') c = ' ';
  }
  return text;
}

}  // namespace

std::string srp_table_csv(const SrpTable& table) {
  UMBRA_CHECK(table.complete);
  std::string out = kCsvHeader;
  CsvLine line;
  for (const SrpTableRow& row : table.rows) {
    line.clear();
    line.number(row.azimuth_deg, internal::fixed(6)).number(row.elevation_deg, internal::fixed(6));
    for (int k = 0; k < 3; ++k) line.number(row.force_per_flux[k], kCsvDigits);
    for (int k = 0; k < 3; ++k) line.number(row.torque_per_flux[k], kCsvDigits);
    line.number(row.lit_area_m2, kCsvDigits).number(row.cross_section_m2, kCsvDigits);
    out.append(line.fields());
    out.push_back('\n');
  }
  return out;
}

namespace internal {

void check_spad_step(double step_deg) {
  if (std::fabs(step_deg - std::round(step_deg)) > 1e-9) {
    throw InputError("srp-table", "--format spad",
                     "GMAT and STK read whole-degree steps only; the table's step is " + std::to_string(step_deg) +
                         " deg");
  }
}

}  // namespace internal

std::string srp_table_spad(const SrpTable& table) {
  UMBRA_CHECK(table.complete);
  internal::check_spad_step(table.step_deg);
  const double step = std::round(table.step_deg);
  const std::string step_text = std::to_string(static_cast<long long>(step));
  std::string out;
  out += "Version            : 4.27\n";
  out += "System             : " + without_colons(table.scenario + " " + table.spacecraft) + "\n";
  out += "Analysis Type      : Area\n";
  out += std::string("Reemission         : ") + (table.reemission == Reemission::none ? "false" : "true") + "\n";
  out += "Reflections        : " + std::to_string(table.bounces - 1) + "\n";
  out += "Pressure           : 1\n";
  out += "\n";
  out += "Motion    : 1\n  Name    : Azimuth\n  Method  : Step\n  Minimum : -180\n  Maximum : 180\n";
  out += "  Step    : " + step_text + "\n";
  out += "Motion    : 2\n  Name    : Elevation\n  Method  : Step\n  Minimum : -90\n  Maximum : 90\n";
  out += "  Step    : " + step_text + "\n";
  out += ": END\n\n";
  out += "Record count       : " + std::to_string(table.rows.size()) + "\n\n";
  out += " AzimuthElevatio  Force(X)  Force(Y)  Force(Z)\n";
  out += " degrees degrees       m^2       m^2       m^2\n";
  out += " ------- ------- --------- --------- ---------\n";
  for (const SrpTableRow& row : table.rows) {
    fixed(out, row.azimuth_deg, 2, 8);
    fixed(out, row.elevation_deg, 2, 8);
    for (int k = 0; k < 3; ++k) {
      out.push_back(' ');
      fixed(out, kSpeedOfLight_m_s * row.force_per_flux[k], kSpadAreaDecimals, 17);
    }
    out.push_back('\n');
  }
  return out;
}

std::vector<std::filesystem::path> write_srp_table(const SrpTable& table, const std::filesystem::path& dir,
                                                   bool spad) {
  std::vector<std::pair<std::filesystem::path, std::string>> files;
  files.emplace_back(dir / "srp_table.csv", srp_table_csv(table));
  if (spad) files.emplace_back(dir / "srp_table.spad", srp_table_spad(table));
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw OutputError(dir.string() + ": cannot create folder: " + ec.message());
  std::vector<std::filesystem::path> written;
  for (const auto& [path, text] : files) {
    write_file_atomically(path, text);  // whole or not at all, a full disk named (a StorageError)
    written.push_back(path);
  }
  return written;
}

}  // namespace umbra
