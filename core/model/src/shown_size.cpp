#include "umbra/model/shown_size.hpp"

#include <charconv>
#include <cmath>
#include <system_error>

namespace umbra {

double shown_size(double v) {
  if (!std::isfinite(v)) return v;
  // Printed to 7 significant digits and read back: the double nearest that decimal.
  char buf[32];
  const auto printed = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general, 7);
  double out = v;
  if (printed.ec != std::errc() || std::from_chars(buf, printed.ptr, out).ec != std::errc()) return v;
  return out;
}

}  // namespace umbra
