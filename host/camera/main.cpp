// harmoni-camera: the vision build's image tools, run as `harmoni camera ...` (the CLI's
// cmd_camera.cpp execs this binary). A program of its own because reading image files needs
// OpenCV's imgcodecs, which loads ~140 shared libraries (GDAL, HDF5, Poppler ...): `harmoni`,
// which also runs hunter-emu and ctl on the target, stays without them.
//   harmoni camera calibrate IMAGES... -o cam.yaml: the eye-in-hand camera's calibration file
//   (hal/vision/camera_calibration.hpp) from images of a chessboard or a ChArUco board.
#include <cstdio>
#include <string>
#include <vector>

#include "hal/posix/cli_args.hpp"
#include "hal/robot/robot_fields.hpp"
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

double metres(const std::string& flag, const std::string& v) {
  double m = 0;
  if (!hal::cli::parse_real(v, m) || !(m > 0) || m > 1.0) {
    throw hal::cli::BadValue(flag + " needs a side in metres in (0, 1], got '" + v + "'");
  }
  return m;
}

// The flags that only mean something together: "" when they do, else what is wrong.
std::string check_board(hal::vision::BoardSpec& spec, bool cols_given, bool rows_given,
                        bool marker_given, bool dictionary_given) {
  using hal::vision::BoardKind;
  if (spec.kind == BoardKind::kChessboard) {
    if (marker_given || dictionary_given) {
      return std::string(marker_given ? "--marker-m" : "--dictionary") +
             " is for --board charuco; a chessboard has no markers (drop it, or give "
             "--board charuco)";
    }
    return "";
  }
  if (!cols_given) spec.cols = 10;
  if (!rows_given) spec.rows = 7;
  if (!marker_given) {
    return "--board charuco needs --marker-m, the printed markers' side in metres (less than "
           "--square-m)";
  }
  return hal::vision::charuco_board_error(spec);
}

}  // namespace

int run(int argc, char** argv) {
  std::string what, out_path;
  std::vector<std::string> images;
  hal::vision::BoardSpec spec;
  bool cols_given = false, rows_given = false, marker_given = false, dictionary_given = false;
  CLI::App app{
      "harmoni camera: the eye-in-hand camera's calibration.\n"
      "  harmoni camera calibrate IMAGES... -o cam.yaml [--board chessboard]\n"
      "                 [--cols N --rows N --square-m S]\n"
      "  harmoni camera calibrate IMAGES... -o cam.yaml --board charuco\n"
      "                 [--cols N --rows N] [--square-m S] --marker-m M [--dictionary NAME]\n"
      "For a chessboard --cols and --rows count inner corners; for a ChArUco board they count\n"
      "squares (a 10x7-square ChArUco board has 9x6 inner corners).\n",
      "harmoni camera"};
  hal::cli::set_defaults(app);
  app.add_option("what", what, "calibrate")->type_name("calibrate");
  app.add_option("images", images, "images of the board (PNG, JPEG, PGM ...)")
      ->type_name("IMAGES...");
  app.add_option("-o", out_path, "write the OpenCV calibration YAML here")->type_name("FILE");
  app.add_option_function<std::string>(
         "--board",
         [&spec](const std::string& b) {
           if (b != "chessboard" && b != "charuco") {
             throw hal::cli::BadValue("--board is chessboard or charuco, not '" + b + "'");
           }
           spec.kind = b == "charuco" ? hal::vision::BoardKind::kCharuco
                                      : hal::vision::BoardKind::kChessboard;
         },
         "the calibration target (default chessboard)")
      ->type_name("chessboard|charuco");
  app.add_option_function<std::string>(
         "--cols",
         [&](const std::string& v) {
           spec.cols = positive_int("--cols", v, 3, 50);
           cols_given = true;
         },
         "chessboard: inner corners per row (default 9); charuco: squares per row (default 10)")
      ->type_name("N");
  app.add_option_function<std::string>(
         "--rows",
         [&](const std::string& v) {
           spec.rows = positive_int("--rows", v, 3, 50);
           rows_given = true;
         },
         "chessboard: inner corners per column (default 6); charuco: squares per column "
         "(default 7)")
      ->type_name("N");
  app.add_option_function<std::string>(
         "--square-m", [&spec](const std::string& v) { spec.square_m = metres("--square-m", v); },
         "the squares' side in metres (default 0.025)")
      ->type_name("S");
  app.add_option_function<std::string>(
         "--marker-m",
         [&](const std::string& v) {
           spec.marker_m = metres("--marker-m", v);
           marker_given = true;
         },
         "charuco only: the markers' side in metres, less than --square-m")
      ->type_name("M");
  app.add_option_function<std::string>(
         "--dictionary",
         [&](const std::string& v) {
           spec.dictionary = hal::aruco_dictionary_index(v);
           if (spec.dictionary < 0) {
             throw hal::cli::BadValue(
                 "--dictionary: '" + v +
                 "' is not an OpenCV predefined ArUco dictionary (DICT_4X4_50 ... DICT_7X7_1000, "
                 "DICT_ARUCO_ORIGINAL, DICT_APRILTAG_16h5 ... DICT_APRILTAG_36h11)");
           }
           dictionary_given = true;
         },
         "charuco only: the markers' dictionary (default DICT_4X4_50, as in the robot file)")
      ->type_name("NAME");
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
  if (const std::string e =
          check_board(spec, cols_given, rows_given, marker_given, dictionary_given);
      !e.empty()) {
    std::fprintf(stderr, "harmoni camera calibrate: %s; nothing written\n", e.c_str());
    return 2;
  }
  const hal::vision::CalibrationResult r = hal::vision::calibrate(images, spec);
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
