#pragma once
// Error channel of the psd library for bad user input (style.md rule 9).
//
// Every check on user-supplied parameters throws InvalidInput. `field` names the offending
// parameter with the same spelling as the spec keys of `viaduct profile` (e.g. "dx_m",
// "sigma_mm", "bands/1", "defects/0/length_m") so a front end can turn it into a JSON pointer
// ("/" + field). Programmer errors (broken invariants) are assertions, not exceptions.
#include <cstdio>
#include <stdexcept>
#include <string>

namespace viaduct::psd {

struct InvalidInput : std::invalid_argument {
  std::string field;  // spec key path without leading '/', e.g. "dx_m"
  InvalidInput(std::string field_, const std::string& message)
      : std::invalid_argument(field_ + ": " + message), field(std::move(field_)) {}
};

// A number as the messages print it: 6 significant digits (printf's %g).
inline std::string message_number(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

}  // namespace viaduct::psd
