#include "render_command.hpp"

#include "commands.hpp"

#include "umbra/model/error.hpp"
#include "umbra/model/limits.hpp"
#include "umbra/output/render.hpp"
#include "umbra/scenario/run.hpp"
#include "umbra/tools/cli.hpp"

#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <ostream>

namespace umbra::cli {

namespace {

std::string format(const char* fmt, double a) {
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, a);
  return buf;
}

bool have_program(const std::string& name) {
  const std::string cmd = "command -v " + name + " >/dev/null 2>&1";
  return std::system(cmd.c_str()) == 0;
}

/// A box-filtered copy `factor` times smaller (for the contact sheet's thumbnails).
Image downscale(const Image& in, int factor) {
  Image out(std::max(1, in.width / factor), std::max(1, in.height / factor));
  for (int y = 0; y < out.height; ++y) {
    for (int x = 0; x < out.width; ++x) {
      float* o = out.at(x, y);
      for (int dy = 0; dy < factor; ++dy) {
        for (int dx = 0; dx < factor; ++dx) {
          const float* p = in.at(std::min(in.width - 1, x * factor + dx), std::min(in.height - 1, y * factor + dy));
          for (int d = 0; d < 3; ++d) o[d] += p[d];
        }
      }
      for (int d = 0; d < 3; ++d) o[d] /= static_cast<float>(factor * factor);
    }
  }
  return out;
}

// The contact sheet of `render --frames`, written band by band as the thumbnails arrive: one row of
// thumbnails in memory, not all of them. Written to `<file>.partial` and renamed when complete, so
// an interrupted render leaves no truncated picture.
class ContactSheetWriter {
 public:
  static constexpr int kGap = 2;

  ContactSheetWriter(std::filesystem::path file, long long count, int thumb_width, int thumb_height)
      : file_(std::move(file)),
        partial_(file_.string() + ".partial"),
        columns_(static_cast<int>(std::min<long long>(8, count))),
        rows_((count + columns_ - 1) / columns_),
        tw_(thumb_width),
        th_(thumb_height),
        band_(columns_ * (tw_ + kGap) + kGap, th_ + kGap) {
    std::error_code ec;
    std::filesystem::create_directories(file_.parent_path(), ec);
    if (ec) throw OutputError(file_.parent_path().string() + ": cannot create folder: " + ec.message());
    out_ = OIIO::ImageOutput::create(file_.string());
    if (!out_) throw OutputError(file_.string() + ": cannot create image writer: " + OIIO::geterror());
    const long long height = rows_ * (th_ + kGap) + kGap;
    if (height > std::numeric_limits<int>::max()) throw OutputError(file_.string() + ": contact sheet too tall");
    OIIO::ImageSpec spec(band_.width, static_cast<int>(height), 3, OIIO::TypeDesc::UINT8);
    spec.attribute("oiio:ColorSpace", "sRGB");
    // The writer is chosen by the final name's extension; it writes into the `.partial` file.
    if (!out_->open(partial_.string(), spec)) throw OutputError(partial_.string() + ": " + out_->geterror());
  }
  ~ContactSheetWriter() {
    if (out_ && !done_) {
      out_->close();
      std::error_code ec;
      std::filesystem::remove(partial_, ec);
    }
  }
  ContactSheetWriter(const ContactSheetWriter&) = delete;
  ContactSheetWriter& operator=(const ContactSheetWriter&) = delete;

  void add(const Image& thumb) {
    const int x0 = kGap + column_ * (tw_ + kGap);
    for (int y = 0; y < std::min(th_, thumb.height); ++y) {
      for (int x = 0; x < std::min(tw_, thumb.width); ++x)
        std::copy(thumb.at(x, y), thumb.at(x, y) + 3, band_.at(x0 + x, kGap + y));
    }
    if (++column_ == columns_) flush_band();
  }

  void finish() {
    if (column_ > 0) flush_band();
    // The bottom margin.
    write_rows(Image(band_.width, kGap));
    if (!out_->close()) throw OutputError(partial_.string() + ": " + out_->geterror());
    done_ = true;
    std::error_code ec;
    std::filesystem::rename(partial_, file_, ec);
    if (ec)
      throw OutputError(file_.string() + ": cannot rename from " + partial_.filename().string() + ": " + ec.message());
  }

 private:
  void flush_band() {
    write_rows(band_);
    std::fill(band_.rgb.begin(), band_.rgb.end(), 0.0f);
    column_ = 0;
  }
  void write_rows(const Image& rows) {
    const std::vector<unsigned char> bytes = to_srgb8(rows);
    if (!out_->write_scanlines(next_row_, next_row_ + rows.height, 0, OIIO::TypeDesc::UINT8, bytes.data())) {
      throw OutputError(partial_.string() + ": " + out_->geterror());
    }
    next_row_ += rows.height;
  }

  std::filesystem::path file_, partial_;
  int columns_;
  long long rows_;
  int tw_, th_;
  Image band_;  // the margin above a row of thumbnails, and the row
  std::unique_ptr<OIIO::ImageOutput> out_;
  int column_ = 0;
  int next_row_ = 0;
  bool done_ = false;
};


}  // namespace

int render_command(const RenderArgs& a, std::ostream& out, std::ostream& err) {
  const Scenario s = load(a.scenario_file, err);
  const size_t index = a.spacecraft.empty() ? 0 : s.spacecraft_index(a.spacecraft);
  const std::array<int, 2> size = parse_size(a.size);
  const std::vector<std::string>& views = view_names();
  if (std::find(views.begin(), views.end(), a.view) == views.end()) {
    std::string names;
    for (const std::string& v : views) names += (names.empty() ? "" : ", ") + v;
    throw InputError("--view", "", "'" + a.view + "': unknown view (one of: " + names + ")");
  }
  if (!a.video.empty() && a.frames_dir.empty()) throw InputError("--video", "", "needs --frames DIR for its frames");
  const SolverMethod method = method_for(a.method, s);
  const SpacecraftTimeline timeline(s, index);
  if (!a.frames_dir.empty()) {
    const long long every = std::max(1, a.every);
    const long long frames = (timeline.step_count() + every - 1) / every;
    if (frames > Limits::kMaxRenderFrames) {
      const long long enough = (timeline.step_count() + Limits::kMaxRenderFrames - 1) / Limits::kMaxRenderFrames;
      throw InputError("--frames", "",
                       std::to_string(frames) + " frames (" + std::to_string(timeline.step_count()) + " steps" +
                           (every > 1 ? ", one in " + std::to_string(every) : std::string()) +
                           ") is more than the limit of " + std::to_string(Limits::kMaxRenderFrames) + ": add --every " +
                           std::to_string(enough) + " (or more) to render every k-th step");
    }
  }
  StepRenderer renderer(s, index, method);

  if (a.frames_dir.empty()) {
    const StepState st = timeline.replayed_state_at(parse_instant(a.at, s).value_or(timeline.start()));
    const auto t0 = std::chrono::steady_clock::now();
    const StepRender r = renderer.render(st, a.view, size[0], size[1], a.samples);
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    write_image(r.image, a.out);
    out << "wrote " << a.out << " (" << size[0] << "x" << size[1] << ", view " << a.view << ", " << format("%.0f", ms)
        << " ms)\n";
    for (size_t p = 0; p < r.sun_view_lit_fraction.size(); ++p) {
      out << "  " << r.result.panels[p].name << ": lit " << format("%.6f", r.result.panels[p].lit_fraction)
          << ", sun-view pixels (before the Earth's penumbra) " << format("%.6f", r.sun_view_lit_fraction[p]) << "\n";
    }
    return kExitOk;
  }

  // One frame per step (every k-th), streamed into a contact sheet, then, if asked, a video.
  const std::filesystem::path dir(a.frames_dir);
  const long long every = std::max(1, a.every);
  const long long frames = (timeline.step_count() + every - 1) / every;
  // Thumbnails about 256 pixels wide, whatever the frame size.
  const int factor = std::max(1, size[0] / 256);
  ContactSheetWriter sheet(dir / "contact_sheet.png", frames, std::max(1, size[0] / factor),
                           std::max(1, size[1] / factor));
  TimelineWalk walk(timeline);
  const auto t0 = std::chrono::steady_clock::now();
  auto last_report = t0;
  bool reported = false;
  long long frame = 0;
  for (long long k = 0; k < timeline.step_count(); k += every) {
    if (a.cancel != nullptr && a.cancel->load()) {
      if (reported) err << "\n";
      err << "umbra render: interrupted after frame " << frame << " of " << frames << "; the frames so far are in "
          << dir.string() << " (no contact sheet";
      if (!a.video.empty()) err << ", no video";
      err << ")\n";
      return kExitInterrupted;
    }
    const StepState st = walk.at(k);
    const StepRender r = renderer.render(st, a.view, size[0], size[1], a.samples);
    // The first frame's camera for all (except from the Sun, whose view moves with it by design).
    if (frame == 0 && a.view != "sun") renderer.fix_camera(r.camera);
    char name[32];
    std::snprintf(name, sizeof name, "frame_%05lld.png", frame++);
    write_image(r.image, dir / name);
    sheet.add(downscale(r.image, factor));
    // As `run`: a progress line only for renders long enough to wonder about, at most twice a second.
    const auto now = std::chrono::steady_clock::now();
    if (std::chrono::duration<double>(now - t0).count() >= 2.0 &&
        std::chrono::duration<double>(now - last_report).count() >= 0.5) {
      last_report = now;
      reported = true;
      char line[128];
      std::snprintf(line, sizeof line, "\rframe %lld / %lld (%.0f%%), %.1f s", frame, frames,
                    100.0 * static_cast<double>(frame) / static_cast<double>(frames),
                    std::chrono::duration<double>(now - t0).count());
      err << line << std::flush;
    }
  }
  if (reported) err << "\n";
  sheet.finish();
  out << "wrote " << frame << " frame(s) and contact_sheet.png to " << dir.string() << "\n";

  if (!a.video.empty()) {
    if (!have_program("ffmpeg")) {
      err << "warning: ffmpeg not found (apt-get install ffmpeg); no video written\n";
      return 0;
    }
    // yuv420p for players that know nothing else; it needs even sizes, hence the scale filter.
    const std::string cmd = "ffmpeg -y -loglevel error -framerate 12 -i '" + (dir / "frame_%05d.png").string() +
                            "' -vf 'scale=trunc(iw/2)*2:trunc(ih/2)*2' -c:v libx264 -pix_fmt yuv420p '" + a.video +
                            "' 2>&1";
    if (std::system(cmd.c_str()) != 0) throw OutputError(a.video + ": ffmpeg failed");
    out << "wrote " << a.video << "\n";
  }
  return 0;
}

}  // namespace umbra::cli
