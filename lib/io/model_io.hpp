// The shard file format, version 1 (DESIGN.md §4.2, docs/file-format.md): the header every
// output carries and the complete model that every stage reads and writes.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "core/model.hpp"
#include "io/h5.hpp"

namespace shard::io {

inline constexpr std::int64_t format_version = 1;
inline constexpr const char* tool_version = "0.1.0";

// Who wrote a file and from what.
struct Provenance {
  std::string stage;                             // "model", "impact", "fragments", ...
  std::string tool;                              // "shard-discretize", ...
  std::vector<std::filesystem::path> parents;    // inputs; their SHA-256 are recorded
};

// The command line of the running tool, recorded in every file it writes (root attribute
// `command`), so a result says with which options it was made. Set once by the front end.
void set_command(std::string command);

// Root attributes: format, format_version, stage, tool, tool_version, created_utc, scene,
// parents (one "path sha256" string each), command.
void write_header(h5::File& file, const Provenance& provenance, const std::string& scene_text);
// Checks format and format_version; InputError naming the file otherwise. Returns the stage.
std::string check_header(const h5::File& file);

// Writes every group of the model (empty ones are left out).
void write_model(h5::File& file, const Model& model);
// Reads and validates a complete model: shapes agree, indices in range.
Model read_model(const h5::File& file);

// The effect names the run that wrote the file was made with (/run@effects), or empty if it
// has none (a model no runner has stepped).
std::vector<std::string> recorded_effects(const h5::File& file);

// Opens an existing shard file and checks its header.
h5::File open_shard_file(const std::filesystem::path& path);

}  // namespace shard::io
