#pragma once
// Typed reading of PETSc options, shared by the run's own options (settings.cpp) and the option
// sections that modules declare for themselves (a material law under -material_<law>_*, ...).
// Every option read is recorded, so a given option that nobody read is an error, with the
// nearest known name suggested; -help lists each option with its text and default.
#include <petscsys.h>

#include <functional>
#include <string>
#include <vector>

namespace gransph {

struct Settings;

/// Throw InputError "option NAME: WHY".
[[noreturn]] void option_error(const char* option, const std::string& why);

/// A number as options print it (shortest form).
std::string format_number(double v);

/// The shortest form of v that reads back exactly (for comparing option values).
std::string format_exact(double v);

/// Reads options inside a PetscOptionsBegin/End block. Each call returns whether the option was
/// given; the value is left as it was (the default) when it was not.
class OptionReader {
 public:
  OptionReader(PetscOptionItems* items, std::vector<std::string>* known) : PetscOptionsObject(items), known_(known) {}

  bool real(const char* name, const char* text, double& value);
  bool integer(const char* name, const char* text, long& value);
  bool flag(const char* name, const char* text, bool& value);
  bool text(const char* name, const char* help, std::string& value);
  /// Comma-separated finite numbers, at most max_count of them ("0.5,0.25").
  bool reals(const char* name, const char* help, std::vector<double>& value, std::size_t max_count);
  /// One of `names`; value is its index (an enum whose values follow the list).
  template <class E>
  bool choice(const char* name, const char* help, const std::vector<const char*>& names, E& value) {
    int index = static_cast<int>(value);
    const bool set = choice_index(name, help, names, index);
    value = static_cast<E>(index);
    return set;
  }
  bool choice_index(const char* name, const char* help, const std::vector<const char*>& names, int& index);

 private:
  // The name PETSc's option macros expect in scope.
  PetscOptionItems* PetscOptionsObject;
  std::vector<std::string>* known_;
};

/// Options a module declares for itself: read() inside the options block (every section's
/// options are read, so -help lists them all), then finish() once all are read, to derive and
/// validate (throwing InputError naming the option).
struct OptionSection {
  std::function<void(OptionReader&, Settings&)> read;
  std::function<void(Settings&)> finish;
};

}  // namespace gransph
