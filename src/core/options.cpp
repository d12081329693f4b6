#include "gransph/core/options.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>

#include "gransph/core/error.hpp"

namespace gransph {

void option_error(const char* option, const std::string& why) {
  throw InputError(std::string("option ") + option + ": " + why);
}

std::string format_number(double v) {
  std::ostringstream o;
  o << v;
  return o.str();
}

namespace {

/// An option given with no value ("-particle_spacing" alone, or with "") would leave PETSc's
/// reader at the default, silently replacing what an options file said: refuse it.
void require_value(const char* name) {
  const char* value = nullptr;
  PetscBool found = PETSC_FALSE;
  PetscOptionsFindPair(nullptr, nullptr, name, &value, &found);
  if (found && (!value || !value[0])) option_error(name, "needs a value");
}

}  // namespace

std::string format_exact(double v) {
  char b[64];
  for (int prec = 6; prec <= 17; ++prec) {
    std::snprintf(b, sizeof b, "%.*g", prec, v);
    if (std::strtod(b, nullptr) == v) break;
  }
  return b;
}

bool OptionReader::real(const char* name, const char* text, double& value) {
  known_->push_back(name + 1);
  require_value(name);
  PetscReal v = value;
  PetscBool set = PETSC_FALSE;
  if (PetscOptionsReal(name, text, "", value, &v, &set)) option_error(name, "expects a real number");
  if (set && !std::isfinite(v)) option_error(name, "expects a finite number");
  value = v;
  return set;
}

bool OptionReader::integer(const char* name, const char* text, long& value) {
  known_->push_back(name + 1);
  require_value(name);
  PetscInt v = static_cast<PetscInt>(value);
  PetscBool set = PETSC_FALSE;
  if (PetscOptionsInt(name, text, "", v, &v, &set)) option_error(name, "expects an integer");
  value = v;
  return set;
}

bool OptionReader::flag(const char* name, const char* text, bool& value) {
  known_->push_back(name + 1);
  PetscBool v = value ? PETSC_TRUE : PETSC_FALSE;
  PetscBool set = PETSC_FALSE;
  if (PetscOptionsBool(name, text, "", v, &v, &set)) option_error(name, "expects true or false");
  value = v;
  return set;
}

bool OptionReader::text(const char* name, const char* help, std::string& value) {
  known_->push_back(name + 1);
  require_value(name);
  char buf[PETSC_MAX_PATH_LEN];
  PetscBool set = PETSC_FALSE;
  if (PetscOptionsString(name, help, "", value.c_str(), buf, sizeof buf, &set)) option_error(name, "expects a string");
  if (set) value = buf;
  return set;
}

bool OptionReader::reals(const char* name, const char* help, std::vector<double>& value, std::size_t max_count) {
  std::string shown;
  for (double v : value) {
    if (!shown.empty()) shown += ',';
    shown += format_number(v);
  }
  std::string text_value = shown;
  if (!text(name, help, text_value)) return false;
  std::vector<double> parsed;
  const char* p = text_value.c_str();
  while (true) {
    char* end = nullptr;
    const double v = std::strtod(p, &end);
    if (end == p || !std::isfinite(v))
      option_error(name, "expects numbers separated by commas (got '" + text_value + "')");
    parsed.push_back(v);
    p = end;
    if (*p == '\0') break;
    if (*p != ',') option_error(name, "expects numbers separated by commas (got '" + text_value + "')");
    ++p;
  }
  if (parsed.size() > max_count)
    option_error(name, std::to_string(parsed.size()) + " values given, at most " + std::to_string(max_count));
  value = parsed;
  return true;
}

bool OptionReader::choice_index(const char* name, const char* help, const std::vector<const char*>& names,
                                int& index) {
  known_->push_back(name + 1);
  require_value(name);
  char buf[256];
  PetscBool set = PETSC_FALSE;
  const char* def = names[static_cast<std::size_t>(index)];
  if (PetscOptionsString(name, help, "", def, buf, sizeof buf, &set)) option_error(name, "expects one of its listed values");
  if (!set) return false;
  for (std::size_t i = 0; i < names.size(); ++i)
    if (std::string(buf) == names[i]) {
      index = static_cast<int>(i);
      return true;
    }
  std::string all;
  for (const char* n : names) all += std::string(all.empty() ? "" : "|") + n;
  option_error(name, std::string("unknown value '") + buf + "' (expected " + all + ")");
}

}  // namespace gransph
