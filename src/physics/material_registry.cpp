#include <algorithm>
#include <memory>
#include <string>

#include "gransph/core/error.hpp"
#include "gransph/physics/material.hpp"
// The registered laws: one include and one line below each.
#include "gransph/physics/materials/drucker_prager.hpp"
#include "gransph/physics/materials/elastic.hpp"
#include "gransph/physics/materials/mu_i.hpp"
#include "gransph/physics/materials/viscoplastic_drucker_prager.hpp"

namespace gransph {

const std::vector<MaterialLaw>& material_laws() {
  static const std::vector<MaterialLaw> laws = {
      drucker_prager_law(),
      elastic_law(),
      viscoplastic_drucker_prager_law(),
      mu_i_law(),
  };
  return laws;
}

namespace {

const MaterialLaw* find_law(const std::string& name) {
  for (const auto& law : material_laws())
    if (name == law.name) return &law;
  return nullptr;
}

std::string law_names() {
  std::string all;
  for (const auto& law : material_laws()) all += std::string(all.empty() ? "" : "|") + law.name;
  return all;
}

}  // namespace

std::vector<std::string> read_law_options(OptionReader& r, MaterialSettings& m, const std::vector<LawOption>& options) {
  std::vector<std::string> given;
  for (const auto& o : options) {
    double v = m.law.get(o.key, o.fallback);
    if (r.real(o.name, o.text, v)) given.push_back(o.name);
    m.law.set(o.key, v);
  }
  return given;
}

std::unique_ptr<Material> make_material(const MaterialSettings& m) {
  const MaterialLaw* law = find_law(m.model);
  if (!law) option_error("-material_model", "unknown value '" + m.model + "' (expected " + law_names() + ")");
  return law->create(m);
}

bool carries_tension(const MaterialSettings& m) { return make_material(m)->carries_tension(); }

double effective_artificial_stress(const Settings& s) {
  return s.artificial_stress >= 0.0 ? s.artificial_stress : carries_tension(s.material) ? 0.5 : 0.0;
}

OptionSection material_options() {
  OptionSection section;
  // Options given for laws other than the chosen one, found while reading.
  auto foreign = std::make_shared<std::string>();
  section.read = [foreign](OptionReader& r, Settings& s) {
    auto& m = s.material;
    r.text("-material_model", ("Constitutive law: " + law_names()).c_str(), m.model);
    r.real("-material_density", "Bulk density rho0 (kg/m^3)", m.density);
    r.real("-material_shear_modulus", "Shear modulus G (Pa)", m.shear_modulus);
    r.real("-material_poisson_ratio", "Poisson's ratio nu (-)", m.poisson_ratio);
    r.real("-material_loose_density",
           "Cohesionless material below this fraction of rho0: grains apart, no stress until recompacted (0 = off) (-)",
           m.loose_density);
    for (const auto& law : material_laws()) {
      const auto given = law.read_options(r, m);
      if (!given.empty() && m.model != law.name && foreign->empty())
        *foreign = given.front() + " belongs to -material_model " + law.name;
    }
  };
  section.finish = [foreign](Settings& s) {
    auto& m = s.material;
    const MaterialLaw* law = find_law(m.model);
    if (!law) option_error("-material_model", "unknown value '" + m.model + "' (expected " + law_names() + ")");
    if (!foreign->empty()) {
      const std::string why = *foreign;
      foreign->clear();
      option_error(why.substr(0, why.find(' ')).c_str(), why.substr(why.find(' ') + 1) + ", not " + m.model);
    }
    if (!(m.density > 0.0)) option_error("-material_density", format_number(m.density) + " must be > 0");
    if (!(m.shear_modulus > 0.0)) option_error("-material_shear_modulus", format_number(m.shear_modulus) + " must be > 0");
    if (!(m.poisson_ratio > -1.0 && m.poisson_ratio < 0.5))
      option_error("-material_poisson_ratio", format_number(m.poisson_ratio) + " is outside (-1, 0.5)");
    if (!(m.loose_density >= 0.0 && m.loose_density < 1.0))
      option_error("-material_loose_density", format_number(m.loose_density) + " is outside [0, 1)");
    law->finish(m);
  };
  return section;
}

}  // namespace gransph
