#pragma once
// MJPG frames to grey with libjpeg (libjpeg62-turbo): decoded straight to one channel
// (JCS_GRAYSCALE), so V4L2 capture needs neither OpenCV's imgcodecs (~140 shared libraries that
// stalled the 1 kHz executive while they loaded) nor a colour conversion.
//
// libjpeg reports a fatal error through error_exit, which by default prints and calls exit().
// Here error_exit formats the message and longjmps back to the setjmp in the decoding function;
// that function and everything longjmp unwinds (libjpeg's C frames and our callback) hold no C++
// objects with destructors, and the decoder state lives in the caller's frame, so nothing is
// skipped and no value modified after setjmp is read afterwards. Corrupt-data warnings (a
// truncated frame: libjpeg pads it with grey and warns) make the frame an error too.
//
// UVC cameras often send MJPG without Huffman tables (DHT); libjpeg-turbo fills in the standard
// ones, as the MJPG convention expects.
#include <cstddef>
#include <cstdint>
#include <string>

namespace harmoni::hal::vision {

// Decodes the JPEG in data[0, bytes) into out (width_px * height_px grey bytes, row-major).
// "" or one sentence saying why the frame is not a width_px x height_px JPEG; out is then
// unspecified.
std::string decode_jpeg_grey(const std::uint8_t* data, std::size_t bytes, int width_px,
                             int height_px, std::uint8_t* out);

}  // namespace harmoni::hal::vision
