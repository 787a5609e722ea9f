#include "model_file/model_json.hpp"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "input/json_file.hpp"
#include "input/json_input.hpp"

// An irregularity CSV read strictly (header x_m,z_m, two finite numbers per row, a uniform grid).
namespace viaduct {

IrregularityCsv read_irregularity_csv(const std::string& path, const std::string& pointer) {
  std::string text;
  try {
    text = read_input_file(path, max_csv_file_bytes, "a CSV file");
  } catch (const InputError& e) {
    throw InputError(pointer, std::string(e.what()).substr(2));
  }
  return parse_irregularity_csv(text, path, pointer);
}

IrregularityCsv parse_irregularity_csv(const std::string& text, const std::string& path, const std::string& pointer) {
  std::istringstream in(text);
  std::string line;
  std::getline(in, line);
  if (!line.empty() && line.back() == '\r') line.pop_back();
  if (line != "x_m,z_m")
    throw InputError(pointer, "\"" + path + "\" starts with \"" + line.substr(0, 40) + "\", expected the header x_m,z_m");
  IrregularityCsv out;
  std::vector<double> x;
  int row = 1;
  // One field: a whole finite number, nothing before or after it.
  auto field = [&](const std::string& f, int r, const char* name) {
    char* end = nullptr;
    const double v = std::strtod(f.c_str(), &end);
    if (f.empty() || end != f.c_str() + f.size() || !std::isfinite(v))
      throw InputError(pointer, "\"" + path + "\" line " + std::to_string(r) + ": found \"" + f.substr(0, 40) + "\" as " + name +
                                    ", expected a finite number");
    return v;
  };
  while (std::getline(in, line)) {
    ++row;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    const auto comma = line.find(',');
    if (comma == std::string::npos || line.find(',', comma + 1) != std::string::npos)
      throw InputError(pointer, "\"" + path + "\" line " + std::to_string(row) + ": found \"" + line.substr(0, 40) +
                                    "\", expected exactly two columns x_m,z_m");
    x.push_back(field(line.substr(0, comma), row, "x_m"));
    out.z_m.push_back(field(line.substr(comma + 1), row, "z_m"));
    // A rail profile: positions within ±max_profile_x_m, heights within ±max_profile_z_m (a grid of
    // ±1e308 gave an infinite step that passed the uniformity test).
    if (std::abs(x.back()) > max_profile_x_m || std::abs(out.z_m.back()) > max_profile_z_m)
      throw InputError(pointer, "\"" + path + "\" line " + std::to_string(row) + ": found x_m = " + format_number(x.back()) +
                                    ", z_m = " + format_number(out.z_m.back()) +
                                    ", expected |x_m| <= " + format_number(max_profile_x_m) +
                                    " m and |z_m| <= " + format_number(max_profile_z_m) + " m (metres)");
  }
  if (x.size() < 4)
    throw InputError(pointer, "\"" + path + "\" has " + std::to_string(x.size()) + " samples, expected at least 4");
  const double dx = (x.back() - x.front()) / static_cast<double>(x.size() - 1);
  if (!(dx > 0)) throw InputError(pointer, "\"" + path + "\": x_m must increase");
  for (std::size_t i = 0; i < x.size(); ++i)
    if (std::abs(x[i] - (x.front() + static_cast<double>(i) * dx)) > 1e-6 * dx)
      throw InputError(pointer, "\"" + path + "\" line " + std::to_string(i + 2) + ": x_m = " + format_number(x[i]) +
                                    ", expected a uniform grid (step " + format_number(dx) + " m)");
  out.x0_m = x.front();
  out.dx_m = dx;
  return out;
}

}  // namespace viaduct
