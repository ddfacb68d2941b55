#pragma once
/// \file io/vertex_list.h
/// Vertex index lists as files (feature vertices, regions): one 0-based index per line or
/// separated by spaces, '#' starts a comment.
#include <string>
#include <vector>

namespace meshemd {

/// \throw IOError naming the file and line for anything but non-negative indices.
std::vector<int> read_vertex_list(const std::string& path);
/// Written through a temporary file and a rename.
void write_vertex_list(const std::string& path, const std::vector<int>& vertices);

}  // namespace meshemd
