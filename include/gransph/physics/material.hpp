#pragma once
// Constitutive laws behind one interface, chosen by -material_model from a registry (as CB-Geo
// MPM's material factory): each law is one file under physics/materials/ that declares and
// validates its own options (-material_<law>_*) and builds itself from MaterialSettings; adding
// one is that file plus its line in material_laws() (src/physics/material_registry.cpp).
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "gransph/core/options.hpp"
#include "gransph/core/settings.hpp"

namespace gransph {

/// One particle's stress update, no neighbours: Jaumann-rate elastic predictor and whatever the
/// law does after it.
class Material {
 public:
  virtual ~Material() = default;
  /// Advance stress s = [xx yy zz xy yz zx] (tension positive) over dt with the velocity
  /// gradient L[a][b] = dv_a/dx_b (3x3; zero rows/columns for unused directions). Returns the
  /// equivalent plastic shear strain increment.
  virtual double update(double s[6], const double L[3][3], double dt) const = 0;
  /// Whether the material can carry tensile stress (where SPH's tensile instability lives).
  virtual bool carries_tension() const = 0;
  /// The law's parameters in one line, for the run header.
  virtual std::string describe() const = 0;
};

/// A registered law.
struct MaterialLaw {
  const char* name;     // the value of -material_model
  const char* summary;  // one line for -help
  /// Declare and read the law's own options into m.law (every law's, so -help lists them all).
  /// Returns the names of the options that were given.
  std::function<std::vector<std::string>(OptionReader&, MaterialSettings& m)> read_options;
  /// Derive and validate the parameters once all options are read (InputError naming the option).
  std::function<void(MaterialSettings& m)> finish;
  std::function<std::unique_ptr<Material>(const MaterialSettings& m)> create;
};

/// One real option of a law: its name, the key it is kept under in MaterialSettings::law, its
/// help text and its default.
struct LawOption {
  const char *name, *key, *text;
  double fallback;
};

/// Read a law's real options into m.law (defaults where not given); returns those given.
std::vector<std::string> read_law_options(OptionReader& r, MaterialSettings& m, const std::vector<LawOption>& options);

/// Every law, in the order -help lists them.
const std::vector<MaterialLaw>& material_laws();

/// The law m names, built from m. Throws InputError for an unknown law.
std::unique_ptr<Material> make_material(const MaterialSettings& m);

/// The material options: -material_model, the elastic constants and bulk density every law
/// shares, and each law's own. An option of a law other than the chosen one is an error.
OptionSection material_options();

/// Whether the material of m carries tension (then artificial stress is on by default and the
/// loose-packing rule is off).
bool carries_tension(const MaterialSettings& m);

/// -artificial_stress, with its automatic value (< 0): 0.5 where the material carries tension.
double effective_artificial_stress(const Settings& s);

}  // namespace gransph
