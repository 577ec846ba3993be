#include "umbra/model/text_file.hpp"

#include "umbra/model/error.hpp"
#include "umbra/model/limits.hpp"

#include <fstream>
#include <system_error>

namespace umbra {

std::string read_input_file(const std::filesystem::path& file, std::string_view kind, const ReadFileOptions& options) {
  const std::string name = file.string();
  const std::string what(kind);
  const std::uintmax_t limit = options.max_bytes > 0 ? options.max_bytes : Limits::kMaxFileBytes;
  std::error_code ec;
  const auto status = std::filesystem::status(file, ec);
  if (!std::filesystem::exists(status)) throw InputError(name, "", "no such " + what + " file");
  if (std::filesystem::is_directory(status)) throw InputError(name, "", "is a folder, not a " + what + " file");
  if (!std::filesystem::is_regular_file(status)) throw InputError(name, "", "not a regular file");
  const auto bytes = std::filesystem::file_size(file, ec);
  if (ec) throw InputError(name, "", "cannot read " + what + " file");
  const std::string too_large = what + " file is larger than the limit of " + std::to_string(limit >> 20) + " MiB";
  if (bytes > limit) throw InputError(name, "", too_large);
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(name, "", "cannot open " + what + " file");
  std::string text;
  text.resize(static_cast<size_t>(bytes));
  in.read(text.data(), static_cast<std::streamsize>(bytes));
  text.resize(static_cast<size_t>(in.gcount()));
  if (in && in.peek() != std::ifstream::traits_type::eof())
    throw InputError(name, "", what + " file changed size while it was read");
  if (options.text && text.find('\0') != std::string::npos) {
    throw InputError(name, "", "not a " + what + " text file (binary data)");
  }
  return text;
}

}  // namespace umbra
