#pragma once
// `umbra render`'s arguments and command (tools/src/render_command.cpp): the pictures are the
// output library's (umbra/output/render.hpp); the command picks the files, the frames, the contact
// sheet and the video.

#include <atomic>
#include <iosfwd>
#include <string>

namespace umbra::cli {

/// The arguments of `umbra render`.
struct RenderArgs {
  std::string scenario_file;  ///< empty: the embedded default
  std::string method;         ///< empty: the scenario's solver.method
  std::string at;             ///< ISO-8601 UTC instant, or seconds since the start; empty: the start
  std::string spacecraft;     ///< empty: the first
  std::string out = "view.png";
  std::string size = "1024x768";
  std::string view = "iso";
  int samples = 2;         ///< s x s samples per pixel (anti-aliasing)
  std::string frames_dir;  ///< non-empty: one frame per step (every `every`-th) and a contact sheet
  int every = 1;
  std::string video;  ///< with frames: assemble them into this file with ffmpeg, if installed
  /// With frames: checked before each frame; once true, the render stops (SIGINT/SIGTERM).
  const std::atomic<bool>* cancel = nullptr;
};

/// `umbra render`: one picture into `out`, or with frames one PNG per step (every `every`-th), a
/// contact sheet and, if asked, a video. Returns the exit code (kExitInterrupted when `cancel`
/// stopped the frames, which stay on disk, without the contact sheet or video). With frames, a
/// progress line on `err` once it has run for 2 s. Throws InputError for bad arguments (more than
/// Limits::kMaxRenderFrames frames, naming `--every`), OutputError when an image cannot be written
/// or the font is missing.
int render_command(const RenderArgs& args, std::ostream& out, std::ostream& err);

}  // namespace umbra::cli
