#include "static_app.hpp"

#include "umbra/scenario/scenario.hpp"

#include <boost/beast/http.hpp>

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <string>
#include <string_view>
#include <system_error>

namespace umbra::serve {

namespace http = boost::beast::http;

namespace {

constexpr std::string_view kPrefix = "/app";

std::string content_type_of(const std::filesystem::path& file) {
  const std::string ext = file.extension().string();
  if (ext == ".html") return "text/html; charset=utf-8";
  if (ext == ".js" || ext == ".mjs") return "text/javascript; charset=utf-8";
  if (ext == ".css") return "text/css; charset=utf-8";
  if (ext == ".json" || ext == ".map") return "application/json";
  if (ext == ".svg") return "image/svg+xml";
  if (ext == ".png") return "image/png";
  if (ext == ".ico") return "image/x-icon";
  if (ext == ".woff2") return "font/woff2";
  if (ext == ".wasm") return "application/wasm";
  if (ext == ".gltf") return "model/gltf+json";
  if (ext == ".glb") return "model/gltf-binary";
  if (ext == ".txt" || ext == ".obj" || ext == ".oem" || ext == ".aem" || ext == ".tle") return "text/plain; charset=utf-8";
  return "application/octet-stream";
}

Reply not_found(const std::string& detail) { return problem_reply(404, "/problems/not-found", "Not Found", detail); }

Reply redirect(unsigned status, const std::string& location) {
  Reply r;
  r.status = status;
  r.content_type = "text/plain; charset=utf-8";
  r.body = "see " + location + "\n";
  r.headers.emplace_back("Location", location);
  return r;
}

// The relative path of a file of the app, or nullopt for anything that is not one: only the
// characters a build writes (letters, digits, - _ . /), no empty, "." or ".." segment and no
// hidden file, so no spelling (percent escapes, backslashes, dot segments) can leave the folder.
std::optional<std::string> safe_relative(std::string_view rest) {
  if (rest.empty()) return std::string("index.html");
  const bool plain = std::all_of(rest.begin(), rest.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.' || c == '/';
  });
  if (!plain || rest.size() > 512) return std::nullopt;
  size_t start = 0;
  while (start <= rest.size()) {
    const size_t end = std::min(rest.find('/', start), rest.size());
    const std::string_view segment = rest.substr(start, end - start);
    if (segment.empty()) {
      if (end == rest.size()) break;  // a trailing slash: the folder's index.html below
      return std::nullopt;
    }
    if (segment.front() == '.') return std::nullopt;
    start = end + 1;
  }
  std::string path(rest);
  if (path.back() == '/') path += "index.html";
  return path;
}

// A weak validator from the file's size and modification time: a reload after a rebuild gets the
// new file, an unchanged one a 304.
std::string etag_of(const std::filesystem::path& file, std::uintmax_t size) {
  std::error_code ec;
  const auto mtime = std::filesystem::last_write_time(file, ec).time_since_epoch().count();
  return "W/\"" + std::to_string(size) + "-" + std::to_string(static_cast<long long>(mtime)) + "\"";
}

Reply file_reply(const HttpRequest& request, const std::filesystem::path& app_dir, const std::string& relative) {
  std::error_code ec;
  const std::filesystem::path root = std::filesystem::canonical(app_dir, ec);
  if (ec) return not_found("the browser app's folder is gone");
  // Symbolic links inside the folder must not lead out of it either.
  const std::filesystem::path file = std::filesystem::weakly_canonical(root / relative, ec);
  const auto [r_end, f_it] = std::mismatch(root.begin(), root.end(), file.begin(), file.end());
  if (ec || r_end != root.end() || !std::filesystem::is_regular_file(file, ec)) {
    return not_found("the browser app has no file '" + relative + "'");
  }
  const std::uintmax_t size = std::filesystem::file_size(file, ec);
  const std::string etag = etag_of(file, size);
  Reply r;
  // Vite names what it puts in assets/ by a hash of the content: those never change. index.html
  // and anything else is checked on every load.
  r.headers.emplace_back("Cache-Control", relative.rfind("assets/", 0) == 0 ? "public, max-age=31536000, immutable"
                                                                            : "no-cache");
  r.headers.emplace_back("ETag", etag);
  r.headers.emplace_back("X-Content-Type-Options", "nosniff");
  r.content_type = content_type_of(file);
  if (request[http::field::if_none_match] == etag) {
    r.status = 304;
    return r;
  }
  r.file = file;
  return r;
}

}  // namespace

std::filesystem::path find_app_dir() {
  std::filesystem::path dir;
  if (const char* env = std::getenv("UMBRA_WEB_DIR"); env && *env) {
    dir = env;
  } else {
    std::error_code ec;
    const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
    if (ec) return {};
    dir = (exe.parent_path() / ".." / "share" / "umbra" / "web").lexically_normal();
  }
  std::error_code ec;
  return std::filesystem::is_regular_file(dir / "index.html", ec) ? dir : std::filesystem::path();
}

std::optional<Reply> app_reply(const HttpRequest& request, const std::filesystem::path& app_dir) {
  if (request.method() != http::verb::get && request.method() != http::verb::head) return std::nullopt;
  const std::string target(request.target());
  const size_t q = target.find('?');
  const std::string_view path = std::string_view(target).substr(0, q);
  const std::string_view query = q == std::string::npos ? std::string_view() : std::string_view(target).substr(q);
  if (path == "/") {
    // A browser asks for HTML first; an API client (curl's */*, a program's application/json)
    // gets the landing page as before.
    const std::string accept(request[http::field::accept]);
    if (app_dir.empty() || accept.find("text/html") == std::string::npos) return std::nullopt;
    return redirect(303, "/app/");
  }
  if (path.substr(0, kPrefix.size()) != kPrefix) return std::nullopt;
  if (path == kPrefix) return redirect(301, std::string(kPrefix) + "/" + std::string(query));
  if (path[kPrefix.size()] != '/') return std::nullopt;
  const std::string_view rest = path.substr(kPrefix.size() + 1);
  if (rest == "default-scenario.json") {
    Reply r;
    r.body = std::string(default_scenario_json());
    r.headers.emplace_back("Cache-Control", "no-cache");
    return r;
  }
  if (app_dir.empty()) {
    return not_found("the browser app is not built into this program's folder: it needs npm when the project is "
                     "built (tools/web; docs/service.md), or UMBRA_WEB_DIR naming a built app");
  }
  const auto relative = safe_relative(rest);
  if (!relative) return not_found("the browser app has no such file");  // the path is not echoed: any bytes
  return file_reply(request, app_dir, *relative);
}

}  // namespace umbra::serve
