#include "gransph/scene/model.hpp"

#include "gransph/core/error.hpp"

namespace gransph {

const char* to_string(Model m) {
  switch (m) {
    case Model::Auto: return "auto";
    case Model::ThreeD: return "3d";
    case Model::Half: return "half";
    case Model::Quarter: return "quarter";
    case Model::Axisymmetric: return "axisymmetric";
  }
  return "?";
}

ModelChoice choose_model(const Settings& s) {
  ModelChoice c;
  if (s.dim == 2) {
    c.model = Model::ThreeD;  // not used: plane strain is chosen by -scene_dim 2
    c.reason = "plane strain (-scene_dim 2)";
    return c;
  }
  // What the scene allows.
  bool axi = false, quarter = false, half = false;
  std::string why_not = "the column scene has no symmetry plane through the origin";
  if (s.is_chute()) why_not = "a chute is periodic along its floor and has no symmetry plane to exploit";
  if (s.scene == "column" && s.column.cylinder()) {
    axi = quarter = half = true;  // a free-standing cylinder on a flat floor
  }
  if (s.scene == "silo") {
    const auto& o = s.silo;
    const bool centred = o.outlet_offset == 0.0 && o.valve_opening == 0.0;
    axi = o.shape == SiloShape::Cylinder && o.outlet == OutletShape::Circle && centred;
    quarter = centred;
    half = true;  // outlet offset and valve edge both lie along x: y = 0 is always a mirror plane
    why_not = o.valve_opening > 0.0 ? "the slide valve breaks the symmetry about x = 0"
              : o.outlet_offset != 0.0 ? "the eccentric outlet breaks the symmetry about x = 0"
                                       : "a box silo is not rotationally symmetric";
  }
  Model m = s.model;
  // Auto takes the cheapest model the scene allows: a rotationally symmetric silo runs as rings
  // (its discharge rate within 5% of the quarter and full 3D models, doc/models.md).
  if (m == Model::Auto) m = axi ? Model::Axisymmetric : quarter ? Model::Quarter : half ? Model::Half : Model::ThreeD;
  auto refuse = [&](const char* what) {
    throw InputError(std::string("option -model: ") + what + " is not allowed here: " + why_not);
  };
  c.model = m;
  switch (m) {
    case Model::Axisymmetric:
      if (!axi) refuse("axisymmetric");
      c.mirror_axes = {0};
      c.reason = s.scene == "column" ? "cylindrical column on a flat floor: rotationally symmetric"
                                     : "cylindrical silo, concentric round outlet, no valve: rotationally symmetric";
      break;
    case Model::Quarter:
      if (!quarter) refuse("quarter");
      c.mirror_axes = {0, 1};
      c.symmetry_factor = 4.0;
      c.reason = s.scene == "column" ? "cylindrical column: mirror planes x = 0 and y = 0"
                                     : "centred outlet, no valve: mirror planes x = 0 and y = 0";
      break;
    case Model::Half:
      if (!half) refuse("half");
      c.mirror_axes = {1};
      c.symmetry_factor = 2.0;
      c.reason = s.scene == "column" ? "cylindrical column: mirror plane y = 0"
                                     : "outlet and valve symmetric about y = 0: one mirror plane";
      break;
    default:
      c.model = Model::ThreeD;
      c.reason = s.model == Model::ThreeD ? "full 3D requested" : "no symmetry to exploit";
  }
  if (s.model != Model::Auto) c.reason = std::string("forced by -model; ") + c.reason;
  return c;
}

OptionSection model_check() {
  OptionSection section;
  section.finish = [](Settings& s) {
    if (s.dim == 3) choose_model(s);  // a forced model the scene is not symmetric enough for
  };
  return section;
}

}  // namespace gransph
