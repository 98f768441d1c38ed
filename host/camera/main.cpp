// harmoni-camera: the vision build's image tools, run as `harmoni camera ...` (the CLI's
// cmd_camera.cpp execs this binary). A program of its own because reading image files needs
// OpenCV's imgcodecs, which loads ~140 shared libraries (GDAL, HDF5, Poppler ...): `harmoni`,
// which also runs hunter-emu and ctl on the target, stays without them.
//   harmoni camera calibrate IMAGES... -o cam.yaml: the eye-in-hand camera's calibration file
//   (hal/vision/camera_calibration.hpp) from chessboard images.
#include <cstdio>
#include <string>
#include <vector>

#include "hal/posix/cli_args.hpp"
#include "hal/vision/calibrate.hpp"
#include "hal/vision/camera_calibration.hpp"

namespace harmoni::camera {
namespace {

int positive_int(const std::string& flag, const std::string& v, int lo, int hi) {
  std::uint64_t n = 0;
  if (!hal::cli::parse_u64(v, n) || n < static_cast<std::uint64_t>(lo) ||
      n > static_cast<std::uint64_t>(hi)) {
    throw hal::cli::BadValue(flag + " needs a whole number from " + std::to_string(lo) + " to " +
                             std::to_string(hi) + ", got '" + v + "'");
  }
  return static_cast<int>(n);
}

}  // namespace

int run(int argc, char** argv) {
  std::string what, out_path, board = "chessboard";
  std::vector<std::string> images;
  hal::vision::BoardSpec spec;
  CLI::App app{
      "harmoni camera: the eye-in-hand camera's calibration.\n"
      "  harmoni camera calibrate IMAGES... -o cam.yaml [--board chessboard]\n"
      "                 [--cols N --rows N --square-m S]\n",
      "harmoni camera"};
  hal::cli::set_defaults(app);
  app.add_option("what", what, "calibrate")->type_name("calibrate");
  app.add_option("images", images, "images of the board (PNG, JPEG, PGM ...)")
      ->type_name("IMAGES...");
  app.add_option("-o", out_path, "write the OpenCV calibration YAML here")->type_name("FILE");
  app.add_option_function<std::string>(
         "--board",
         [&board](const std::string& b) {
           if (b != "chessboard") {
             throw hal::cli::BadValue(
                 b == "charuco" ? std::string("--board charuco is not implemented yet; print a "
                                              "chessboard (--board chessboard)")
                                : "--board is chessboard, not '" + b + "'");
           }
           board = b;
         },
         "the calibration target (default chessboard)")
      ->type_name("chessboard");
  app.add_option_function<std::string>(
         "--cols", [&spec](const std::string& v) { spec.cols = positive_int("--cols", v, 3, 50); },
         "inner corners per row (default 9)")
      ->type_name("N");
  app.add_option_function<std::string>(
         "--rows", [&spec](const std::string& v) { spec.rows = positive_int("--rows", v, 3, 50); },
         "inner corners per column (default 6)")
      ->type_name("N");
  app.add_option_function<std::string>(
         "--square-m",
         [&spec](const std::string& v) {
           if (!hal::cli::parse_real(v, spec.square_m) || !(spec.square_m > 0) ||
               spec.square_m > 1.0) {
             throw hal::cli::BadValue("--square-m needs a side in metres in (0, 1], got '" + v +
                                      "'");
           }
         },
         "the squares' side in metres (default 0.025)")
      ->type_name("S");
  if (const int rc = hal::cli::parse(app, argc, argv); rc >= 0) return rc;
  if (what != "calibrate") {
    std::fprintf(stderr, "harmoni camera: %s\n",
                 what.empty() ? "give calibrate ('harmoni camera --help')"
                              : ("unknown subcommand '" + what + "' (calibrate)").c_str());
    return 2;
  }
  if (out_path.empty() || images.empty()) {
    std::fprintf(stderr, "harmoni camera calibrate: give the images and -o FILE\n");
    return 2;
  }
  const hal::vision::CalibrationResult r = hal::vision::calibrate_chessboard(images, spec);
  if (!r.ok) {
    std::fprintf(stderr, "harmoni camera calibrate: %s; nothing written\n", r.error.c_str());
    return 2;
  }
  if (std::string e = hal::vision::save_calibration(out_path, r.cam, r.rms_px); !e.empty()) {
    std::fprintf(stderr, "harmoni camera calibrate: %s\n", e.c_str());
    return 1;
  }
  std::printf("%d images, RMS reprojection error %.3f px: fx %.2f fy %.2f cx %.2f cy %.2f -> %s\n",
              r.images, r.rms_px, r.cam.fx_px, r.cam.fy_px, r.cam.cx_px, r.cam.cy_px,
              out_path.c_str());
  return 0;
}

}  // namespace harmoni::camera

// argv[0] is this program; the rest is what followed `harmoni camera`.
int main(int argc, char** argv) { return harmoni::camera::run(argc - 1, argv + 1); }
