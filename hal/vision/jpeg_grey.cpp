#include "hal/vision/jpeg_grey.hpp"

#include <csetjmp>
#include <cstdio>
#include <cstring>
// jpeglib.h needs size_t and FILE declared before it.
#include <jpeglib.h>

namespace harmoni::hal::vision {
namespace {

// libjpeg's error manager first (libjpeg hands callbacks a pointer to it), then ours.
struct ErrorManager {
  jpeg_error_mgr pub;
  std::jmp_buf jump;
  char message[JMSG_LENGTH_MAX];
};

struct Decoder {
  jpeg_decompress_struct cinfo{};
  ErrorManager err{};
  unsigned got_width = 0, got_height = 0, got_components = 0;
};

enum DecodeResult : int { kOk, kFatal, kWrongSize, kNotGrey, kCorrupt };

void on_error_exit(j_common_ptr c) {
  auto* e = reinterpret_cast<ErrorManager*>(c->err);
  (*c->err->format_message)(c, e->message);
  std::longjmp(e->jump, 1);
}

// Warnings (level -1) are counted and the first kept; trace messages are dropped: nothing goes
// to stderr.
void on_emit_message(j_common_ptr c, int level) {
  if (level >= 0) return;
  auto* e = reinterpret_cast<ErrorManager*>(c->err);
  if (c->err->num_warnings == 0) (*c->err->format_message)(c, e->message);
  ++c->err->num_warnings;
}

// No C++ object with a destructor lives in this frame, and it reads nothing of its own after a
// longjmp: the state is in *d, owned by the caller.
int decode(Decoder* d, const std::uint8_t* data, std::size_t bytes, int width_px, int height_px,
           std::uint8_t* out) {
  std::memset(&d->cinfo, 0, sizeof d->cinfo);
  d->cinfo.err = jpeg_std_error(&d->err.pub);
  d->err.pub.error_exit = on_error_exit;
  d->err.pub.emit_message = on_emit_message;
  d->err.message[0] = '\0';
  if (setjmp(d->err.jump) != 0) {
    jpeg_destroy_decompress(&d->cinfo);  // safe on a half-made one: it checks cinfo.mem
    return kFatal;
  }
  jpeg_create_decompress(&d->cinfo);
  jpeg_mem_src(&d->cinfo, data, static_cast<unsigned long>(bytes));
  (void)jpeg_read_header(&d->cinfo, TRUE);
  d->got_width = d->cinfo.image_width;
  d->got_height = d->cinfo.image_height;
  if (d->cinfo.image_width != static_cast<unsigned>(width_px) ||
      d->cinfo.image_height != static_cast<unsigned>(height_px)) {
    jpeg_destroy_decompress(&d->cinfo);
    return kWrongSize;
  }
  d->cinfo.out_color_space = JCS_GRAYSCALE;
  (void)jpeg_start_decompress(&d->cinfo);
  d->got_components = static_cast<unsigned>(d->cinfo.output_components);
  if (d->cinfo.output_components != 1) {
    jpeg_destroy_decompress(&d->cinfo);
    return kNotGrey;
  }
  while (d->cinfo.output_scanline < d->cinfo.output_height) {
    JSAMPROW row = out + static_cast<std::size_t>(d->cinfo.output_scanline) *
                             static_cast<std::size_t>(width_px);
    (void)jpeg_read_scanlines(&d->cinfo, &row, 1);
  }
  (void)jpeg_finish_decompress(&d->cinfo);
  const bool corrupt = d->err.pub.num_warnings > 0;
  jpeg_destroy_decompress(&d->cinfo);
  return corrupt ? kCorrupt : kOk;
}

}  // namespace

std::string decode_jpeg_grey(const std::uint8_t* data, std::size_t bytes, int width_px,
                             int height_px, std::uint8_t* out) {
  if (data == nullptr || bytes == 0) return "an empty MJPG frame (no JPEG data)";
  if (width_px <= 0 || height_px <= 0 || out == nullptr) return "no image to decode the MJPG into";
  Decoder d;
  switch (decode(&d, data, bytes, width_px, height_px, out)) {
    case kOk:
      return {};
    case kFatal:
      return std::string("an MJPG frame that does not decode (libjpeg: ") + d.err.message + ")";
    case kWrongSize:
      return "an MJPG frame of " + std::to_string(d.got_width) + "x" +
             std::to_string(d.got_height) + ", not " + std::to_string(width_px) + "x" +
             std::to_string(height_px);
    case kNotGrey:
      return "an MJPG frame libjpeg cannot give as grey (" + std::to_string(d.got_components) +
             " components)";
    default:
      return std::string("a damaged MJPG frame (libjpeg: ") + d.err.message + ")";
  }
}

}  // namespace harmoni::hal::vision
