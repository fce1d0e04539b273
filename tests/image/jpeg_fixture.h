// Encodes small JPEG fixtures with libjpeg-turbo (the library the reader decodes with), so tests
// make their JPEGs at run time instead of committing them.
#pragma once

// jpeglib.h needs FILE and size_t declared first.
#include <cstdio>
#include <jpeglib.h>

#include <cstdint>
#include <cstdlib>
#include <vector>

namespace xfeat::testing {

// `channels` 1 (grey) or 3 (RGB) interleaved samples, rows packed. libjpeg's default error
// handler exits the process, which is what a broken fixture deserves.
inline std::vector<uint8_t> encode_jpeg(const uint8_t* samples, int width, int height,
                                        int channels, int quality, bool progressive = false) {
  jpeg_compress_struct c;
  jpeg_error_mgr errors;
  c.err = jpeg_std_error(&errors);
  jpeg_create_compress(&c);
  unsigned char* buffer = nullptr;
  unsigned long size = 0;
  jpeg_mem_dest(&c, &buffer, &size);
  c.image_width = static_cast<JDIMENSION>(width);
  c.image_height = static_cast<JDIMENSION>(height);
  c.input_components = channels;
  c.in_color_space = channels == 3 ? JCS_RGB : JCS_GRAYSCALE;
  jpeg_set_defaults(&c);
  jpeg_set_quality(&c, quality, TRUE);
  if (progressive) jpeg_simple_progression(&c);
  jpeg_start_compress(&c, TRUE);
  while (c.next_scanline < c.image_height) {
    JSAMPROW row = const_cast<JSAMPROW>(samples + static_cast<size_t>(c.next_scanline) * width * channels);
    jpeg_write_scanlines(&c, &row, 1);
  }
  jpeg_finish_compress(&c);
  std::vector<uint8_t> jpeg(buffer, buffer + size);
  jpeg_destroy_compress(&c);
  std::free(buffer);
  return jpeg;
}

}  // namespace xfeat::testing
