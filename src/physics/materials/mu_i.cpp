#include "gransph/physics/materials/mu_i.hpp"

#include <cstdio>

namespace gransph {

std::string MuIMaterial::describe() const {
  char b[200];
  std::snprintf(b, sizeof b, "mu(I): mu_s = %g, mu_2 = %g, I_0 = %g, grain diameter %g m, grain density %g kg/m^3",
                mu_s, mu_2, i0, d, rho_s);
  return b;
}

MaterialLaw mu_i_law() {
  using Law = MuIMaterial;
  MaterialLaw law;
  law.name = "mu_i";
  law.summary = "mu(I) rheology of dense granular flow with an elastic predictor (Jop et al. 2006)";
  law.read_options = [](OptionReader& r, MaterialSettings& m) {
    return read_law_options(r, m, {
        {"-material_mui_mu_s", "mui_mu_s", "mu(I): static friction coefficient mu_s (-)", Law::default_mu_s},
        {"-material_mui_mu_2", "mui_mu_2", "mu(I): limiting friction coefficient mu_2 at large I (-)", Law::default_mu_2},
        {"-material_mui_i0", "mui_i0", "mu(I): inertial number I_0 at which mu is half-way from mu_s to mu_2 (-)",
         Law::default_i0},
        {"-material_mui_grain_diameter", "mui_grain_diameter", "mu(I): grain diameter d in I (m)",
         Law::default_grain_diameter},
        {"-material_mui_grain_density", "mui_grain_density", "mu(I): density of the grains rho_s in I (kg/m^3)",
         Law::default_grain_density},
    });
  };
  law.finish = [](MaterialSettings& m) {
    const Law mi(m);
    if (!(mi.mu_s >= 0.0)) option_error("-material_mui_mu_s", format_number(mi.mu_s) + " must be >= 0");
    if (!(mi.mu_2 >= mi.mu_s))
      option_error("-material_mui_mu_2", format_number(mi.mu_2) + " is below mu_s = " + format_number(mi.mu_s));
    if (!(mi.i0 > 0.0)) option_error("-material_mui_i0", format_number(mi.i0) + " must be > 0");
    if (!(mi.d > 0.0)) option_error("-material_mui_grain_diameter", format_number(mi.d) + " must be > 0");
    if (!(mi.rho_s > 0.0)) option_error("-material_mui_grain_density", format_number(mi.rho_s) + " must be > 0");
  };
  law.create = [](const MaterialSettings& m) -> std::unique_ptr<Material> { return std::make_unique<Law>(m); };
  return law;
}

}  // namespace gransph
