// Mesh files through Assimp: one box in six encodings casts one shadow; millimetre models scale;
// node names and transforms survive; "panels_from_mesh" fits rectangles and warns; an open mesh
// goes through the projection's face union and agrees with the ray tracer. The files come from
// tests/reference/make_gltf.py.
#include "umbra/model/error.hpp"
#include "umbra/model/mesh.hpp"
#include "umbra/scenario/mesh_import.hpp"
#include "umbra/scenario/scenario.hpp"
#include "umbra/scenario/simulation.hpp"
#include "umbra/projection/contour_projection_solver.hpp"
#include "umbra/raytrace/embree_shadow_solver.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "support/compare.hpp"
#include "support/input_error.hpp"

namespace umbra {
namespace {

const std::filesystem::path kMeshes = std::filesystem::path(UMBRA_TEST_DATA_DIR) / "meshes";
const std::filesystem::path kExamples = std::filesystem::path(UMBRA_TEST_DATA_DIR) / ".." / ".." / "examples";

// A 2 x 2 m panel at z = 0 under the box (z 0.75..1.25), lit obliquely so the shadow lies inside it.
Spacecraft scene_with(const TriangleMesh& occluder) {
  Spacecraft sc;
  sc.parts.push_back({"box", occluder});
  sc.panels.push_back(Panel::from_corner("deck", Vec3(-1, -1, 0), Vec3::UnitX(), Vec3::UnitY(), 2.0, 2.0, 64, 64));
  return sc;
}

BodyFrameState oblique_sun() {
  BodyFrameState s;
  s.sun_body = Vec3(0.3, 0.2, 1.0).normalized();
  return s;
}

std::vector<double> raytraced(const TriangleMesh& m) {
  EmbreeShadowSolver solver(scene_with(m));
  return solver.solve(oblique_sun()).panels[0].cell_lit_fraction;
}

std::vector<double> projected(const TriangleMesh& m) {
  ContourProjectionSolver solver(scene_with(m));
  return solver.solve(oblique_sun()).panels[0].cell_lit_fraction;
}

TEST(MeshImport, TheSameBoxInEveryFormatCastsTheSameShadow) {
  const TriangleMesh reference = TriangleMesh::box(Vec3(1.0, 1.0, 0.5), Vec3(0.25, 0.0, 1.0));
  const std::vector<double> ray_ref = raytraced(reference);
  const std::vector<double> proj_ref = projected(reference);
  double lit = 0;
  for (double f : proj_ref) lit += f;
  ASSERT_LT(lit, 64.0 * 64.0 - 100.0) << "the box must shadow part of the panel";
  for (const char* name : {"box.stl", "box_binary.stl", "box.obj", "box.gltf", "box.glb", "box.ply"}) {
    SCOPED_TRACE(name);
    const TriangleMesh m = load_mesh(kMeshes / name);
    EXPECT_EQ(m.faces().size(), 12u);
    EXPECT_TRUE(m.is_closed());
    // Every coordinate is exact in float (make_gltf.py), so the bounds are exact.
    EXPECT_EQ(m.bounds().min(), Vec3(-0.25, -0.5, 0.75));
    EXPECT_EQ(m.bounds().max(), Vec3(0.75, 0.5, 1.25));
    double area = 0;
    for (double a : m.face_areas()) area += a;
    EXPECT_NEAR(area, 2.0 * (1.0 * 1.0 + 1.0 * 0.5 + 1.0 * 0.5), 1e-12);
    EXPECT_EQ(raytraced(m), ray_ref);  // same rays, same triangles: bit-identical
    const std::vector<double> proj = projected(m);
    ASSERT_EQ(proj.size(), proj_ref.size());
    for (size_t i = 0; i < proj.size(); ++i) EXPECT_NEAR(proj[i], proj_ref[i], 1e-12) << "cell " << i;
  }
}

TEST(MeshImport, AMillimetreModelWithScaleMatchesTheMetreModel) {
  const TriangleMesh metres = load_mesh(kMeshes / "box.gltf");
  const TriangleMesh millimetres = load_mesh(kMeshes / "box_mm.gltf", 0.001);
  EXPECT_LT((millimetres.bounds().min() - metres.bounds().min()).norm(), 1e-15);
  EXPECT_LT((millimetres.bounds().max() - metres.bounds().max()).norm(), 1e-15);
  const std::vector<double> a = projected(metres), b = projected(millimetres);
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) EXPECT_NEAR(a[i], b[i], 1e-9) << "cell " << i;
  EXPECT_EQ(raytraced(metres), raytraced(millimetres));
}

TEST(MeshImport, PartsKeepNodeNamesAndTransforms) {
  const std::vector<NamedPart> parts = load_mesh_parts(kMeshes / "parts.gltf");
  std::vector<std::string> names;
  for (const NamedPart& p : parts) names.push_back(p.name);
  EXPECT_EQ(names, (std::vector<std::string>{"bus", "panel_a", "panel b", "panel_bent", "panel_l"}));
  // panel_a: the unit quad in z = 0, turned +90 deg about x (y -> z) and moved by +2 in x.
  const TriangleMesh& a = parts[1].mesh;
  EXPECT_LT((a.bounds().min() - Vec3(2, 0, 0)).norm(), 1e-6);
  EXPECT_LT((a.bounds().max() - Vec3(3, 0, 1)).norm(), 1e-6);
  EXPECT_LT((a.face_normals()[0] - Vec3(0, -1, 0)).norm(), 1e-6);
  EXPECT_EQ(load_mesh(kMeshes / "parts.gltf").faces().size(), 12u + 2 + 2 + 2 + 4);
}

TEST(MeshImport, BadFilesAreInputErrors) {
  const auto dir = std::filesystem::temp_directory_path() / "umbra_mesh_import_test";
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "junk.stl") << "this is not a mesh\n";
  std::ofstream(dir / "junk.gltf") << "{\"asset\": {\"version\": \"2.0\"}, \"meshes\": [{}]}";
  EXPECT_THROW(load_mesh(dir / "missing.stl"), InputError);
  EXPECT_TRUE(
      test::throws_input_error([&] { (void)load_mesh(dir / "junk.stl"); }, {.file = (dir / "junk.stl").string()}));
  EXPECT_THROW(load_mesh(dir / "junk.gltf"), InputError);
  std::filesystem::remove_all(dir);
}

// Open meshes: the projection solver takes every face into a polygon union (no closedness
// needed); where its exact per-cell answer is fully lit or fully dark, the ray through the cell
// centre must agree, and the lit fractions differ only by the boundary cells.
TEST(MeshImport, AnOpenMeshGoesThroughTheFaceUnionAndMatchesTheRayTracer) {
  const TriangleMesh open = load_mesh(kMeshes / "open_box.obj");
  ASSERT_FALSE(open.is_closed());
  ContourProjectionSolver projection(scene_with(open));
  EXPECT_EQ(projection.occluder_path(0), OccluderPath::face_union);
  const Illumination exact = projection.solve(oblique_sun());
  EmbreeShadowSolver raytrace(scene_with(open));
  const Illumination rays = raytrace.solve(oblique_sun());
  const auto& e = exact.panels[0].cell_lit_fraction;
  const auto& r = rays.panels[0].cell_lit_fraction;
  ASSERT_EQ(e.size(), r.size());
  int boundary = 0, dark = 0;
  for (size_t i = 0; i < e.size(); ++i) {
    if (e[i] == 0.0 || e[i] == 1.0) {
      EXPECT_EQ(r[i], e[i]) << "cell " << i;
      dark += e[i] == 0.0;
    } else {
      ++boundary;
    }
  }
  EXPECT_GT(dark, 100);
  EXPECT_LE(std::fabs(exact.panels[0].lit_fraction - rays.panels[0].lit_fraction),
            static_cast<double>(boundary) / static_cast<double>(e.size()));
  // The open box (no top) still shadows like the closed one: the Sun sees its walls and bottom.
  const std::vector<double> closed = projected(load_mesh(kMeshes / "box.obj"));
  for (size_t i = 0; i < e.size(); ++i) EXPECT_NEAR(e[i], closed[i], 1e-9) << "cell " << i;
}

const char* const kScenarioHead = R"({"sun": {"model": "fixed", "direction_body": [0, -1, 0]},
  "body": [{"type": "mesh", "name": "model", "file": "parts.gltf", )";

Scenario parse_with(const std::string& mesh_keys, const std::string& tail = "}") {
  return parse_scenario(std::string(kScenarioHead) + mesh_keys + "}]" + tail, "s.json", kMeshes);
}

TEST(PanelsFromMesh, MatchingNodesBecomePanelsAndTheRestIsBody) {
  const Scenario s = parse_with(R"("panels_from_mesh": {"match": "panel*", "cells": [4, 2]})");
  const Spacecraft& sc = s.spacecraft[0].spacecraft;
  ASSERT_EQ(sc.parts.size(), 1u);
  EXPECT_EQ(sc.parts[0].mesh.faces().size(), 12u);  // the bus only
  ASSERT_EQ(sc.panels.size(), 4u);
  const Panel& a = sc.panels[0];
  EXPECT_EQ(a.name, "panel_a");
  EXPECT_NEAR(a.length_m, 1.0, 1e-6);
  EXPECT_NEAR(a.width_m, 1.0, 1e-6);
  EXPECT_LT((a.normal() - Vec3(0, -1, 0)).norm(), 1e-6);  // from the winding, through the node rotation
  EXPECT_EQ(a.cells_u, 4);
  EXPECT_EQ(a.cells_v, 2);
  // Its corners are the quad's corners.
  for (const Vec3& c : a.corners()) {
    EXPECT_NEAR(c.y(), 0.0, 1e-6);
    EXPECT_TRUE(std::fabs(c.x() - 2.0) < 1e-6 || std::fabs(c.x() - 3.0) < 1e-6) << c.transpose();
    EXPECT_TRUE(std::fabs(c.z()) < 1e-6 || std::fabs(c.z() - 1.0) < 1e-6) << c.transpose();
  }
  EXPECT_EQ(sc.panels[1].name, "panel_b");  // "panel b", sanitised
  EXPECT_NEAR(sc.panels[1].area_m2(), 1.0, 1e-6);
  const auto warned = [&](const std::string& what) {
    for (const auto& w : s.warnings)
      if (w.find(what) != std::string::npos) return true;
    return false;
  };
  EXPECT_TRUE(warned("node 'panel b' becomes panel 'panel_b'"));
  EXPECT_TRUE(warned("node 'panel_bent' is not planar"));
  EXPECT_TRUE(warned("node 'panel_l' is not a rectangle: its triangles cover 75 %"));
  EXPECT_FALSE(warned("node 'panel_a'"));
  EXPECT_EQ(s.spacecraft[0].steering.size(), 4u);
}

TEST(PanelsFromMesh, CellsPerMetreRotationAndErrors) {
  const Scenario s = parse_with(R"("scale": 2, "rotation": {"axis": [0, 0, 1], "angle_deg": 90},
      "panels_from_mesh": {"match": "panel_a", "cells_per_m": [10, 5]})");
  const Panel& a = s.spacecraft[0].spacecraft.panels.at(0);
  EXPECT_NEAR(a.length_m, 2.0, 1e-6);
  EXPECT_EQ(a.cells_u, 20);
  EXPECT_EQ(a.cells_v, 10);
  EXPECT_LT((a.normal() - Vec3(1, 0, 0)).norm(), 1e-6);  // -y turned +90 deg about z
  EXPECT_EQ(s.spacecraft[0].spacecraft.parts.at(0).mesh.faces().size(), 12u + 2 + 2 + 4);
  const auto error = [&](const std::string& keys) {
    try {
      parse_with(keys);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(error(R"("panels_from_mesh": {"match": "wing*", "cells": [1, 1]})").find("matches no node"),
            std::string::npos);
  EXPECT_NE(error(R"("panels_from_mesh": {"match": "panel_a"})").find("needs exactly one of"), std::string::npos);
  EXPECT_NE(error(R"("panels_from_mesh": {"match": "panel_a", "cells": [0, 1]})").find("panels_from_mesh.cells[0]"),
            std::string::npos);
  // Without panels_from_mesh and without "panels", there is no panel at all.
  EXPECT_NE(error(R"("scale": 1)").find("panels"), std::string::npos);
}

TEST(PanelsFromMesh, TheGltfExampleScenarioReads) {
  const Scenario s = load_scenario(kExamples / "gltf_spacecraft.json");
  const Spacecraft& sc = s.spacecraft.at(0).spacecraft;
  ASSERT_EQ(sc.panels.size(), 2u);
  EXPECT_EQ(sc.panels[0].name, "panel_wing_left");
  EXPECT_EQ(sc.panels[1].name, "panel_wing_right");
  for (const Panel& p : sc.panels) {
    EXPECT_NEAR(p.area_m2(), 2.0, 1e-6);
    EXPECT_LT((p.normal() - Vec3(0, 0, -1)).norm(), 1e-6);
  }
  EXPECT_TRUE(s.warnings.empty()) << s.warnings.front();
}

// examples/gltf_spacecraft.json with what CAD panels lacked: each wing its own panels_from_mesh
// entry with a 7-cell string, optics on both sides, steering, and the body's optics and an srp block.
nlohmann::json gltf_with_power() {
  nlohmann::json j = nlohmann::json::parse(test::read_file(kExamples / "gltf_spacecraft.json"));
  j["duration_s"] = 1200;
  const nlohmann::json optical = {{"specular", 0.05}, {"diffuse", 0.1}};
  const nlohmann::json electrical = {{"strings", {{"layout", "rows"}, {"cells_per_string", 7}}}};
  nlohmann::json& body = j["body"][0];
  body["optical"] = optical;
  body["panels_from_mesh"] = nlohmann::json::array(
      {{{"match", "panel_wing_left"}, {"cells", {7, 1}}, {"electrical", electrical}, {"optical", optical},
        {"optical_back", optical}},
       {{"match", "panel_wing_r*"}, {"cells", {7, 1}}, {"electrical", electrical}, {"optical", optical},
        {"optical_back", optical}, {"steering", {{"type", "single_axis"}, {"axis", {0, 1, 0}}}}}});
  j["srp"] = {{"center_of_mass_m", {0, 0, 0}}, {"mass_kg", 100}};
  return j;
}

Scenario parse_gltf(const nlohmann::json& j) { return parse_scenario(j.dump(), "gltf.json", kExamples); }

// Collects each step's power and the electrical figures of the run.
struct PowerSink final : StepSink {
  void write(size_t, const StepState& st, const Illumination&) override { steps.push_back(st); }
  std::vector<StepState> steps;
};

TEST(PanelsFromMesh, EachEntryGivesItsPanelsElectricsOpticsAndSteering) {
  const Scenario s = parse_gltf(gltf_with_power());
  const SpacecraftConfig& sc = s.spacecraft.at(0);
  ASSERT_EQ(sc.spacecraft.panels.size(), 2u);
  for (size_t i = 0; i < 2; ++i) {
    const Panel& p = sc.spacecraft.panels[i];
    ASSERT_NE(sc.electrical_of(i), nullptr) << p.name;
    EXPECT_EQ(sc.electrical_of(i)->strings.size(), 1u);
    EXPECT_TRUE(p.optical && p.optical_back) << p.name;
    EXPECT_EQ(p.optical->diffuse, 0.1);
  }
  EXPECT_EQ(sc.steering[0].type, Steering::Type::fixed);
  EXPECT_EQ(sc.steering[1].type, Steering::Type::single_axis);
  EXPECT_TRUE(sc.spacecraft.srp.has_value());
  // The CAD panels now give watts: some step in sunlight has power on both wings.
  PowerSink sink;
  run_simulation(s, [](const Spacecraft& c) { return std::make_unique<ContourProjectionSolver>(c); }, sink);
  bool powered = false;
  for (const StepState& st : sink.steps) {
    ASSERT_EQ(st.power.size(), 2u);
    powered = powered || (st.power[0] && st.power[0]->power_w > 0 && st.power[1] && st.power[1]->power_w > 0);
  }
  EXPECT_TRUE(powered);
}

TEST(PanelsFromMesh, ErrorsNameTheEntryAndTheMeshPanel) {
  // A layout that does not fit the panel's cells: the entry's key and the panel of the file.
  nlohmann::json j = gltf_with_power();
  j["body"][0]["panels_from_mesh"][1]["electrical"]["strings"]["cells_per_string"] = 5;
  EXPECT_TRUE(test::throws_input_error(
      [&] { parse_gltf(j); },
      {.file = "gltf.json",
       .location = "body[0].panels_from_mesh[1].electrical.strings.cells_per_string (panel 'panel_wing_right' of "
                   "gltf_spacecraft.gltf)"}));
  // A hinge along the panel's normal, for the panel it steers.
  j = gltf_with_power();
  j["body"][0]["panels_from_mesh"][1]["steering"]["axis"] = {0, 0, 1};
  EXPECT_TRUE(test::throws_input_error(
      [&] { parse_gltf(j); },
      {.location = "body[0].panels_from_mesh[1].steering.axis (panel 'panel_wing_right' of gltf_spacecraft.gltf)",
       .words = {"normal"}}));
  // SRP without a mesh panel's optics names the entry, not a "panels" key the file lacks.
  j = gltf_with_power();
  j["body"][0]["panels_from_mesh"][0].erase("optical_back");
  EXPECT_TRUE(test::throws_input_error(
      [&] { parse_gltf(j); },
      {.location = "srp",
       .words = {"panel 'panel_wing_left' (body[0].panels_from_mesh[0] (panel 'panel_wing_left' of "
                 "gltf_spacecraft.gltf)) lacks optical_back"}}));
  // A node two entries match, and an entry that matches nothing.
  j = gltf_with_power();
  j["body"][0]["panels_from_mesh"][1]["match"] = "panel_*";
  EXPECT_TRUE(test::throws_input_error([&] { parse_gltf(j); },
                                       {.location = "body[0].panels_from_mesh[1].match",
                                        .words = {"node 'panel_wing_left' matches body[0].panels_from_mesh[0] too"}}));
  j = gltf_with_power();
  j["body"][0]["panels_from_mesh"][1]["match"] = "solar_array*";
  EXPECT_TRUE(test::throws_input_error([&] { parse_gltf(j); },
                                       {.location = "body[0].panels_from_mesh[1].match", .words = {"matches no node"}}));
}

class MeshFileErrors : public ::testing::Test {
 protected:
  std::filesystem::path dir = std::filesystem::temp_directory_path() /
                              ("umbra_meshfile_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
                               ::testing::UnitTest::GetInstance()->current_test_info()->name());
  void SetUp() override { std::filesystem::create_directories(dir); }
  void TearDown() override { std::filesystem::remove_all(dir); }
  std::filesystem::path write(const std::string& name, const std::string& text) {
    const auto p = dir / name;
    std::ofstream(p, std::ios::binary) << text;
    return p;
  }
};

TEST_F(MeshFileErrors, QuadsAreTriangulatedAndScaled) {
  const auto p = write("quad.obj", "# a unit quad\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n");
  const TriangleMesh m = load_mesh(p, 2.0);
  EXPECT_EQ(m.faces().size(), 2u);
  double area = 0;
  for (double a : m.face_areas()) area += a;
  EXPECT_NEAR(area, 4.0, 1e-12);
}

TEST_F(MeshFileErrors, BadFilesAreInputErrors) {
  EXPECT_THROW(load_mesh(dir / "missing.obj"), InputError);
  EXPECT_THROW(load_mesh(write("empty.obj", "")), InputError);
  EXPECT_THROW(load_mesh(write("text.obj", "this is not a mesh\n")), InputError);
  EXPECT_THROW(load_mesh(dir), InputError);  // a folder
  EXPECT_THROW(load_mesh(write("range.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n")), InputError);
}

// Debian's Assimp loops on a PLY whose header never ends: the reader refuses it first.
TEST(MeshFromMemory, APlyWithoutEndHeaderIsRefusedBeforeAssimp) {
  const std::string ply = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n0 0 0\n";
  try {
    (void)load_mesh_parts_from_memory(ply, "ply", "inline.ply");
    FAIL() << "accepted a PLY without end_header";
  } catch (const InputError& e) {
    EXPECT_NE(e.message().find("no end_header"), std::string::npos) << e.what();
  }
}

TEST(MeshFromMemory, ReadsTheSameMeshAsTheFile) {
  const std::filesystem::path file = std::filesystem::path(UMBRA_TEST_DATA_DIR) / "meshes" / "box.glb";
  const std::string bytes = test::read_file(file);
  const auto from_file = load_mesh_parts(file);
  const auto from_memory = load_mesh_parts_from_memory(bytes, "glb", "inline");
  ASSERT_EQ(from_file.size(), from_memory.size());
  for (size_t i = 0; i < from_file.size(); ++i) {
    EXPECT_EQ(from_file[i].name, from_memory[i].name);
    EXPECT_TRUE(test::same_values(from_file[i].mesh.vertices(), from_memory[i].mesh.vertices()));
    EXPECT_TRUE(test::same_values(from_file[i].mesh.faces(), from_memory[i].mesh.faces()));
  }
  EXPECT_THROW(load_mesh_parts_from_memory("", "glb", "inline"), InputError);
  EXPECT_THROW(load_mesh_parts_from_memory("solid nothing\n", "stl", "inline"), InputError);
}

}  // namespace
}  // namespace umbra
