#pragma once
// `harmoni log report`: one self-contained HTML page of SVG plots and tables from a log.
#include <string>

namespace harmoni::cli {

// Writes the page; returns the exit status (0, 1 damaged log or write error, 2 bad input).
int log_report(const std::string& path, const std::string& out);

}  // namespace harmoni::cli
