#pragma once
// The lidar's serial line: raw 8N1 at an arbitrary baud rate through termios2 (TCSETS2 with
// BOTHER: 128000 is not one of Linux's Bnnn constants), DTR for the X4's motor, input flush.
// Kept apart because <asm/termbits.h> cannot meet glibc's <termios.h> in one file.
#include <cstdint>
#include <string>

namespace harmoni::hal::ydlidar {

// Raw 8N1, no flow control, at `baud` (read back and checked). "" or what failed, in a sentence.
std::string set_raw_baud(int fd, std::uint32_t baud);
// Raises (on) or clears DTR. 0 or the errno (a pseudo-terminal has no modem lines: ENOTTY).
int set_dtr(int fd, bool on);
// Discards unread input.
void flush_input(int fd);
// Raw mode on a pty slave (the emulator's own side), at the same speed.
std::string set_raw_pty(int fd);

}  // namespace harmoni::hal::ydlidar
