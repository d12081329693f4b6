#include "gransph/physics/materials/viscoplastic_drucker_prager.hpp"

#include <cstdio>

namespace gransph {

std::string ViscoplasticDruckerPragerMaterial::describe() const {
  char b[160];
  std::snprintf(b, sizeof b, "viscoplastic Drucker-Prager, c1 = %g, c2 = %g Pa, fluidity %g 1/s, exponent %g", c1, c2,
                fluidity, exponent);
  return b;
}

MaterialLaw viscoplastic_drucker_prager_law() {
  using Law = ViscoplasticDruckerPragerMaterial;
  MaterialLaw law;
  law.name = "viscoplastic_drucker_prager";
  law.summary = "elastic-viscoplastic Drucker-Prager (Perzyna overstress, fluidity and exponent)";
  law.read_options = [](OptionReader& r, MaterialSettings& m) {
    return read_law_options(r, m, {
        {"-material_vp_c1", "vp_c1", "Viscoplastic Drucker-Prager slope c1 in q = c1 p + c2 (-)", Law::default_c1},
        {"-material_vp_c2", "vp_c2", "Viscoplastic Drucker-Prager intercept c2 (Pa)", Law::default_c2},
        {"-material_vp_fluidity", "vp_fluidity",
         "Perzyna fluidity gamma: plastic shear rate gamma ((q - y)/G)^N (1/s); large = rate-independent",
         Law::default_fluidity},
        {"-material_vp_exponent", "vp_exponent", "Perzyna exponent N >= 1 (-)", Law::default_exponent},
    });
  };
  law.finish = [](MaterialSettings& m) {
    const Law vp(m);
    if (!(vp.c1 >= 0.0)) option_error("-material_vp_c1", format_number(vp.c1) + " must be >= 0");
    if (!(vp.c2 >= 0.0)) option_error("-material_vp_c2", format_number(vp.c2) + " must be >= 0");
    if (!(vp.fluidity > 0.0)) option_error("-material_vp_fluidity", format_number(vp.fluidity) + " must be > 0");
    if (!(vp.exponent >= 1.0 && vp.exponent <= 10.0))
      option_error("-material_vp_exponent", format_number(vp.exponent) + " is outside [1, 10]");
  };
  law.create = [](const MaterialSettings& m) -> std::unique_ptr<Material> { return std::make_unique<Law>(m); };
  return law;
}

}  // namespace gransph
