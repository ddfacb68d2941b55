#pragma once
/// \file mesh_io.h
/// Reading and writing triangle meshes: OBJ, OFF, PLY (ASCII and binary), STL (ASCII and binary).
///
/// The format is chosen by the file extension. Polygons are triangulated as fans, faces that
/// repeat a vertex and exact duplicate faces are dropped, and everything that was changed is
/// counted in the ReadReport so that a caller can tell the user. Vertex indices are never
/// renumbered (unreferenced vertices are kept and reported), so per-vertex fields stay aligned.
///
/// OFF, OBJ and PLY are parsed here in double precision (OpenMesh 9's OFF and OBJ readers
/// round coordinates to float; PLY custom properties are only read by OpenMesh from ASCII
/// files). Binary STL, a float format, is read through OpenMesh, which also welds its triangle
/// soup; ASCII STL is parsed here, strictly, and welded by exact position. Text formats refuse
/// non-finite and malformed values naming the line (docs/robustness.md).
/// Output is written to a temporary file in the target folder and renamed into place.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "meshemd/mesh.h"

namespace meshemd {

enum class MeshFormat { OFF, OBJ, PLY, STL };

/// \throw IOError if the extension names no supported format.
MeshFormat format_from_path(const std::string& path);
const char* format_name(MeshFormat format);

/// A named per-vertex scalar field (PLY vertex property).
struct ScalarField {
  std::string name;
  Eigen::VectorXd values;  ///< #V values
};

/// What the reader found and changed.
struct ReadReport {
  std::string format;                 ///< "off", "obj", "ply", "stl"
  bool binary = false;                ///< binary PLY / STL
  int polygons_triangulated = 0;      ///< faces with more than 3 vertices, split into fans
  int degenerate_faces_removed = 0;   ///< faces that repeat a vertex index (or have < 3)
  int duplicate_faces_removed = 0;    ///< faces with the same vertex set as an earlier face
  int unreferenced_vertices = 0;      ///< vertices used by no face (kept, not renumbered)
  int welded_vertices = 0;            ///< STL: corners merged into shared vertices
  std::vector<std::string> warnings;  ///< repairs that changed what the file says, and a file without faces
};

struct MeshFile {
  Mesh mesh;
  std::vector<ScalarField> fields;  ///< PLY per-vertex scalar properties other than x,y,z,colour
  ReadReport report;

  /// \throw InvalidInput if no field has this name (the message lists the fields present).
  const ScalarField& field(const std::string& name) const;
};

/// \throw IOError unless `path` is a regular file (links resolved): missing, a folder, a FIFO
/// (which would block a reader) or a device (/dev/zero never ends) are refused.
void require_regular_file(const std::string& path);

/// Reads a mesh. \throw IOError naming the file and the problem (missing, truncated, bad
/// index, unknown format, ...).
MeshFile read_mesh(const std::string& path);

struct WriteOptions {
  std::vector<ScalarField> fields;  ///< written as PLY double vertex properties (another format refuses them)
  std::string color_field;          ///< PLY: colour vertices by this field (coolwarm, symmetric)
  /// PLY: also write this field as the float vertex property `quality`, the per-vertex scalar
  /// MeshLab shows (Render > Color > Per Vertex Quality), so that other programs see the field.
  std::string quality_field;
  bool binary = true;  ///< PLY and STL: binary (true) or ASCII
};

/// Writes a mesh; 17 significant digits (shortest exact form) in text formats.
/// \throw IOError if the file cannot be written, InvalidInput if a field has the wrong size.
void write_mesh(const std::string& path, const Mesh& mesh, const WriteOptions& options = {});

}  // namespace meshemd
