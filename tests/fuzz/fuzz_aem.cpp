// libFuzzer target: the CCSDS AEM reader on arbitrary bytes must only ever throw InputError, and
// what it accepts must survive its own writer: parse_aem(write_aem(x)) is accepted too.
#include "fuzz_entry_points.hpp"

#include "umbra/flight/aem.hpp"

namespace umbra::fuzz {

void aem(const uint8_t* data, size_t size) { check_rewrite_reparses(as_text(data, size), "aem", parse_aem, write_aem); }

}  // namespace umbra::fuzz

UMBRA_FUZZ_TARGET(umbra::fuzz::aem);
