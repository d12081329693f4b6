#include "gransph/physics/materials/drucker_prager.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

namespace gransph {

void drucker_prager_from_mohr_coulomb(double phi_deg, double c, DruckerPragerFit fit, double& c1, double& c2) {
  const double phi = phi_deg * std::numbers::pi / 180.0;
  if (fit == DruckerPragerFit::Compression) {
    // Outer cone: the DP cone passes through the Mohr-Coulomb compression meridian.
    const double d = 3.0 - std::sin(phi);
    c1 = 6.0 * std::sin(phi) / d;
    c2 = 6.0 * c * std::cos(phi) / d;
  } else if (fit == DruckerPragerFit::Mean) {
    // Mean of the compression (3 - sin phi) and extension (3 + sin phi) cones.
    const double s = std::sin(phi), d = 9.0 - s * s;
    c1 = 18.0 * s / d;
    c2 = 18.0 * c * std::cos(phi) / d;
  } else {
    // Plane-strain match: same collapse load as Mohr-Coulomb in plane strain.
    const double t = std::tan(phi);
    const double d = std::sqrt(9.0 + 12.0 * t * t);
    c1 = 3.0 * std::sqrt(3.0) * t / d;  // sqrt(J2) <= alpha I1 + k, I1 = 3p, q = sqrt(3 J2)
    c2 = std::sqrt(3.0) * 3.0 * c / d;
  }
}

void set_drucker_prager(MaterialSettings& m, double c1, double c2) {
  m.model = "drucker_prager";
  m.law.set("dp_c1", c1);
  m.law.set("dp_c2", c2);
}

std::string DruckerPragerMaterial::describe() const {
  char b[128];
  std::snprintf(b, sizeof b, "Drucker-Prager, c1 = %g, c2 = %g Pa", c1, c2);
  return b;
}

MaterialLaw drucker_prager_law() {
  MaterialLaw law;
  law.name = "drucker_prager";
  law.summary = "elastic-perfectly-plastic, Drucker-Prager yield q = c1 p + c2, tension cut-off";
  law.read_options = [](OptionReader& r, MaterialSettings& m) {
    std::vector<std::string> given;
    double c1 = m.law.get("dp_c1", DruckerPragerMaterial::default_c1);
    double c2 = m.law.get("dp_c2", DruckerPragerMaterial::default_c2);
    if (r.real("-material_dp_c1", "Drucker-Prager slope c1 in q = c1 p + c2 (-)", c1)) given.push_back("-material_dp_c1");
    if (r.real("-material_dp_c2", "Drucker-Prager intercept c2 in q = c1 p + c2 (Pa)", c2))
      given.push_back("-material_dp_c2");
    double phi = -1.0, cohesion = 0.0;
    auto fit = DruckerPragerFit::Compression;
    if (r.real("-material_friction_angle", "Friction angle phi (degrees); sets c1, c2 from phi, c", phi))
      given.push_back("-material_friction_angle");
    if (r.real("-material_cohesion", "Cohesion c (Pa), used with -material_friction_angle", cohesion))
      given.push_back("-material_cohesion");
    if (r.choice("-material_dp_fit", "Mohr-Coulomb match for phi, c: compression|plane_strain|mean (of compression and extension)",
                 {"compression", "plane_strain", "mean"}, fit))
      given.push_back("-material_dp_fit");
    m.law.set("dp_c1", c1);
    m.law.set("dp_c2", c2);
    // The Mohr-Coulomb inputs wait for finish(): they replace c1, c2 once all are read.
    if (phi != -1.0) {
      m.law.set("mc_phi", phi);
      m.law.set("mc_cohesion", cohesion);
      m.law.set("mc_fit", static_cast<double>(fit));
      m.law.set("mc_c_given", given.end() != std::find(given.begin(), given.end(), "-material_dp_c1") ||
                                      given.end() != std::find(given.begin(), given.end(), "-material_dp_c2")
                                  ? 1.0
                                  : 0.0);
    }
    return given;
  };
  law.finish = [](MaterialSettings& m) {
    const double phi = m.law.get("mc_phi", -1.0);
    if (phi != -1.0) {
      const double cohesion = m.law.get("mc_cohesion", 0.0);
      if (m.law.get("mc_c_given", 0.0) != 0.0)
        option_error("-material_friction_angle", "give either phi and c or -material_dp_c1/c2, not both");
      if (!(phi > 0.0 && phi < 90.0))
        option_error("-material_friction_angle", format_number(phi) + " is outside (0, 90) degrees");
      if (cohesion < 0.0) option_error("-material_cohesion", format_number(cohesion) + " must be >= 0");
      double c1 = 0.0, c2 = 0.0;
      drucker_prager_from_mohr_coulomb(phi, cohesion, static_cast<DruckerPragerFit>(m.law.get("mc_fit", 0.0)), c1, c2);
      m.law.values.erase("mc_phi");
      m.law.values.erase("mc_cohesion");
      m.law.values.erase("mc_fit");
      m.law.values.erase("mc_c_given");
      m.law.set("dp_c1", c1);
      m.law.set("dp_c2", c2);
    }
    const double c1 = m.law.get("dp_c1", DruckerPragerMaterial::default_c1);
    const double c2 = m.law.get("dp_c2", DruckerPragerMaterial::default_c2);
    if (!(c1 >= 0.0)) option_error("-material_dp_c1", format_number(c1) + " must be >= 0");
    if (!(c2 >= 0.0)) option_error("-material_dp_c2", format_number(c2) + " must be >= 0");
  };
  law.create = [](const MaterialSettings& m) -> std::unique_ptr<Material> {
    return std::make_unique<DruckerPragerMaterial>(m);
  };
  return law;
}

}  // namespace gransph
