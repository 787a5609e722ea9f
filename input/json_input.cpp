#include "input/json_input.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace viaduct {

std::string format_number(double v, int significant_digits) {
  std::ostringstream s;
  s.precision(significant_digits);
  s << v;
  return s.str();
}

void JsonObject::read_numbers(std::initializer_list<NumberField> fields, std::vector<std::string>& allowed) const {
  for (const NumberField& f : fields) {
    allowed.emplace_back(f.key);
    if (has(f.key)) *f.value = number(f.key, f.rule, f.unit);
  }
}

std::string json_pointer_append(const std::string& parent, const std::string& key) {
  std::string k;
  for (char c : key) {
    if (c == '~') k += "~0";
    else if (c == '/') k += "~1";
    else k += c;
  }
  return parent + "/" + k;
}

std::string json_pointer_append(const std::string& parent, std::size_t index) { return parent + "/" + std::to_string(index); }

std::string describe_json(const nlohmann::json& j) {
  if (j.is_object()) return "an object";
  if (j.is_array()) return "an array of " + std::to_string(j.size());
  // nlohmann dumps a non-finite number (1e999 parses to infinity) as null, which would mislead.
  if (j.is_number_float() && !std::isfinite(j.get<double>())) return format_number(j.get<double>());
  std::string s = j.dump();
  if (s.size() > 60) s = s.substr(0, 57) + "...";
  return s;
}

double checked_number(const nlohmann::json& j, const std::string& pointer, NumberRule rule, const std::string& unit) {
  const std::string u = unit.empty() ? "" : " (" + unit + ")";
  if (!j.is_number()) throw InputError(pointer, "found " + describe_json(j) + ", expected a number" + u);
  const double v = j.get<double>();
  if (!std::isfinite(v)) throw InputError(pointer, "found " + describe_json(j) + ", expected a finite number" + u);
  if (rule == NumberRule::positive && !(v > 0))
    throw InputError(pointer, "found " + describe_json(j) + ", expected a number > 0" + u);
  if (rule == NumberRule::non_negative && !(v >= 0))
    throw InputError(pointer, "found " + describe_json(j) + ", expected a number >= 0" + u);
  return v;
}

JsonObject::JsonObject(const nlohmann::json& j, std::string pointer) : j_(j), pointer_(std::move(pointer)) {
  if (!j.is_object()) throw InputError(pointer_.empty() ? "/" : pointer_, "found " + describe_json(j) + ", expected an object");
}

bool JsonObject::has(const std::string& key) const { return j_.contains(key); }

bool JsonObject::is_null(const std::string& key) const { return j_.contains(key) && j_.at(key).is_null(); }

const nlohmann::json& JsonObject::at(const std::string& key) const {
  auto it = j_.find(key);
  if (it == j_.end()) throw InputError(pointer(key), "missing, expected a value here");
  read_.insert(key);
  return *it;
}

double JsonObject::number(const std::string& key, NumberRule rule, const std::string& unit) const {
  return checked_number(at(key), pointer(key), rule, unit);
}

double JsonObject::number_or(const std::string& key, double fallback, NumberRule rule, const std::string& unit) const {
  return has(key) ? number(key, rule, unit) : fallback;
}

int JsonObject::integer_or(const std::string& key, int fallback, int min_value) const {
  if (!has(key)) return fallback;
  const auto& j = at(key);
  if (!j.is_number_integer() || j.get<long long>() < min_value || j.get<long long>() > 1000000000LL)
    throw InputError(pointer(key), "found " + describe_json(j) + ", expected a whole number >= " + std::to_string(min_value));
  return j.get<int>();
}

std::uint64_t JsonObject::unsigned_integer(const std::string& key) const {
  const auto& j = at(key);
  // Parsed text holds a non-negative whole number as unsigned (to 2⁶⁴ − 1); a json built in C++ may hold it
  // signed.
  if (!j.is_number_unsigned() && !(j.is_number_integer() && j.get<long long>() >= 0))
    throw InputError(pointer(key), "found " + describe_json(j) + ", expected a non-negative integer");
  return j.get<std::uint64_t>();
}

bool JsonObject::boolean_or(const std::string& key, bool fallback) const {
  if (!has(key)) return fallback;
  const auto& j = at(key);
  if (!j.is_boolean()) throw InputError(pointer(key), "found " + describe_json(j) + ", expected true or false");
  return j.get<bool>();
}

std::string JsonObject::string(const std::string& key) const {
  const auto& j = at(key);
  if (!j.is_string()) throw InputError(pointer(key), "found " + describe_json(j) + ", expected a string");
  return j.get<std::string>();
}

std::string JsonObject::string_or(const std::string& key, const std::string& fallback) const {
  return has(key) ? string(key) : fallback;
}

std::vector<double> JsonObject::numbers(const std::string& key, NumberRule rule, const std::string& unit) const {
  const auto& j = at(key);
  std::vector<double> out;
  if (j.is_array()) {
    for (std::size_t i = 0; i < j.size(); ++i)
      out.push_back(checked_number(j[i], json_pointer_append(pointer(key), i), rule, unit));
  } else {
    out.push_back(checked_number(j, pointer(key), rule, unit));
  }
  return out;
}

JsonObject JsonObject::object(const std::string& key) const { return JsonObject(at(key), pointer(key)); }

void JsonObject::reject_unknown_keys(const std::vector<std::string>& allowed) const {
  for (auto it = j_.begin(); it != j_.end(); ++it) {
    if (read_.count(it.key())) continue;
    // A key of the schema that the parser did not read here is ignored by these settings: refused too
    // (it would change nothing, silently), but not called unknown.
    if (std::find(allowed.begin(), allowed.end(), it.key()) != allowed.end())
      throw InputError(pointer(it.key()),
                       "found \"" + it.key() + "\", which the other settings given here do not use: remove it");
    std::string list;
    for (const auto& k : allowed) list += (list.empty() ? "" : ", ") + k;
    throw InputError(pointer(it.key()), "unknown key \"" + it.key() + "\", expected one of: " + list);
  }
}

}  // namespace viaduct
