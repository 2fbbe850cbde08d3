// Scene YAML, version 1 (DESIGN.md §4.1, docs/scene-format.md): what to discretize and how
// to run it. Parsing validates everything that can be checked without building the model
// (keys, units, sizes, names); errors name the file, the key path and the line.
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "core/model.hpp"
#include "io/yaml.hpp"

namespace shard::io {

inline constexpr std::int64_t scene_version = 1;

// world = rotation * local + translation.
struct TransformSpec {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Vec3 translation = Vec3::Zero();
};

// A solid in its local coordinates plus its transform. Which fields are used depends on type.
struct ShapeSpec {
  std::string type;         // box | sphere | cylinder | cone | hollow_box | mesh
  std::string where;        // "file:line: key.path", for messages
  Vec3 min = Vec3::Zero();  // box, hollow_box: corners, m
  Vec3 max = Vec3::Zero();
  double wall = 0;             // hollow_box wall thickness, m
  Vec3 center = Vec3::Zero();  // sphere
  double radius = 0;           // sphere, cylinder, m
  Vec3 start = Vec3::Zero();   // cylinder, cone: centres of the two end faces, m
  Vec3 end = Vec3::Zero();
  double radius_start = 0;  // cone radii at start and end, m
  double radius_end = 0;
  std::filesystem::path file;  // mesh: STL/OFF/OBJ, resolved against the scene's folder
  double file_unit = 1.0;      // mesh: metres per file unit
  TransformSpec transform;
};

// A scene material: a library entry and the keys the scene overrides (parsed by
// materials::resolve, which knows the material keys).
struct MaterialSpec {
  std::string name;
  std::string library;
  yaml::Node node;  // the whole entry, for the overrides and their lines
};

struct BodySpec {
  std::string name;
  std::string where;
  Method method = Method::dem;
  std::string material;  // scene material name
  ShapeSpec shape;
  double spacing = 0;                    // m
  std::string lattice = "fcc";           // fcc | sc (dem, masspoints)
  Vec3 velocity = Vec3::Zero();          // m/s
  std::vector<std::string> joined_with;  // bodies this one is bonded to where they touch or overlap
  int wall_elements = 0;                 // fem hollow_box: elements through each wall (0: from spacing)
};

struct BoundarySpec {
  std::string name;
  std::string where;
  std::optional<std::string> body;  // none: every body
  ShapeSpec region;
  Vec3 velocity = Vec3::Constant(std::numeric_limits<double>::quiet_NaN());  // NaN: free
};

struct TracerSpec {
  std::string name;
  std::string where;
  Vec3 position = Vec3::Zero();
  std::optional<std::string> body;  // none: nearest over every body
};

struct Scene {
  std::filesystem::path file;
  std::string text;  // the YAML as read
  std::string name;
  std::map<std::string, std::string> parameters;  // after command-line overrides
  std::vector<MaterialSpec> materials;
  std::vector<BodySpec> bodies;
  std::vector<BoundarySpec> boundary;
  std::vector<TracerSpec> tracers;
  RunSettings run;
  std::optional<yaml::Node> coupling;  // the `coupling:` key, read by lib/coupling (docs/coupling.md)
};

// `overrides` replace entries of the scene's `parameters:` map (NAME -> text, e.g. from
// `--set resolution=0.5mm`); overriding a parameter the scene does not define is an error.
Scene parse_scene_file(const std::filesystem::path& file, const std::map<std::string, std::string>& overrides = {});
Scene parse_scene_text(const std::string& text, const std::string& file_name,
                       const std::filesystem::path& base_dir = ".",
                       const std::map<std::string, std::string>& overrides = {});

}  // namespace shard::io
