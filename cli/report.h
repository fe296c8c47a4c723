#pragma once
// Census and validation as JSON and as human text, shared by the commands.

#include <string>

#include "io/json/json_writer.h"
#include "io/mesh/mesh_io.h"
#include "kernel/exact/census.h"
#include "kernel/mesh/validation.h"

namespace vsdm::cli {

/// The "census" object: integer fields positive, zero, negative, the
/// offender ids (up to max_ids each, with *_truncated flags), mirrored, and
/// the smallest |volume| (binary64, information only).
void write_census_json(JsonWriter& j, const Census& c, std::size_t max_ids);
/// The "validation" object (valid, issues) and the "topology" object.
void write_validation_json(JsonWriter& j, const MeshValidation& v);
void write_topology_json(JsonWriter& j, const MeshValidation& v);

/// The SHA-256 of every file read, space-separated (two for a TetGen pair).
std::string digest_of(const ReadInfo& info);
/// Reads a mesh with the SHA-256 of its files (digest_of) and its format
/// ("MEDIT 2"); ParseError as read_mesh.
TetMesh read_mesh_with_digest(const std::string& path, std::string& digest, std::string* format = nullptr);
/// printf of one double ("%.1f s"), for report lines.
std::string fmt(const char* format, double x);

/// Human summary lines (each starting with two spaces), for the terminal.
std::string census_text(const Census& c, std::size_t max_ids);
std::string validation_text(const MeshValidation& v);

}  // namespace vsdm::cli
