#pragma once
// Checks of the readers' refusals: that bad input is refused with an umbra::InputError naming the
// file, the place in it and what is wrong. One helper instead of a try / FAIL / catch block per
// case, so that a table of bad inputs reads as a table.
//
//   EXPECT_TRUE(test::throws_input_error([&] { parse_oem(text, "bad.oem"); },
//                                        {.file = "bad.oem", .location = "line 3", .words = {"is not a number"}}))
//       << c.what;

#include "umbra/model/error.hpp"

#include <gtest/gtest.h>

#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace umbra::test {

/// What a refusal must say; a field left unset is not checked.
struct Refusal {
  std::optional<std::string> file = std::nullopt;      ///< InputError::file()
  std::optional<std::string> location = std::nullopt;  ///< InputError::location(): a key path or `line N`
  std::vector<std::string> words = {};                 ///< substrings InputError::message() must contain
  bool one_line = false;  ///< what() must have no line break (the CLI prints it as one line)
};

/// Success if fn() throws an InputError (or a type derived from it) that says what `want` says;
/// otherwise what it threw instead, or that it threw nothing.
::testing::AssertionResult throws_input_error(const std::function<void()>& fn, const Refusal& want);

/// A malformed text for a line-oriented reader, and where and how the reader must refuse it.
struct BadText {
  const char* what;  ///< the defect, for the failure message
  std::string text;
  int line;             ///< the line the error must name
  const char* message;  ///< a substring of the message
};

/// Each case, read by parse(text, file), must be refused with an InputError naming `file`, `line N`
/// and the message.
template <class Parse>
void expect_each_refused(const std::vector<BadText>& cases, const std::string& file, Parse parse) {
  for (const BadText& c : cases) {
    EXPECT_TRUE(throws_input_error([&] { (void)parse(c.text, file); },
                                   {.file = file, .location = "line " + std::to_string(c.line), .words = {c.message}}))
        << c.what;
  }
}

/// Success if fn() throws std::invalid_argument whose what() names `field` (the library's own
/// checks of a value type, e.g. check(PowerSystem)); otherwise what happened instead.
inline ::testing::AssertionResult throws_invalid_argument_naming(const std::function<void()>& fn,
                                                                 const std::string& field) {
  try {
    fn();
  } catch (const std::invalid_argument& e) {
    if (std::string(e.what()).find(field) != std::string::npos) return ::testing::AssertionSuccess();
    return ::testing::AssertionFailure() << "the message does not name " << field << ": " << e.what();
  }
  return ::testing::AssertionFailure() << field << " accepted";
}

/// `text` with the first occurrence of `from` replaced by `to`: one defect in a good file. A test
/// failure, and `text` unchanged, if `from` is not in it (the case would test nothing).
std::string edited(std::string text, std::string_view from, std::string_view to);

}  // namespace umbra::test
