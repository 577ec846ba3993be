#include "commands.hpp"

#include <cstddef>

namespace umbra::cli {

int serve_command(const ServeArgs& a, int threads, std::ostream& out, std::ostream& err) {
  serve::ServeOptions options = a.options;
  serve::parse_listen(a.listen, options);
  options.data_dir = a.data_dir;
  options.token_file = a.token_file;
  options.max_body_bytes = static_cast<size_t>(a.max_body_mb * 1024 * 1024);
  if (threads > 0 && options.workers == 0) options.workers = threads;
  return serve::serve(options, out, err);
}

}  // namespace umbra::cli
