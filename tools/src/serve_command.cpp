#include "commands.hpp"

namespace umbra::cli {

int serve_command(const ServeArgs& a, int threads, std::ostream& out, std::ostream& err) {
  serve::ServeOptions options = a.options;
  if (threads > 0 && options.workers == 0) options.workers = threads;
  return serve::serve(options, out, err);
}

}  // namespace umbra::cli
