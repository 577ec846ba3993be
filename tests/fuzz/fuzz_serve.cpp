// libFuzzer target: what a client sends to `umbra serve`. The bytes go through Beast's request
// parser with the server's limits; a request that parses has its body validated as the execution
// request of the process its target names (snapshot when none), with the service's rule that no
// file may be read. The contract: only InputError (or Beast's refusal) on any input, and its
// message is UTF-8 (it goes into a JSON problem document).
#include "fuzz_entry_points.hpp"

#include "umbra/serve/execution.hpp"

#include <boost/asio/buffer.hpp>
#include <boost/beast/http.hpp>
#include <nlohmann/json.hpp>

#include <string>

namespace umbra::fuzz {

void serve_request(const uint8_t* data, size_t size) {
  namespace http = boost::beast::http;
  http::request_parser<http::string_body> parser;
  parser.body_limit(1u << 20);
  parser.header_limit(16u << 10);
  parser.eager(true);
  boost::beast::error_code ec;
  size_t offset = 0;
  while (offset < size && !parser.is_done()) {
    const size_t used = parser.put(boost::asio::buffer(data + offset, size - offset), ec);
    if (ec == http::error::need_more) break;
    if (ec || used == 0) return;
    offset += used;
  }
  if (!parser.is_done()) {
    parser.put_eof(ec);
    if (ec || !parser.is_done()) return;
  }
  const std::string target(parser.get().target());
  serve::Process process = serve::Process::snapshot;
  constexpr std::string_view kPrefix = "/processes/";
  if (target.rfind(kPrefix, 0) == 0) {
    const std::string rest = target.substr(kPrefix.size());
    if (auto p = serve::parse_process(rest.substr(0, rest.find('/')))) process = *p;
  }
  serve::ScenarioCache cache(1);
  const FileResolver no_files = [](const std::string&, std::string_view) -> ResolvedFile {
    throw InputError("", "", "the service reads no files of its own");
  };
  try {
    (void)serve::parse_execution(process, parser.get().body(), cache, no_files);
  } catch (const InputError& e) {
    // The message becomes a problem document's detail: it must be UTF-8, or writing the problem
    // fails (a 500 for a bad byte at 43b5760). nlohmann refuses anything else (type_error 316).
    (void)nlohmann::json(e.what()).dump();
  }
}

}  // namespace umbra::fuzz

UMBRA_FUZZ_TARGET(umbra::fuzz::serve_request);
