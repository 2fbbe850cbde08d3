// Scene YAML v1: every validation path names the file, the key path and the line.
#include <gtest/gtest.h>

#include <string>

#include "core/error.hpp"
#include "io/scene.hpp"

using namespace shard;

namespace {

const std::string good = R"(version: 1
name: t
parameters:
  res: 0.5 mm
materials:
  al: {library: Al6061-T6}
bodies:
  - name: plate
    material: al
    shape: {type: box, min: [0, 0, 0], max: [10 mm, 10 mm, 2 mm]}
    spacing: $res
    velocity: [0, 0, -1 km/s]
)";

// Parses `text` expecting an InputError whose message holds every fragment.
void expect_error(const std::string& text, const std::vector<std::string>& fragments) {
  try {
    (void)io::parse_scene_text(text, "scene.yaml", SHARD_SOURCE_DIR);
    ADD_FAILURE() << "no error for:\n" << text;
  } catch (const InputError& e) {
    const std::string message = e.what();
    for (const auto& f : fragments)
      EXPECT_NE(message.find(f), std::string::npos) << "'" << f << "' not in: " << message;
  }
}

std::string replace(std::string text, const std::string& from, const std::string& to) {
  const auto pos = text.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  return text.replace(pos, from.size(), to);
}

}  // namespace

TEST(Scene, ParsesQuantitiesParametersAndDefaults) {
  const auto s = io::parse_scene_text(good, "scene.yaml");
  ASSERT_EQ(s.bodies.size(), 1u);
  const auto& b = s.bodies[0];
  EXPECT_DOUBLE_EQ(b.spacing, 0.5e-3);  // "$res" -> "0.5 mm"
  EXPECT_DOUBLE_EQ(b.shape.max.x(), 10e-3);
  EXPECT_DOUBLE_EQ(b.velocity.z(), -1000.0);
  EXPECT_EQ(b.lattice, "fcc");
  EXPECT_EQ(b.method, Method::dem);
  EXPECT_DOUBLE_EQ(s.run.dt_safety, 0.5);
  EXPECT_TRUE(s.run.effects.empty());  // auto
}

TEST(Scene, CommandLineOverridesAParameter) {
  const auto s = io::parse_scene_text(good, "scene.yaml", ".", {{"res", "0.25mm"}});
  EXPECT_DOUBLE_EQ(s.bodies[0].spacing, 0.25e-3);
  EXPECT_THROW((void)io::parse_scene_text(good, "scene.yaml", ".", {{"nope", "1"}}), InputError);
}

TEST(Scene, TransformRotatesThenTranslates) {
  auto text = replace(good, "max: [10 mm, 10 mm, 2 mm]}",
                      "max: [10 mm, 10 mm, 2 mm], transform: {rotation: {axis: [0, 0, 1], angle: 90 deg}, "
                      "translation: [1 m, 0, 0]}}");
  const auto s = io::parse_scene_text(text, "scene.yaml");
  const Vec3 x = s.bodies[0].shape.transform.rotation * Vec3::UnitX();
  EXPECT_NEAR(x.y(), 1.0, 1e-15);  // x -> y under +90 deg about z
  EXPECT_DOUBLE_EQ(s.bodies[0].shape.transform.translation.x(), 1.0);
}

TEST(Scene, BoundaryNullComponentsAreFree) {
  auto text =
      good + "boundary:\n  - {region: {type: box, min: [0, 0, 0], max: [1 mm, 1 mm, 1 mm]}, velocity: [null, 0, ~]}\n";
  const auto s = io::parse_scene_text(text, "scene.yaml");
  ASSERT_EQ(s.boundary.size(), 1u);
  EXPECT_TRUE(std::isnan(s.boundary[0].velocity.x()));
  EXPECT_EQ(s.boundary[0].velocity.y(), 0.0);
  EXPECT_TRUE(std::isnan(s.boundary[0].velocity.z()));
  EXPECT_EQ(s.boundary[0].name, "boundary_0");
}

TEST(Scene, MalformedYamlNamesLineAndColumn) {
  expect_error("version: 1\nbodies: [\n", {"scene.yaml:", "malformed YAML"});
}

TEST(Scene, UnknownTopLevelKey) { expect_error(good + "colour: red\n", {"scene.yaml:13", "colour", "unknown key"}); }

TEST(Scene, UnknownBodyKeyNamesItsPath) {
  expect_error(replace(good, "    spacing: $res\n", "    spacing: $res\n    density: 3\n"),
               {"scene.yaml:12", "bodies[0].density", "unknown key"});
}

TEST(Scene, UnknownShapeKey) {
  expect_error(replace(good, "max: [10 mm, 10 mm, 2 mm]}", "max: [10 mm, 10 mm, 2 mm], radius: 1}"),
               {"bodies[0].shape.radius", "unknown key"});
}

TEST(Scene, WrongVersion) {
  expect_error(replace(good, "version: 1", "version: 2"), {"scene.yaml:1", "version", "unsupported"});
}

TEST(Scene, MissingRequiredKeys) {
  expect_error(replace(good, "    material: al\n", ""), {"bodies[0]", "missing required key 'material'"});
  expect_error(replace(good, "    spacing: $res\n", ""), {"bodies[0]", "'spacing'"});
  expect_error("version: 1\nmaterials: {al: {library: x}}\n", {"'bodies'"});
}

TEST(Scene, WrongUnitNamesTheKeyAndDimension) {
  expect_error(replace(good, "spacing: $res", "spacing: 5 m/s"), {"scene.yaml:11", "bodies[0].spacing", "expected m"});
  expect_error(replace(good, "-1 km/s", "-1 km"), {"bodies[0].velocity[2]"});
  expect_error(replace(good, "spacing: $res", "spacing: 5 furlong"), {"bodies[0].spacing", "unknown unit"});
}

TEST(Scene, ZeroAndNegativeSizes) {
  expect_error(replace(good, "spacing: $res", "spacing: 0"), {"bodies[0].spacing", "positive"});
  expect_error(replace(good, "spacing: $res", "spacing: -1 mm"), {"bodies[0].spacing", "positive"});
  expect_error(replace(good, "max: [10 mm, 10 mm, 2 mm]", "max: [10 mm, 0, 2 mm]"), {"bodies[0].shape.max", "along y"});
  expect_error(replace(good, "{type: box, min: [0, 0, 0], max: [10 mm, 10 mm, 2 mm]}",
                       "{type: sphere, center: [0, 0, 0], radius: -3 mm}"),
               {"bodies[0].shape.radius", "positive"});
  expect_error(replace(good, "{type: box, min: [0, 0, 0], max: [10 mm, 10 mm, 2 mm]}",
                       "{type: cylinder, start: [0, 0, 0], end: [0, 0, 0], radius: 1 mm}"),
               {"bodies[0].shape.end", "zero length"});
  expect_error(replace(good, "{type: box, min: [0, 0, 0], max: [10 mm, 10 mm, 2 mm]}",
                       "{type: cone, start: [0, 0, 0], end: [0, 0, 1], radius_start: 0, radius_end: 0}"),
               {"bodies[0].shape", "radii"});
  expect_error(replace(good, "{type: box, min: [0, 0, 0], max: [10 mm, 10 mm, 2 mm]}",
                       "{type: hollow_box, min: [0, 0, 0], max: [10 mm, 10 mm, 2 mm], wall: 1 mm}"),
               {"bodies[0].shape.wall", "twice the wall"});
}

TEST(Scene, UnknownNames) {
  expect_error(replace(good, "material: al", "material: steel"), {"bodies[0].material", "unknown material 'steel'"});
  expect_error(replace(good, "type: box", "type: torus"), {"bodies[0].shape.type", "torus"});
  expect_error(replace(good, "    spacing: $res\n", "    spacing: $res\n    method: sph\n"),
               {"bodies[0].method", "sph"});
  expect_error(replace(good, "    spacing: $res\n", "    spacing: $res\n    lattice: hcp\n"),
               {"bodies[0].lattice", "hcp"});
  expect_error(replace(good, "spacing: $res", "spacing: $resolution"),
               {"bodies[0].spacing", "unknown parameter '$resolution'"});
  expect_error(replace(good, "    spacing: $res\n", "    spacing: $res\n    joined_with: wall\n"),
               {"bodies[0].joined_with", "unknown body 'wall'"});
  expect_error(good + "tracers:\n  - {name: p, position: [0, 0, 0], body: nobody}\n", {"tracers[0].body", "nobody"});
  expect_error(
      good + "boundary:\n  - {body: nobody, region: {type: box, min: [0,0,0], max: [1,1,1]}, velocity: [0,0,0]}\n",
      {"boundary[0].body", "nobody"});
}

TEST(Scene, DuplicateAndBadNames) {
  const std::string second =
      "  - name: plate\n    material: al\n    shape: {type: sphere, center: [0, 0, 1], radius: 1 mm}\n    spacing: 0.1 "
      "mm\n";
  expect_error(good + second, {"body name 'plate' is used twice"});
  expect_error(replace(good, "name: plate", "name: a/b"), {"bodies[0].name", "may only contain"});
  // '.' and '..' are the current and parent group of HDF5 and of file systems.
  expect_error(replace(good, "name: plate", "name: ."), {"bodies[0].name", "needs a letter or a digit"});
  expect_error(replace(good, "name: plate", "name: '..'"), {"bodies[0].name", "needs a letter or a digit"});
  expect_error(good + "tracers:\n  - {name: ., position: [0, 0, 0]}\n", {"tracers[0].name", "needs a letter"});
}

TEST(Scene, NullOnlyForBoundaryVelocities) {
  expect_error(replace(good, "velocity: [0, 0, -1 km/s]", "velocity: [0, null, 0]"), {"bodies[0].velocity[1]", "null"});
  expect_error(replace(good, "velocity: [0, 0, -1 km/s]", "velocity: [0, 0]"), {"bodies[0].velocity", "three values"});
}

TEST(Scene, RunAndEffects) {
  const auto s = io::parse_scene_text(
      good + "effects: [bonds, contact]\nrun: {t_end: 20 us, dt: 1 ns, output_every: 1 us}\n", "scene.yaml");
  EXPECT_EQ(s.run.effects.size(), 2u);
  EXPECT_DOUBLE_EQ(s.run.t_end, 20e-6);
  EXPECT_DOUBLE_EQ(*s.run.dt, 1e-9);
  expect_error(good + "run: {dt_safety: 1.5}\n", {"run.dt_safety", "(0, 1]"});
  expect_error(good + "run: {t_end: 5 mm}\n", {"run.t_end", "expected s"});
  expect_error(good + "effects: all\n", {"effects", "'auto'"});
  // The inferred set adjusted: additions and removals kept for select_effects.
  const auto adjusted =
      io::parse_scene_text(good + "effects: {auto: true, add: [gravity], remove: [contact]}\n", "scene.yaml");
  EXPECT_TRUE(adjusted.run.effects.empty());
  EXPECT_EQ(adjusted.run.effects_add, std::vector<std::string>{"gravity"});
  EXPECT_EQ(adjusted.run.effects_remove, std::vector<std::string>{"contact"});
  expect_error(good + "effects: {auto: false, add: [gravity]}\n", {"effects.auto", "must be true"});
  expect_error(good + "effects: {auto: true, keep: [gravity]}\n", {"effects", "keep"});
  // The debris-wall contact's damping ratio: 1 (critical) unless the scene sets it, never negative.
  EXPECT_DOUBLE_EQ(s.run.masspoint_damping, 1.0);
  EXPECT_DOUBLE_EQ(io::parse_scene_text(good + "run: {masspoint_damping: 0}\n", "scene.yaml").run.masspoint_damping, 0.0);
  expect_error(good + "run: {masspoint_damping: -0.5}\n", {"run.masspoint_damping", "negative"});
  // The impact heat's share: none unless set, the shock partition (no value) or a share in [0, 1].
  EXPECT_EQ(s.run.impact_heating, 0.0);
  EXPECT_FALSE(
      io::parse_scene_text(good + "run: {impact_heating: shock_partition}\n", "scene.yaml").run.impact_heating);
  EXPECT_DOUBLE_EQ(*io::parse_scene_text(good + "run: {impact_heating: 0.25}\n", "scene.yaml").run.impact_heating,
                   0.25);
  expect_error(good + "run: {impact_heating: 1.5}\n", {"run.impact_heating", "[0, 1]"});
}

TEST(Scene, MeshFilesAreResolvedAndChecked) {
  auto text = replace(good, "{type: box, min: [0, 0, 0], max: [10 mm, 10 mm, 2 mm]}",
                      "{type: mesh, file: tests/data/cube.off, unit: 1 cm}");
  const auto s = io::parse_scene_text(text, "scene.yaml", SHARD_SOURCE_DIR);
  EXPECT_DOUBLE_EQ(s.bodies[0].shape.file_unit, 0.01);
  expect_error(replace(text, "cube.off", "missing.off"), {"bodies[0].shape.file", "no such file"});
  expect_error(replace(text, "tests/data/cube.off", "data/materials.yaml"),
               {"bodies[0].shape.file", ".stl, .off or .obj"});
}

TEST(Scene, MissingSceneFile) { EXPECT_THROW((void)io::parse_scene_file("/nonexistent/scene.yaml"), InputError); }
