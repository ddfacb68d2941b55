// write_png: libpng's simplified API into memory (no setjmp of ours, no timestamp chunk, so the
// same image gives the same bytes), then the file through write_file_atomically.
#include <png.h>

#include <cstring>
#include <limits>

#include "meshemd/errors.h"
#include "meshemd/io/atomic_file.h"
#include "meshemd/render/render.h"

namespace meshemd {

void write_png(const std::string& path, const Image& image) {
  if (image.width < 1 || image.height < 1 || image.width > std::numeric_limits<int>::max() / 3 / image.height ||
      image.rgb.size() != static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height) * 3)
    throw InvalidInput(path + ": the image's size (" + std::to_string(image.width) + " x " +
                       std::to_string(image.height) + ") and its " + std::to_string(image.rgb.size()) +
                       " bytes disagree");
  png_image png;
  std::memset(&png, 0, sizeof(png));
  png.version = PNG_IMAGE_VERSION;
  png.width = static_cast<png_uint_32>(image.width);
  png.height = static_cast<png_uint_32>(image.height);
  png.format = PNG_FORMAT_RGB;
  png_alloc_size_t size = 0;
  // The first call measures, the second writes.
  if (!png_image_write_to_memory(&png, nullptr, &size, 0, image.rgb.data(), 0, nullptr) || size == 0) {
    const std::string why = png.message;
    png_image_free(&png);
    throw IOError(path + ": cannot encode the PNG (" + why + ")");
  }
  std::vector<unsigned char> bytes(size);
  if (!png_image_write_to_memory(&png, bytes.data(), &size, 0, image.rgb.data(), 0, nullptr)) {
    const std::string why = png.message;
    png_image_free(&png);
    throw IOError(path + ": cannot encode the PNG (" + why + ")");
  }
  png_image_free(&png);
  write_file_atomically(path, [&](std::ostream& out) {
    out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(size));
  });
}

}  // namespace meshemd
