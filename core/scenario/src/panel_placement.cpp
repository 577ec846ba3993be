#include "internal/panel_placement.hpp"

#include <algorithm>
#include <cmath>

namespace umbra::internal {

void check_panel_placement(Scenario& s) {
  for (const SpacecraftConfig& sc : s.spacecraft) {
    const std::string where = sc.key_path.empty() ? "" : sc.key_path + ": ";
    const std::vector<Panel>& panels = sc.spacecraft.panels;
    double extent = 0;
    for (const Panel& p : panels) extent = std::max({extent, p.length_m, p.width_m, p.origin_m.cwiseAbs().maxCoeff()});
    for (const BodyPart& part : sc.spacecraft.parts) extent = std::max(extent, part.mesh.scale());
    const double tol = 1e-6 * extent;
    std::vector<bool> buried(panels.size(), false);
    for (const BodyPart& part : sc.spacecraft.parts) {
      const Eigen::AlignedBox3d bounds = part.mesh.bounds();
      // Just in front of the centre: a panel mounted flush on a face (lit side out) is outside.
      std::vector<size_t> candidates;
      for (size_t i = 0; i < panels.size(); ++i) {
        const Panel& p = panels[i];
        if (!buried[i] && bounds.contains(p.point(0.5 * p.length_m, 0.5 * p.width_m) + tol * p.normal()))
          candidates.push_back(i);
      }
      // A warning is not worth seconds of parsing: huge meshes with many candidates go unchecked.
      if (candidates.empty() || static_cast<double>(candidates.size()) * part.mesh.faces().size() > 2e8) continue;
      if (!part.mesh.is_closed()) continue;
      for (size_t i : candidates) {
        const Panel& p = panels[i];
        if (!part.mesh.encloses(p.point(0.5 * p.length_m, 0.5 * p.width_m) + tol * p.normal())) continue;
        buried[i] = true;
        s.warnings.push_back(where + "the lit face of panel '" + p.name + "' is inside body part '" + part.label +
                             "' at its centre: the body shades it, its lit fraction stays 0");
      }
    }
    for (size_t i = 0; i < panels.size(); ++i) {
      for (size_t j = i + 1; j < panels.size(); ++j) {
        const Panel &a = panels[i], &b = panels[j];
        if (a.normal().dot(b.normal()) < 1 - 1e-9) continue;  // back to back (two-sided) is fine
        const Vec3 centre_b = b.point(0.5 * b.length_m, 0.5 * b.width_m);
        if (std::abs((centre_b - a.origin_m).dot(a.normal())) > tol) continue;  // parallel planes
        const Vec2 st = a.coordinates(centre_b);
        const Vec2 ts = b.coordinates(a.point(0.5 * a.length_m, 0.5 * a.width_m));
        const bool b_on_a = st.x() >= -tol && st.x() <= a.length_m + tol && st.y() >= -tol && st.y() <= a.width_m + tol;
        const bool a_on_b = ts.x() >= -tol && ts.x() <= b.length_m + tol && ts.y() >= -tol && ts.y() <= b.width_m + tol;
        if (!b_on_a && !a_on_b) continue;
        s.warnings.push_back(where + "panels '" + a.name + "' and '" + b.name +
                             "' lie on top of each other in the same plane, facing the same way: neither shades "
                             "the other, so the same area and its power are counted twice");
      }
    }
  }
}

}  // namespace umbra::internal
