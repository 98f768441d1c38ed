#pragma once
// What the vision code needs to know about a camera and the marker it looks for, in plain types
// (no OpenCV here: everything that includes this builds without the vision component).
#include <array>
#include <cstddef>
#include <cstdint>

namespace harmoni::hal::vision {

// Pinhole intrinsics with OpenCV's 5-coefficient distortion (k1 k2 p1 p2 k3).
struct Intrinsics {
  double fx_px = 0.0, fy_px = 0.0, cx_px = 0.0, cy_px = 0.0;
  std::array<double, 5> distortion{};
  int width_px = 0, height_px = 0;
};

// The marker: an OpenCV predefined dictionary (its PREDEFINED_DICTIONARY_NAME value, 0..20), the
// id the robot expects and the printed side length of the black square.
struct MarkerSpec {
  int dictionary = 0;
  int id = 0;
  double size_m = 0.0;
};

enum class PixelFormat : std::uint8_t { kGrey8, kBgr8 };

// An image somebody else owns: `bytes` is what was actually delivered (a truncated frame has
// fewer than width * height * channels).
struct ImageView {
  const std::uint8_t* data = nullptr;
  std::size_t bytes = 0;
  int width_px = 0, height_px = 0;
  PixelFormat format = PixelFormat::kGrey8;
};

}  // namespace harmoni::hal::vision
