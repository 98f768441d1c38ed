#pragma once
// Writing an output file named on a command line without destroying what is at its path.
//
// A regular file (or no file yet) is replaced atomically: the bytes go to a temporary with a
// unique name in the same directory, created with O_EXCL|O_NOFOLLOW (so a symlink planted at the
// temporary's name is never followed), and the temporary is renamed over PATH once complete; a
// failed or interrupted write leaves PATH as it was. A character device or FIFO (/dev/null,
// /dev/stdout on a terminal or pipe, /dev/full) is written in place and stays what it is. A
// symbolic link is written through: to its target, by the same rules (the link stays a link).
// Refused with a sentence: a directory, a block device, a socket, a dangling symbolic link, a
// FIFO nobody reads. Host side only (POSIX, stdio).
#include <cstdio>
#include <string>

namespace harmoni::hal {

class AtomicFile {
 public:
  AtomicFile() = default;
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;
  // Removes the temporary file unless commit() succeeded.
  ~AtomicFile();

  // Opens the temporary beside PATH (or PATH itself for a device or FIFO). Returns an error
  // message or "".
  std::string open(const std::string& path);
  std::FILE* file() const { return f_; }
  // Flushes and closes; renames the temporary over PATH. Returns an error message or "" (on an
  // error the temporary is removed and PATH is as it was).
  std::string commit();
  // True when open() chose to write in place (a device or FIFO).
  bool in_place() const { return in_place_; }

 private:
  std::FILE* f_ = nullptr;
  std::string path_, target_, tmp_;
  bool in_place_ = false;
  bool committed_ = false;
};

// The whole of `data` into `path` through an AtomicFile. Returns an error message or "".
std::string write_file_atomically(const std::string& path, const void* data, std::size_t n);

// For an output that is read while it is written (the firmware log, which `harmoni log download`
// serves during the run): opened in place, truncating a regular file, by the same rules for
// devices, FIFOs, symbolic links and refusals as AtomicFile. Returns an error message or "".
std::string open_output_in_place(const std::string& path, std::FILE*& f);

}  // namespace harmoni::hal

namespace harmoni::hal {

// True when `a` and `b` name the same file: by device and inode when both exist, else by their
// normalised paths (the directory resolved, then the last name). For refusing an output over an
// input or two outputs at one path.
bool same_file(const std::string& a, const std::string& b);

// At a command's exit: flushes and closes stdout; a failed write (a full disk, >/dev/full, a
// closed pipe) is reported as "PROGRAM: writing to standard output failed: ..." and turns exit
// status 0 into 1. Returns the exit status to use.
int check_stdout_at_exit(const char* program, int rc);

}  // namespace harmoni::hal
