#pragma once
// The results of an execution as OGC API - Processes 1.0 returns them: "raw" (the one output's
// bytes; outputs by reference as Link headers of a 204) or a results document
// {"<output id>": {"value": ..., "mediaType": ...} | {"href": ..., "type": ...}}, with exactly the
// outputs the request asked for, each by value or by reference. A job's outputs are the files of
// its folder; /jobs/{id}/results/{output} serves one.

#include "http_server.hpp"
#include "umbra/serve/execution.hpp"

#include <filesystem>
#include <string>
#include <vector>

namespace umbra::serve {

/// Where the outputs of a finished execution are.
struct ResultSource {
  Process process = Process::snapshot;
  std::filesystem::path out_dir;  ///< the job's out/ (a job), or empty
  /// A synchronous answer in memory, or nullptr. A raw answer takes its body (moved: an answer
  /// of cell arrays can be hundreds of MB, not to be held twice).
  InstantOutput* instant = nullptr;
  std::string results_url;  ///< absolute: http://HOST/jobs/ID/results (references point below it)
};

/// The results reply for `delivery`: raw or the document.
Reply results_reply(const ResultSource& source, const Delivery& delivery);

/// GET /jobs/{id}/results/{name}: an output by its id (`files`: the listing of every file), or any
/// file the job wrote by its path (the listing is the whitelist). nullopt: no such output or file.
std::optional<Reply> output_reply(const ResultSource& source, const std::string& name);

/// Every file under `out_dir`, relative, sorted.
std::vector<std::string> files_under(const std::filesystem::path& out_dir);

}  // namespace umbra::serve
