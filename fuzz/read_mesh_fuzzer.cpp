// Every reader on arbitrary bytes: a mesh or one of the library's errors, never a crash, a
// hang, a sanitizer finding or an allocation beyond what the file can hold.
#include <cmath>
#include <cstdlib>

#include "fuzz_input.h"
#include "meshemd/errors.h"
#include "meshemd/io/mesh_io.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = meshemd::fuzz::input_file(data, size);
  try {
    const meshemd::MeshFile f = meshemd::read_mesh(path);
    // What a reader returns is a valid mesh: finite coordinates, indices in range.
    meshemd::validate_mesh(f.mesh);
    for (const auto& field : f.fields)
      if (field.values.size() != f.mesh.V.rows() || !field.values.allFinite()) std::abort();
  } catch (const meshemd::IOError&) {
  } catch (const meshemd::InvalidInput&) {
  }
  return 0;
}
