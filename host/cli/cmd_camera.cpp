// harmoni camera ...: runs harmoni-camera, the vision build's image tools, from the folder this
// binary is in (host/camera/main.cpp says why it is a program of its own). What it prints and
// its exit status are the command's.
#include <limits.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "host/cli/commands.hpp"

namespace harmoni::cli {
namespace {

// The folder of the running executable ("" if /proc cannot say).
std::string own_folder() {
  char buf[PATH_MAX];
  const ssize_t n = readlink("/proc/self/exe", buf, sizeof buf - 1);
  if (n <= 0) return {};
  const std::string path(buf, static_cast<std::size_t>(n));
  const auto slash = path.rfind('/');
  return slash == std::string::npos ? std::string{} : path.substr(0, slash);
}

int cmd_camera(int argc, char** argv) {
  const std::string folder = own_folder();
  const std::string tool = folder.empty() ? std::string{} : folder + "/harmoni-camera";
  if (tool.empty() || access(tool.c_str(), X_OK) != 0) {
    std::fprintf(stderr,
                 "harmoni camera: %s not found: the camera tools come with the vision build "
                 "(OpenCV 4 with aruco: toolchain/dev.sh deps, then configure with "
                 "-DHARMONI_VISION=ON)\n",
                 tool.empty() ? "harmoni-camera" : tool.c_str());
    return 2;
  }
  std::vector<char*> args;
  std::string name = "harmoni-camera";
  args.push_back(name.data());
  for (int i = 0; i < argc; ++i) args.push_back(argv[i]);
  args.push_back(nullptr);
  std::fflush(stdout);
  execv(tool.c_str(), args.data());
  std::fprintf(stderr, "harmoni camera: cannot run %s: %s\n", tool.c_str(), std::strerror(errno));
  return 1;
}

}  // namespace

HARMONI_CLI_COMMAND("camera", cmd_camera, "calibrate the eye-in-hand camera (vision build)");

}  // namespace harmoni::cli
