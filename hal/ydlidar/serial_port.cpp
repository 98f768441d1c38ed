#include "hal/ydlidar/serial_port.hpp"

#include <asm/termbits.h>
#include <sys/ioctl.h>

#include <cerrno>
#include <cstring>

namespace harmoni::hal::ydlidar {

std::string set_raw_baud(int fd, std::uint32_t baud) {
  struct termios2 t {};
  if (ioctl(fd, TCGETS2, &t) != 0) {
    return std::string("TCGETS2 failed (") + std::strerror(errno) +
           "): not a terminal, or a kernel without termios2";
  }
  t.c_iflag &= ~static_cast<tcflag_t>(IGNBRK | BRKINT | PARMRK | ISTRIP | INLCR | IGNCR | ICRNL |
                                      IXON | IXOFF | IXANY | INPCK);
  t.c_oflag &= ~static_cast<tcflag_t>(OPOST);
  t.c_lflag &= ~static_cast<tcflag_t>(ECHO | ECHONL | ICANON | ISIG | IEXTEN);
  t.c_cflag &= ~static_cast<tcflag_t>(CSIZE | PARENB | CSTOPB | CRTSCTS | CBAUD);
  t.c_cflag |= static_cast<tcflag_t>(CS8 | CREAD | CLOCAL | BOTHER);
  t.c_cc[VMIN] = 0;
  t.c_cc[VTIME] = 0;
  t.c_ispeed = baud;
  t.c_ospeed = baud;
  if (ioctl(fd, TCSETS2, &t) != 0) {
    return "cannot set " + std::to_string(baud) +
           " baud through termios2 (TCSETS2 with BOTHER: " + std::strerror(errno) +
           "): this serial adapter or kernel takes no arbitrary rates";
  }
  struct termios2 back {};
  if (ioctl(fd, TCGETS2, &back) != 0 || back.c_ospeed != baud) {
    return "the serial port did not keep " + std::to_string(baud) + " baud (reads back " +
           std::to_string(back.c_ospeed) + "): the adapter cannot do the X4's rate";
  }
  return {};
}

int set_dtr(int fd, bool on) {
  int bits = TIOCM_DTR;
  return ioctl(fd, on ? TIOCMBIS : TIOCMBIC, &bits) != 0 ? errno : 0;
}

void flush_input(int fd) { (void)ioctl(fd, TCFLSH, TCIFLUSH); }

std::string set_raw_pty(int fd) { return set_raw_baud(fd, 128000); }

}  // namespace harmoni::hal::ydlidar
