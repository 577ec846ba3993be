#pragma once
// The browser app (tools/web) under /app/: the files its build made, served from one folder with
// their content types and caching headers, never a file outside that folder; `/app` sends the
// browser to `/app/`, and `/` asked for as HTML (a browser's address bar) too. The files are
// public, as they are in the repository: a server with a token lets anyone load the page, and
// the page then needs the token for every call it makes to the API.

#include "http_server.hpp"

#include <filesystem>
#include <optional>

namespace umbra::serve {

/// The folder of the built app: $UMBRA_WEB_DIR when set, else share/umbra/web beside the running
/// program's folder (<prefix>/bin/umbra -> <prefix>/share/umbra/web once installed,
/// <build>/tools/umbra -> <build>/share/umbra/web in the build tree). Empty when it holds no
/// index.html (the app was not built: npm missing).
std::filesystem::path find_app_dir();

/// The reply to a GET or HEAD of `/app`, `/app/...` (files; `/app/default-scenario.json`, the
/// embedded default scenario) or of `/` with `Accept: text/html`; nullopt for any other request,
/// which the API answers. `app_dir` is find_app_dir()'s folder (empty: the app is not built).
std::optional<Reply> app_reply(const HttpRequest& request, const std::filesystem::path& app_dir);

}  // namespace umbra::serve
