#pragma once
// Stand-in for libfranka 0.9.2 include/franka/exception.h.
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "franka/log.h"

namespace franka {

struct Exception : public std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct ModelException : public Exception {
  using Exception::Exception;
};

struct NetworkException : public Exception {
  using Exception::Exception;
};

struct ProtocolException : public Exception {
  using Exception::Exception;
};

struct IncompatibleVersionException : public Exception {
  IncompatibleVersionException(uint16_t server_version, uint16_t library_version) noexcept;
  const uint16_t server_version;
  const uint16_t library_version;
};

struct ControlException : public Exception {
  explicit ControlException(const std::string& what, std::vector<franka::Record> log = {}) noexcept;
  const std::vector<franka::Record> log;
};

struct CommandException : public Exception {
  using Exception::Exception;
};

struct RealtimeException : public Exception {
  using Exception::Exception;
};

struct InvalidOperationException : public Exception {
  using Exception::Exception;
};

}  // namespace franka
