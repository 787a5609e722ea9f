#include <iostream>
#include <regex>

#include "commands.hpp"
#include "input/json_input.hpp"
#include "output_files.hpp"

namespace viaduct::cli {

// The model builders name what they reject as a dotted path ("bridge.rayleigh_modes",
// "bridge.supports[2].x_m", "track.end_transition_m", "vehicle \"name\": …"): the MODEL.json pointer of
// that key, so that every exit-2 message of simulate and modes names one (issue 18). "" when none fits.
std::string pointer_of_builder_message(const std::string& m) {
  static const std::regex path(R"(^(bridge|track)\.([A-Za-z0-9_]+)(\[(\d+)\])?(\.([A-Za-z0-9_]+))?)");
  std::smatch mm;
  if (std::regex_search(m, mm, path)) {
    std::string p = "/" + mm[1].str() + "/" + mm[2].str();
    if (mm[4].matched) p += "/" + mm[4].str();
    if (mm[6].matched) p += "/" + mm[6].str();
    return p;
  }
  if (m.rfind("vehicle \"", 0) == 0) return "/train";
  if (m.rfind("bridge:", 0) == 0) return "/bridge";
  if (m.rfind("track:", 0) == 0) return "/track";
  return "";
}

int& command_exit_status() {
  static int status = exit_ok;
  return status;
}

void run_guarded(const std::function<int()>& body) {
  try {
    command_exit_status() = body();
  } catch (const InputError& e) {
    std::cerr << "viaduct: input error at " << (e.pointer().empty() ? "/" : e.pointer()) << ": "
              << std::string(e.what()).substr(e.pointer().size() + 2) << "\n";
    command_exit_status() = exit_bad_input;
  } catch (const std::invalid_argument& e) {
    const std::string ptr = pointer_of_builder_message(e.what());
    if (ptr.empty()) std::cerr << "viaduct: input error: " << e.what() << "\n";
    else std::cerr << "viaduct: input error at " << ptr << ": " << e.what() << "\n";
    command_exit_status() = exit_bad_input;
  } catch (const std::exception& e) {
    std::cerr << "viaduct: run failed: " << e.what() << "\n";
    command_exit_status() = exit_run_failed;
  }
}

}  // namespace viaduct::cli
