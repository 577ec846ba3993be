#include "umbra/output/report.hpp"

#include "umbra/output/mask_writer.hpp"
#include "umbra/output/render.hpp"
#include "umbra/model/output_file.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <optional>
#include <sstream>

namespace umbra {

namespace {

// The report's pictures: big enough to read the legend, small enough to keep the page a few MB.
constexpr int kRenderWidth = 960;
constexpr int kRenderHeight = 720;
constexpr int kRenderSamples = 2;

std::string escape(const std::string& s) {
  std::string out;
  out.reserve(s.size());
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string num(double v, const char* fmt = "%.4f") {
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, v);
  return buf;
}

// A summary figure that may not exist (null in summary.json): a dash, never a made-up 0.
std::string optional_num(const nlohmann::json& v) {
  return v.is_number() ? num(v.get<double>()) : std::string("&ndash;");
}

std::vector<unsigned char> read_bytes(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw OutputError(file.string() + ": cannot read");
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::string data_uri_png(const std::filesystem::path& file) {
  return "data:image/png;base64," + base64_encode(read_bytes(file));
}

// A picture shown at its own size (never shrunk below it while the page is wide enough, so its
// text stays readable) that opens full size over the page when clicked: the figure is the target
// of its own link (CSS :target, no script needed to open it), and the close link returns to the
// anchor just before it, so the page scrolls back to where the reader was. `id` names the figure in the URL
// (report.html#fig-shadow_area opens that curve).
void write_figure(std::ostringstream& h, const std::string& id, const std::string& cls, const std::string& src,
                  const std::string& alt, const std::string& caption) {
  h << "<span class=\"at\" id=\"at-" << id << "\"></span><figure class=\"zoom " << cls << "\" id=\"fig-" << id
    << "\"><a class=\"close\" href=\"#at-" << id << "\" title=\"close (Esc)\">&times;</a><a class=\"open\" href=\"#fig-"
    << id << "\" title=\"click for full size\"><img src=\"" << src << "\" alt=\"" << alt << "\"></a><figcaption>"
    << caption << "</figcaption></figure>\n";
}

std::string json_text(const nlohmann::json& j, const std::string& key) {
  if (!j.contains(key) || j[key].is_null()) return "-";
  if (j[key].is_string()) return escape(j[key].get<std::string>());
  if (j[key].is_number_integer()) return std::to_string(j[key].get<long long>());
  if (j[key].is_number()) return num(j[key].get<double>(), "%.6g");
  return escape(j[key].dump());
}

// The electrical results of the panels that have an electrical layout (summary.json's
// panels[].power), which the incident energy above does not show: what the strings deliver at their
// operating point, what they would with the lit area spread evenly, and the mismatch loss between.
void write_power_table(std::ostringstream& h, const nlohmann::json& panels) {
  bool any = false;
  for (const auto& p : panels) any = any || p.contains("power");
  if (!any) return;
  h << "<h3>Electrical power</h3>\n<table class=\"power\"><tr><th>panel</th><th>electrical energy [Wh]</th>"
       "<th>energy without mismatch [Wh]</th><th>mismatch loss [%]</th><th>mean power [W]</th>"
       "<th>energy per day [Wh]</th><th>orbit period [min]</th><th>energy per orbit [Wh]</th></tr>\n";
  for (const auto& p : panels) {
    if (!p.contains("power")) continue;
    const auto& w = p["power"];
    const auto scaled = [&w](const char* key, double factor) {
      return w[key].is_number() ? num(w[key].get<double>() * factor, "%.2f") : std::string("&ndash;");
    };
    h << "<tr><td>" << escape(p["name"].get<std::string>()) << "</td><td class=\"n\">" << scaled("energy_Wh", 1.0)
      << "</td><td class=\"n\">" << scaled("ideal_energy_Wh", 1.0) << "</td><td class=\"n\">"
      << scaled("mismatch_loss_fraction", 100.0) << "</td><td class=\"n\">" << scaled("mean_power_w", 1.0)
      << "</td><td class=\"n\">" << scaled("energy_per_day_Wh", 1.0) << "</td><td class=\"n\">"
      << scaled("orbit_period_s", 1.0 / 60.0) << "</td><td class=\"n\">" << scaled("energy_per_orbit_Wh", 1.0)
      << "</td></tr>\n";
  }
  h << "</table>\n<p class=\"note\">Energy per day and per orbit: the run's mean power over those spans. "
       "The mismatch loss is 1 - electrical energy / energy without mismatch.</p>\n";
}

// The body faces' own light (summary.json's faces[]): where sensors, radiators and cold equipment
// go. The absorbed-flux columns only when some face has optical properties.
void write_faces_table(std::ostringstream& h, const nlohmann::json& sc) {
  if (!sc.contains("faces") || sc["faces"].empty()) return;
  const auto& faces = sc["faces"];
  bool flux = false;
  for (const auto& f : faces) flux = flux || f["mean_absorbed_flux_w_m2"].is_number();
  h << "<h3>Body faces</h3>\n<table class=\"faces\"><tr><th>face</th><th>area [m&sup2;]</th><th>lit time [h]</th>"
       "<th>mean lit fraction</th>";
  if (flux) h << "<th>mean absorbed flux [W/m&sup2;]</th><th>peak absorbed flux [W/m&sup2;]</th>";
  h << "</tr>\n";
  const auto flux_cell = [](const nlohmann::json& v) {
    return v.is_number() ? num(v.get<double>(), "%.2f") : std::string("&ndash;");
  };
  for (const auto& f : faces) {
    h << "<tr><td>" << escape(f["name"].get<std::string>()) << "</td><td class=\"n\">"
      << num(f["area_m2"].get<double>()) << "</td><td class=\"n\">"
      << num(f["lit_time_s"].get<double>() / 3600.0, "%.3f") << "</td><td class=\"n\">"
      << num(f["mean_lit_fraction"].get<double>()) << "</td>";
    if (flux) {
      h << "<td class=\"n\">" << flux_cell(f["mean_absorbed_flux_w_m2"]) << "</td><td class=\"n\">"
        << flux_cell(f["peak_absorbed_flux_w_m2"]) << "</td>";
    }
    h << "</tr>\n";
  }
  h << "</table>\n<p class=\"note\">A face group is the faces of one part sharing a normal. Mean lit fraction "
       "over all steps (eclipse steps count as 0); lit time: steps with any light on the face.</p>\n";
}

// The solar radiation pressure torque (summary.json's srp, spacecraft with an "srp" block): what
// sizes the reaction wheels. In micro-newton metres, the scale of a small satellite's SRP torque.
void write_srp_table(std::ostringstream& h, const nlohmann::json& sc) {
  if (!sc.contains("srp") || !sc["srp"].is_object()) return;
  const auto& srp = sc["srp"];
  const auto micro = [](const nlohmann::json& v) {
    return v.is_number() ? num(v.get<double>() * 1e6, "%.6g") : std::string("&ndash;");
  };
  const auto& momentum = srp["momentum"];
  const bool has_momentum = momentum.is_object();
  h << "<h3>SRP</h3>\n<table class=\"srp\"><tr><th>mean torque [&micro;N m]</th><th>peak torque [&micro;N m]</th>"
       "<th>peak at (UTC)</th><th>peak at [s]</th><th>momentum |H| [&micro;N m s]</th>"
       "<th>H<sub>x</sub> GCRF [&micro;N m s]</th><th>H<sub>y</sub> GCRF [&micro;N m s]</th>"
       "<th>H<sub>z</sub> GCRF [&micro;N m s]</th></tr>\n<tr><td class=\"n\">"
    << micro(srp["mean_torque_Nm"]) << "</td><td class=\"n\">" << micro(srp["peak_torque_Nm"]) << "</td><td>"
    << (srp["peak_torque_utc"].is_string() && !srp["peak_torque_utc"].get<std::string>().empty()
            ? json_text(srp, "peak_torque_utc")
            : std::string("&ndash;"))
    << "</td><td class=\"n\">" << json_text(srp, "peak_torque_t_s") << "</td><td class=\"n\">"
    << (has_momentum ? micro(momentum["magnitude_Nms"]) : std::string("&ndash;"));
  for (int i = 0; i < 3; ++i)
    h << "</td><td class=\"n\">" << (has_momentum ? micro(momentum["gcrf_Nms"][i]) : std::string("&ndash;"));
  h << "</td></tr>\n</table>\n<p class=\"note\">Torque magnitude about the centre of mass; the mean is "
       "time-weighted. H: the angular momentum the torque accumulates over the run, the integral of the GCRF "
       "torque (trapezoid rule)"
    << (has_momentum ? "" : "; none for a fixed Sun, which has no inertial frame") << ".</p>\n";
}

}  // namespace

std::string base64_encode(const std::vector<unsigned char>& bytes) {
  static constexpr char kAlphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const unsigned v = (bytes[i] << 16) | (bytes[i + 1] << 8) | bytes[i + 2];
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += kAlphabet[(v >> 6) & 63];
    out += kAlphabet[v & 63];
  }
  if (i + 1 == bytes.size()) {
    const unsigned v = bytes[i] << 16;
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += "==";
  } else if (i + 2 == bytes.size()) {
    const unsigned v = (bytes[i] << 16) | (bytes[i + 1] << 8);
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += kAlphabet[(v >> 6) & 63];
    out += '=';
  }
  return out;
}

std::filesystem::path write_report(const Scenario& s, SolverMethod method, const nlohmann::json& summary,
                                   const WorstStep& worst, const std::filesystem::path& dir) {
  std::ostringstream h;
  h << "<!doctype html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n"
    << "<title>Umbra report: " << escape(s.name) << "</title>\n"
    << "<style>\n"
       "body{font-family:sans-serif;margin:2em auto;padding:0 1em;max-width:1200px;color:#222;line-height:1.4}\n"
       "h1{margin-bottom:0.2em} h2{border-bottom:1px solid #ccc;padding-bottom:0.2em;margin-top:1.6em}\n"
       "table{border-collapse:collapse;margin:0.5em 0} td,th{border:1px solid #ccc;padding:0.25em 0.6em}\n"
       "th{background:#f2f2f2;text-align:left} td.n{text-align:right;font-variant-numeric:tabular-nums}\n"
       "figure{display:inline-block;margin:0.5em 1em 0.5em 0;vertical-align:top;max-width:100%}\n"
       "figure img{max-width:100%;height:auto;border:1px solid #ddd} figcaption{font-size:0.9em;color:#555}\n"
       "img.mask{image-rendering:pixelated;width:400px}\n"
       // Curves and renders at their own size (max-width only where the window is narrower), one
       // per row; a click opens one full size over the page (:target), scrolling within it when
       // it is larger than the window; the cross, Esc or a click on it closes it.
       "figure.zoom{display:block;margin:0.8em 0} figure.zoom img{cursor:zoom-in}\n"
       "figure.zoom a.close{display:none}\n"
       "figure.zoom:target{position:fixed;inset:0;margin:0;padding:1em;background:rgba(15,15,15,0.92);"
       "overflow:auto;z-index:10;text-align:center;cursor:zoom-out}\n"
       "figure.zoom:target a.close{display:block;position:fixed;top:0;right:0.6em;color:#fff;font-size:2em;"
       "text-decoration:none}\n"
       "figure.zoom:target img{max-width:none;cursor:zoom-out} figure.zoom:target figcaption{color:#ddd}\n"
       ".note{color:#666;font-size:0.9em}\n"
       "</style></head><body>\n";
  h << "<h1>Umbra report: " << escape(s.name) << "</h1>\n";
  h << "<p class=\"note\">Generated by <code>umbra run --report</code>; self-contained (images embedded). Click "
       "a curve or a render to see it full size.</p>\n";

  h << "<h2>Scenario</h2>\n<table>\n";
  const std::pair<const char*, const char*> rows[] = {
      {"source", "source"},   {"method", "method"}, {"epoch (UTC)", "epoch_utc"}, {"duration [s]", "duration_s"},
      {"step [s]", "step_s"}, {"steps", "steps"},   {"Sun model", "sun_model"},   {"solve time [s]", "run_seconds"},
  };
  for (const auto& [label, key] : rows)
    h << "<tr><th>" << label << "</th><td>" << json_text(summary, key) << "</td></tr>\n";
  h << "</table>\n";

  for (const auto& sc : summary["spacecraft"]) {
    h << "<h2>Spacecraft " << escape(sc["name"].get<std::string>()) << "</h2>\n";
    h << "<p>" << sc["steps"].get<long long>() << " steps, sunlit "
      << num(sc["sunlit_time_s"].get<double>() / 3600.0, "%.3f") << " h.</p>\n";
    h << "<table><tr><th>panel</th><th>mean lit fraction</th><th>min lit fraction</th>"
         "<th>mean lit fraction, Sun up in front (self-shadow alone)</th><th>min lit fraction, Sun up in front</th>"
         "<th>lit time [h]</th><th>Sun behind the panel [h]</th>"
         "<th>incident energy [Wh]</th><th>unshadowed energy [Wh]</th><th>energy-weighted lit fraction</th></tr>\n";
    for (const auto& p : sc["panels"]) {
      h << "<tr><td>" << escape(p["name"].get<std::string>()) << "</td><td class=\"n\">"
        << num(p["mean_lit_fraction"].get<double>()) << "</td><td class=\"n\">"
        << num(p["min_lit_fraction"].get<double>()) << "</td><td class=\"n\">"
        << optional_num(p["mean_lit_fraction_sunlit"]) << "</td><td class=\"n\">"
        << optional_num(p["min_lit_fraction_sunlit"]) << "</td><td class=\"n\">"
        << num(p["lit_time_s"].get<double>() / 3600.0, "%.3f") << "</td><td class=\"n\">"
        << num(p["sun_behind_time_s"].get<double>() / 3600.0, "%.3f") << "</td><td class=\"n\">"
        << num(p["incident_energy_Wh"].get<double>(), "%.2f") << "</td><td class=\"n\">"
        << num(p["unshadowed_energy_Wh"].get<double>(), "%.2f") << "</td><td class=\"n\">"
        << optional_num(p["energy_weighted_lit_fraction"]) << "</td></tr>\n";
    }
    h << "</table>\n";
    write_power_table(h, sc["panels"]);
    write_faces_table(h, sc);
    write_srp_table(h, sc);
    const auto& ecl = sc["eclipse_intervals"];
    h << "<h3>Eclipse intervals</h3>\n";
    if (ecl.empty()) {
      h << "<p>None: the spacecraft is sunlit throughout the run.</p>\n";
    } else {
      // Entry and exit are refined between the steps; an interval under way at the run's start or
      // still at its end is cut there, and says so. The penumbra is the time between the eclipse's
      // entry and the umbra's, and between the umbra's exit and the eclipse's ("-": cut, or no umbra).
      h << "<table><tr><th>entry (UTC)</th><th>exit (UTC)</th><th>duration [min]</th><th>umbra</th>"
           "<th>umbra entry (UTC)</th><th>umbra exit (UTC)</th><th>penumbra in / out [s]</th>"
           "<th>min sunlit fraction</th></tr>\n";
      const auto number_at = [](const nlohmann::json& e, const char* key) -> std::optional<double> {
        if (!e.contains(key) || !e[key].is_number()) return std::nullopt;
        return e[key].get<double>();
      };
      const auto span = [](const std::optional<double>& from, const std::optional<double>& to) {
        return from && to ? num(*to - *from, "%.1f") : std::string("-");
      };
      for (const auto& e : ecl) {
        const bool cut_start = e.value("starts_before_run", false);
        const bool cut_end = e.value("ends_after_run", false) || e["exit_utc"].is_null();
        const bool umbra = e["umbra"].get<bool>();
        const std::optional<double> entry = cut_start ? std::nullopt : number_at(e, "entry_t_s");
        const std::optional<double> exit = cut_end ? std::nullopt : number_at(e, "exit_t_s");
        h << "<tr><td>" << json_text(e, "entry_utc") << (cut_start ? " (cut: under way at the run's start)" : "")
          << "</td><td>" << (cut_end ? std::string("(cut: still under way at the run's end)") : json_text(e, "exit_utc"))
          << "</td><td class=\"n\">" << num(e["duration_s"].get<double>() / 60.0, "%.1f") << "</td><td>"
          << (umbra ? "yes" : "penumbra only") << "</td><td>"
          << (umbra && cut_start && !number_at(e, "umbra_entry_t_s") ? std::string("(before the run)")
                                                                     : json_text(e, "umbra_entry_utc"))
          << "</td><td>"
          << (umbra && cut_end && !number_at(e, "umbra_exit_t_s") ? std::string("(after the run)")
                                                                  : json_text(e, "umbra_exit_utc"))
          << "</td><td class=\"n\">"
          << (umbra ? span(entry, number_at(e, "umbra_entry_t_s")) + " / " + span(number_at(e, "umbra_exit_t_s"), exit)
                    : std::string("-"))
          << "</td><td class=\"n\">" << num(e["min_sunlit_fraction"].get<double>()) << "</td></tr>\n";
      }
      h << "</table>\n";
      if (sc.contains("eclipse_total_s") && sc["eclipse_total_s"].is_number()) {
        h << "<p>Total eclipse time over the run: " << num(sc["eclipse_total_s"].get<double>() / 60.0, "%.1f")
          << " min (penumbra included; cut intervals count within the run only).</p>\n";
      }
    }
  }

  h << "<h2>Curves</h2>\n";
  const std::pair<const char*, const char*> curves[] = {
      {"shadow_area", "self-shadow area of each panel (the Sun in front of it, outside eclipse)"},
      {"lit_area", "illuminated area of each panel"},
      {"sun_body_incidence", "Sun incidence on the body faces"},
      {"sun_panel_incidence", "Sun incidence on the panels"},
      {"power", "electrical power of each panel (dotted: no mismatch)"},
      {"state_of_charge", "battery state of charge at the end of each step"},
      {"earth_light", "Earth albedo on the front of each panel (dotted: the Earth's infrared)"},
      {"panel_temperature", "temperature of each thermal panel"},
      {"face_lit_fraction", "lit fraction of each body face group"},
      {"face_absorbed_flux", "solar flux absorbed by each body face group"},
      {"srp_torque", "SRP torque in the body frame: x, y, z and magnitude"},
      {"srp_momentum", "angular momentum accumulated by the SRP torque (GCRF)"}};
  int curve_count = 0;
  for (const auto& [file, caption] : curves) {
    const auto png = dir / "curves" / (std::string(file) + ".png");
    if (!std::filesystem::exists(png)) continue;
    ++curve_count;
    write_figure(h, file, "curve", data_uri_png(png), caption, caption);
  }
  if (curve_count == 0) h << "<p class=\"note\">No curves: plotting needs python3-matplotlib.</p>\n";

  h << "<h2>Worst-shadowed step</h2>\n";
  if (worst.step < 0) {
    h << "<p>No panel is shadowed at any sunlit step.</p>\n";
  } else {
    const SpacecraftConfig& cfg = s.spacecraft[worst.spacecraft];
    const StepState st = SpacecraftTimeline(s, worst.spacecraft).replayed_state(worst.step);
    h << "<p>Step " << worst.step << " (" << escape(s.sun.fixed() ? std::string("fixed Sun") : st.t.iso8601_utc(3))
      << "), spacecraft " << escape(cfg.name) << ", panel " << escape(cfg.spacecraft.panels[worst.panel].name)
      << ": shadow fraction " << num(worst.shadow_fraction) << ".</p>\n";
    StepRenderer renderer(s, worst.spacecraft, method);
    const std::pair<const char*, const char*> views[] = {
        {"iso", "three-quarter view: cells drawn with their lit fraction, the yellow arrow points to the Sun"},
        {"sun",
         "seen from the Sun: the visible part of each panel is its lit area; magenta: the projection "
         "solver's exact shadow outline"}};
    for (const auto& [view, caption] : views) {
      const StepRender r = renderer.render(st, view, kRenderWidth, kRenderHeight, kRenderSamples);
      const auto png = dir / (std::string("render_worst_") + view + ".png");
      write_image(r.image, png);
      write_figure(h, std::string("render_") + view, "render", data_uri_png(png), std::string("render, ") + view + " view",
                   caption);
    }
    h << "<h3>Shadow masks at this step</h3>\n<p class=\"note\">One pixel per cell, white = lit, cell (0, 0) top "
         "left, u to the right.</p>\n";
    for (const Panel& p : cfg.spacecraft.panels) {
      const auto png = dir / "masks" / (p.name + ".png");
      if (!std::filesystem::exists(png)) continue;
      h << "<figure><img class=\"mask\" src=\"" << data_uri_png(png) << "\" alt=\"mask " << escape(p.name)
        << "\"><figcaption>" << escape(p.name) << " (" << p.cells_u << " x " << p.cells_v
        << " cells)</figcaption></figure>\n";
    }
  }

  // Esc or a click closes a picture opened full size. A self-check the page runs on load, for headless tests:
  // every image must have decoded (data-image-check); the smallest ratio of a curve's or render's
  // shown width to its own (data-figure-scale: 1 when none is shrunk); and for a figure opened by
  // the URL (#fig-...) whether it is fixed over the page, at what scale, its size and the window's
  // (data-zoom).
  h << "<script>\nfunction closeFigure() { location.hash = '#at-' + location.hash.slice(5); }\n"
       "document.addEventListener('keydown', function (e) {\n"
       "  if (e.key === 'Escape' && location.hash.indexOf('#fig-') === 0) closeFigure();\n"
       "});\ndocument.addEventListener('click', function (e) {\n"
       "  var open = location.hash.indexOf('#fig-') === 0 ? document.getElementById(location.hash.slice(1)) : null;\n"
       "  if (open && open.contains(e.target)) { e.preventDefault(); closeFigure(); }\n"
       "});\nwindow.addEventListener('load', function () {\n"
       "  var imgs = document.images, ok = 0;\n"
       "  for (var i = 0; i < imgs.length; i++) if (imgs[i].complete && imgs[i].naturalWidth > 0) ok++;\n"
       "  document.body.setAttribute('data-image-check', (ok === imgs.length ? 'ok ' : 'broken ') + ok + '/' + "
       "imgs.length);\n"
       "  var figs = document.querySelectorAll('figure.zoom img'), scale = 1;\n"
       "  for (var k = 0; k < figs.length; k++) scale = Math.min(scale, figs[k].getBoundingClientRect().width / "
       "figs[k].naturalWidth);\n"
       "  document.body.setAttribute('data-figure-scale', scale.toFixed(3));\n"
       "  var open = location.hash.indexOf('#fig-') === 0 ? document.getElementById(location.hash.slice(1)) : null;\n"
       "  if (open) {\n"
       "    var img = open.querySelector('img'), r = open.getBoundingClientRect();\n"
       "    document.body.setAttribute('data-zoom', getComputedStyle(open).position + ' ' + "
       "(img.getBoundingClientRect().width / img.naturalWidth).toFixed(3) + ' ' + Math.round(r.width) + 'x' + "
       "Math.round(r.height) + ' ' + document.documentElement.clientWidth + 'x' + "
       "document.documentElement.clientHeight);\n"
       "  }\n"
       "});\n</script>\n";
  h << "</body></html>\n";

  const auto file = dir / "report.html";
  write_file_atomically(file, h.str());
  return file;
}

}  // namespace umbra
