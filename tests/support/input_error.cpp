#include "support/input_error.hpp"

#include <exception>

namespace umbra::test {

::testing::AssertionResult throws_input_error(const std::function<void()>& fn, const Refusal& want) {
  try {
    fn();
  } catch (const InputError& e) {
    ::testing::AssertionResult wrong = ::testing::AssertionFailure();
    bool ok = true;
    if (want.file && e.file() != *want.file) {
      ok = false;
      wrong << "file is '" << e.file() << "', expected '" << *want.file << "'; ";
    }
    if (want.location && e.location() != *want.location) {
      ok = false;
      wrong << "location is '" << e.location() << "', expected '" << *want.location << "'; ";
    }
    for (const std::string& w : want.words) {
      if (e.message().find(w) != std::string::npos) continue;
      ok = false;
      wrong << "the message lacks '" << w << "'; ";
    }
    if (want.one_line && std::string_view(e.what()).find('\n') != std::string_view::npos) {
      ok = false;
      wrong << "what() is more than one line; ";
    }
    if (ok) return ::testing::AssertionSuccess();
    return wrong << "the error: " << e.what();
  } catch (const std::exception& e) {
    return ::testing::AssertionFailure() << "threw another exception than InputError: " << e.what();
  }
  return ::testing::AssertionFailure() << "accepted the input: no InputError";
}

std::string edited(std::string text, std::string_view from, std::string_view to) {
  const size_t at = text.find(from);
  if (at == std::string::npos) {
    ADD_FAILURE() << "'" << from << "' is not in the text to edit";
    return text;
  }
  return text.replace(at, from.size(), to);
}

}  // namespace umbra::test
