#include "replies.hpp"

namespace umbra::serve {

Reply json_reply(const nlohmann::json& j, unsigned status) {
  Reply r;
  r.status = status;
  r.body = j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
  return r;
}

Reply not_found(const std::string& detail) { return problem_reply(404, "/problems/not-found", "Not Found", detail); }

Reply invalid_input(const std::string& detail) {
  return problem_reply(400, "/problems/invalid-input", "Bad Request", detail);
}

Reply no_such_job(const std::string& id) {
  return problem_reply(404, std::string(kOgcProblem) + "no-such-job", "No Such Job", "no job '" + id + "'");
}

Reply busy(bool stopping, int max_queue) {
  Reply r = problem_reply(503, "/problems/busy", "Service Unavailable",
                          stopping ? "the server is shutting down"
                                   : "the queue is full (" + std::to_string(max_queue) +
                                         " requests, jobs and uploads, --max-queue); try again later");
  r.headers.emplace_back("Retry-After", "5");
  return r;
}

Reply insufficient_storage(const std::string& detail) {
  return problem_reply(507, "/problems/insufficient-storage", "Insufficient Storage", detail);
}

std::string content_type_of(const std::filesystem::path& file) {
  const std::string ext = file.extension().string();
  if (ext == ".csv") return "text/csv";
  if (ext == ".json") return "application/json";
  if (ext == ".png") return "image/png";
  if (ext == ".exr") return "image/x-exr";
  if (ext == ".html") return "text/html; charset=utf-8";
  return "application/octet-stream";
}

}  // namespace umbra::serve
