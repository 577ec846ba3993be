// libFuzzer target: the CCSDS OEM reader on arbitrary bytes must only ever throw InputError, and
// what it accepts must survive its own writer: parse_oem(write_oem(x)) is accepted too.
#include "fuzz_entry_points.hpp"

#include "umbra/flight/oem.hpp"

namespace umbra::fuzz {

void oem(const uint8_t* data, size_t size) { check_rewrite_reparses(as_text(data, size), "oem", parse_oem, write_oem); }

}  // namespace umbra::fuzz

UMBRA_FUZZ_TARGET(umbra::fuzz::oem);
