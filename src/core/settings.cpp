#include "gransph/core/settings.hpp"

#include <petscsys.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <initializer_list>
#include <utility>
#include <cmath>
#include <numbers>
#include <sstream>
#include <vector>

#include "gransph/core/error.hpp"

namespace gransph {

double MaterialSettings::wave_speed() const {
  return std::sqrt((bulk_modulus() + 4.0 * shear_modulus / 3.0) / density);
}

double Settings::gravity_normal() const {
  return is_chute() ? gravity * std::cos(chute.angle * std::numbers::pi / 180.0) : gravity;
}

double Settings::gravity_along_slope() const {
  return is_chute() ? gravity * std::sin(chute.angle * std::numbers::pi / 180.0) : 0.0;
}

int Settings::effective_wall_layers() const {
  if (wall_layers > 0) return wall_layers;
  // Enough layers that a particle touching the wall sees a full kernel support of wall.
  return static_cast<int>(std::ceil(kernel_support_factor(kernel) * h_ratio - 1e-9));
}

std::vector<std::pair<std::string, std::string>> scene_shaping_options(const Settings& s) {
  const auto num = format_exact;
  auto pick = [](int i, std::initializer_list<const char*> names) { return std::string(names.begin()[i]); };
  std::vector<std::pair<std::string, std::string>> o = {
      {"-scene_type", s.scene},
      {"-scene_dim", std::to_string(s.dim)},
      {"-model", pick(static_cast<int>(s.model), {"auto", "3d", "half", "quarter", "axisymmetric"})},
      {"-particle_spacing", num(s.spacing)},
      {"-kernel_type", to_string(s.kernel)},
      {"-kernel_h_ratio", num(s.h_ratio)},
      {"-wall_layers", std::to_string(s.wall_layers)},
      {"-material_density", num(s.material.density)},
  };
  auto list = [&](const std::vector<double>& v) {
    std::string out;
    for (double x : v) {
      if (!out.empty()) out += ',';
      out += num(x);
    }
    return out;
  };
  if (s.refine.levels() > 0)
    o.insert(o.end(), {{"-refine_radii", list(s.refine.radii)},
                       {"-refine_radii_outlet", list(s.refine.radii_outlet)},
                       {"-refine_centre", list(s.refine.centre)},
                       {"-refine_band", num(s.refine.band)}});
  if (s.scene == "column" && s.column.cylinder()) {
    o.insert(o.end(), {{"-column_shape", "cylinder"},
                       {"-column_radius", num(s.column.radius)},
                       {"-column_height", num(s.column.height)},
                       {"-column_domain_radius", num(s.column.domain_radius)}});
  } else if (s.scene == "column") {
    o.insert(o.end(), {{"-column_length", num(s.column.length)},
                       {"-column_height", num(s.column.height)},
                       {"-column_width", num(s.column.width)},
                       {"-column_domain_length", num(s.column.domain_length)},
                       {"-column_right_wall", s.column.right_wall ? "true" : "false"}});
  } else if (s.scene == "silo") {
    const auto& g = s.silo;
    o.insert(o.end(), {{"-silo_shape", pick(static_cast<int>(g.shape), {"cylinder", "box"})},
                       {"-silo_diameter", num(g.diameter)},
                       {"-silo_depth", num(g.depth)},
                       {"-silo_height", num(g.height)},
                       {"-silo_fill_height", num(g.fill_height)},
                       {"-silo_bottom", pick(static_cast<int>(g.bottom), {"flat", "hopper", "pyramid"})},
                       {"-silo_hopper_half_angle", num(g.hopper_half_angle)},
                       {"-silo_outlet_shape", pick(static_cast<int>(g.outlet), {"circle", "slot", "rectangle"})},
                       {"-silo_outlet_width", num(g.outlet_width)},
                       {"-silo_outlet_offset", num(g.outlet_offset)},
                       {"-silo_valve_opening", num(g.valve_opening)},
                       {"-silo_open_time", num(g.open_time)},
                       {"-silo_removal_depth", num(g.removal_depth)},
                       {"-silo_grain_diameter", num(g.grain_diameter)},
                       {"-silo_build", pick(static_cast<int>(g.build), {"lattice", "fitted"})},
                       {"-silo_packing_iterations", std::to_string(g.packing_iterations)}});
    if (g.outlet == OutletShape::Rectangle) o.push_back({"-silo_outlet_length", num(g.outlet_length)});
  } else if (s.scene == "rings") {
    o.insert(o.end(), {{"-rings_inner_radius", num(s.rings.inner_radius)},
                       {"-rings_outer_radius", num(s.rings.outer_radius)},
                       {"-rings_gap", num(s.rings.gap)},
                       {"-rings_speed", num(s.rings.speed)}});
  } else if (s.is_chute()) {
    o.insert(o.end(), {{"-chute_angle", num(s.chute.angle)},
                       {"-chute_depth", num(s.chute.depth)},
                       {"-chute_length", num(s.chute.length)}});
    if (s.dim == 3) o.push_back({"-chute_width", num(s.chute.width)});
  }
  return o;
}

const char* to_string(KernelType k) {
  switch (k) {
    case KernelType::WendlandC2: return "wendland_c2";
    case KernelType::CubicSpline: return "cubic";
    case KernelType::Quintic: return "quintic";
  }
  return "?";
}

double kernel_support_factor(KernelType k) { return k == KernelType::Quintic ? 3.0 : 2.0; }

namespace {

std::string fmt(double v) { return format_number(v); }

[[noreturn]] void bad(const char* option, const std::string& why) { option_error(option, why); }

// Levenshtein distance, to suggest the intended option for a misspelt one.
std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j)
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] != b[j - 1])});
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

// Options owned by PETSc itself that it may query after we check for leftovers.
bool is_petsc_option(const std::string& name) {
  static const char* prefixes[] = {"log", "options_", "malloc", "help", "info", "on_error",
                                   "version", "no_signal_handler", "fp_trap", "petsc",
                                   "check_pointer", "viewer", "objects_dump", "memory_view",
                                   "saws", "skip_petscrc", "start_in_debugger", "debugger",
                                   "stop_for_debugger", "nox", "display", "history",
                                   "relax_ts_"};  // the relaxation TS reads its own options
  for (const char* p : prefixes)
    if (name.rfind(p, 0) == 0) return true;
  return false;
}

PetscErrorCode read_all(Settings& s, std::vector<std::string>& known, const std::vector<OptionSection>& sections) {
  PetscOptionsBegin(PETSC_COMM_WORLD, nullptr, "gransph: SPH granular flow (SI units)", nullptr);
  OptionReader r(PetscOptionsObject, &known);
  long dim = s.dim;
  r.integer("-scene_dim", "Dimension: 2 (plane strain) or 3", dim);
  s.dim = static_cast<int>(dim);
  r.text("-scene_type", "Scene to build: column|silo|rings|chute", s.scene);
  r.choice("-model", "3D scenes: auto|3d|half|quarter|axisymmetric (auto: the cheapest the scene allows)",
           {"auto", "3d", "half", "quarter", "axisymmetric"}, s.model);
  r.flag("-scene_geostatic", "Start from the elastic at-rest stress sigma_h = nu/(1-nu) sigma_v",
         s.geostatic);
  r.real("-particle_spacing", "Initial particle spacing dx (m)", s.spacing);
  r.choice("-kernel_type", "Smoothing kernel: wendland_c2|cubic|quintic",
           {"wendland_c2", "cubic", "quintic"}, s.kernel);
  r.real("-kernel_h_ratio", "Smoothing length over spacing h/dx (-)", s.h_ratio);
  r.flag("-kernel_gradient_correction", "Correct the velocity gradient so linear fields are exact",
         s.gradient_correction);
  r.flag("-kernel_force_correction",
         "Correct the kernel gradients of the momentum equation too, each particle's stress term by its own "
         "correction (the adjoint of the corrected velocity gradient): a bed at rest then carries its weight "
         "exactly instead of 2-4% high on a lattice",
         s.force_correction);
  r.real("-neighbour_skin", "Neighbour-list skin as a fraction of the kernel support (-)", s.neighbour_skin);
  r.real("-neighbour_pair_skin",
         "Skin of the pair lists the pair passes read, compacted from the neighbour lists whenever a particle has "
         "moved half of it; a fraction of the kernel support (0, or not below -neighbour_skin: the passes read "
         "the neighbour lists)",
         s.neighbour_pair_skin);
  r.choice("-density_method", "Density: continuity|summation|normalised_summation (Shepard-corrected)",
           {"continuity", "summation", "normalised_summation"},
           s.density);
  r.real("-density_floor", "Lowest density, as a fraction of rho0, in a dilute stream (0 = no floor) (-)",
         s.density_floor);
  r.real("-ring_split_area",
         "Axisymmetric: split a ring whose cross-section m/(2 pi r rho) exceeds this many dx^2 (0 = never) (-)",
         s.ring_split_area);
  r.real("-viscosity_alpha", "Artificial viscosity linear coefficient (-)", s.viscosity_alpha);
  r.real("-viscosity_beta", "Artificial viscosity quadratic coefficient (-)", s.viscosity_beta);
  r.real("-viscosity_hourglass",
         "Hourglass control: viscosity on the residual v_ij - (L_i + L_j) x_ij / 2 of material pairs, 0 = off (-)",
         s.viscosity_hourglass);
  r.flag("-viscosity_hourglass_elastic",
         "Hourglass control only between particles whose last stress update stayed elastic (the bed at rest)",
         s.viscosity_hourglass_elastic);
  r.real("-artificial_stress", "Monaghan artificial stress epsilon, < 0 = 0.5 if the material carries tension, else 0 (-)",
         s.artificial_stress);
  r.integer("-artificial_stress_exponent", "Exponent n of the artificial-stress weight (W(r)/W(dx))^n (-)",
         s.artificial_stress_exponent);
  r.integer("-stress_filter_every", "Shepard-filter the stress (pressure noise) every this many steps, 0 = off",
            s.stress_filter_every);
  r.real("-gravity", "Gravitational acceleration, along -(vertical axis); on a chute tilted by -chute_angle (m/s^2)",
         s.gravity);
  r.real("-time_end", "Simulated time to stop at (s)", s.time_end);
  r.real("-time_cfl", "CFL number on the elastic wave speed (-)", s.cfl);
  r.flag("-time_multirate",
         "Refinement zones: each level advances at its own step, 2^k times the finest (a power-of-two hierarchy "
         "synchronised at the coarsest step); off: every particle at the finest step",
         s.time_multirate);
  r.flag("-time_multirate_look_ahead",
         "Multi-rate: renew the neighbour lists at a cycle's start already where a particle moving on at its "
         "velocity would leave its skin within the cycle (a rebuild within a cycle cannot split the particles that "
         "entered a finer zone, so the next cycle rebuilds again); off: only once one has",
         s.multirate_look_ahead);
  r.integer("-time_max_steps", "Maximum number of steps", s.max_steps);
  r.real("-max_particles", "Refuse a scene estimated to hold more particles than this, 0 = limit by memory only",
         s.max_particles);
  r.real("-time_damping", "Viscous damping rate during settling (1/s)", s.damping);
  r.real("-time_damping_end", "Simulated time at which damping stops (s)", s.damping_end);
  r.flag("-stop_at_rest", "Stop once kinetic energy has decayed below -stop_rest_ratio * peak",
         s.stop_at_rest);
  r.real("-stop_rest_ratio", "Kinetic energy fraction of its peak that counts as rest (-)",
         s.rest_ratio);
  r.real("-stop_min_time", "Never stop at rest before this simulated time (s)", s.rest_min_time);
  r.text("-output_dir", "Directory for output files", s.output_dir);
  r.integer("-output_series_every", "Steps between time-series rows", s.series_every);
  r.flag("-output_pressure_noise", "Measure the pressure noise (series.csv column pressure_noise; one extra pair pass per row)",
         s.pressure_noise);
  r.integer("-output_progress_every", "Steps between progress lines", s.progress_every);
  r.flag("-output", "Write output files", s.write_output);
  r.real("-decomp_rebalance_threshold", "Repartition when max/mean rank work exceeds this (-)",
         s.rebalance_threshold);
  r.integer("-decomp_rebalance_every", "Steps between load-imbalance checks",
            s.rebalance_check_every);
  r.flag("-decomp_subcells", "Refined runs: partition the cells' sub-cells (2 or 4 per axis), not whole cells, so ranks can share a zone that lies in few cells (results unchanged)",
         s.decomp_subcells);
  r.choice("-decomp_halo", "Ghosts: reach (only as far as each particle's pairs reach) | cells (whole cells next to a rank's, for comparison)",
           {"reach", "cells"}, s.halo);
  r.flag("-decomp_overlap", "Run the pair passes' interior particles while the ghosts' new values are in flight (results unchanged)",
         s.halo_overlap);
  r.choice("-decomp_load_model", "Work per particle: lists (its neighbour-list length) | kinds (12 per material, 1 per wall particle, for comparison)",
           {"lists", "kinds"}, s.load_model);
  r.choice("-column_shape", "Column footprint: box (against a back wall) | cylinder (free-standing, released at once)",
           {"box", "cylinder"}, s.column.shape);
  r.real("-column_length", "Column base length (m)", s.column.length);
  r.real("-column_height", "Column height (m)", s.column.height);
  r.real("-column_width", "Channel width between side walls, 3D (m)", s.column.width);
  r.real("-column_domain_length", "Floor length from the back wall (m)", s.column.domain_length);
  r.flag("-column_right_wall", "Confine the column with a second wall (column at rest)",
         s.column.right_wall);
  r.real("-column_radius", "Cylindrical column: initial radius (m)", s.column.radius);
  r.real("-column_domain_radius", "Cylindrical column: radius of the floor about the column's axis (m)",
         s.column.domain_radius);
  r.real("-rings_inner_radius", "Rings scene: inner radius of each ring (m)", s.rings.inner_radius);
  r.real("-rings_outer_radius", "Rings scene: outer radius of each ring (m)", s.rings.outer_radius);
  r.real("-rings_gap", "Rings scene: gap between the rings, 0 = one kernel support (m)", s.rings.gap);
  r.real("-rings_speed", "Rings scene: speed of each ring, 0 = 0.059 sqrt(K/rho0) (m/s)", s.rings.speed);
  r.real("-chute_angle", "Chute scene: inclination of the floor; gravity tilts by it in the slope's frame (degrees)",
         s.chute.angle);
  r.real("-chute_depth", "Chute scene: thickness of the layer, normal to the floor, rounded to whole spacings (m)",
         s.chute.depth);
  r.real("-chute_length", "Chute scene: period along the slope (x), rounded to whole spacings (m)", s.chute.length);
  r.real("-chute_width", "Chute scene, 3D: period across the slope (y), rounded to whole spacings (m)",
         s.chute.width);
  auto& o = s.silo;
  r.choice("-silo_shape", "Silo cross-section: cylinder|box", {"cylinder", "box"}, o.shape);
  r.real("-silo_diameter", "Silo diameter, or box/channel width along x (m)", o.diameter);
  r.real("-silo_depth", "Box silo extent along y, 3D (m)", o.depth);
  r.real("-silo_height", "Silo wall height above the outlet level (m)", o.height);
  r.real("-silo_fill_height", "Fill level above the outlet level (m)", o.fill_height);
  r.choice("-silo_bottom",
           "Silo bottom: flat | hopper (a cone; a wedge converging along x in a box) | pyramid (box: four inclined "
           "walls down to a rectangular outlet)",
           {"flat", "hopper", "pyramid"}, o.bottom);
  r.real("-silo_hopper_half_angle",
         "Hopper half-angle from the vertical (degrees); a pyramid's walls across x (those across y follow from "
         "the outlet's length)",
         o.hopper_half_angle);
  r.choice("-silo_build",
           "Particle layout: lattice (cut from a Cartesian lattice) | fitted (wall layers parallel to the walls, "
           "the material on the lattice)",
           {"lattice", "fitted"}, o.build);
  r.integer("-silo_packing_iterations",
            "Fitted walls: iterations evening out the material within three supports of the walls (100 is the "
            "tested choice), 0 = none",
            o.packing_iterations);
  r.choice("-silo_outlet_shape", "Outlet shape: circle | slot (the box's full depth) | rectangle (box)",
           {"circle", "slot", "rectangle"}, o.outlet);
  r.real("-silo_outlet_width", "Outlet diameter (circle) or width along x (slot, rectangle) (m)", o.outlet_width);
  r.real("-silo_outlet_length", "Rectangular outlet: extent along y (m)", o.outlet_length);
  r.real("-silo_outlet_offset", "Outlet centre offset along x from the silo axis (m)", o.outlet_offset);
  r.real("-silo_valve_opening", "Slide-valve opening across the outlet, 0 = fully open (m)", o.valve_opening);
  r.real("-silo_open_time", "Time at which the outlet opens; damped settling before (s)", o.open_time);
  r.real("-silo_removal_depth", "Depth below the outlet at which material is removed, 0 = auto (m)",
         o.removal_depth);
  r.real("-silo_grain_diameter", "Grain diameter d for the Beverloo prediction (m)", o.grain_diameter);
  r.real("-silo_stop_flow_rate", "Flow rate below which flow counts as stopped, 0 = 0.5% of peak (kg/s)",
         o.stop_flow_rate);
  r.real("-silo_stop_duration", "Stopped flow for this long ends the run (s)", o.stop_duration);
  r.real("-silo_stop_trickle_fraction",
         "Once the steady W is known (half the bed out), flow below this fraction of it for -silo_stop_duration "
         "ends the run as a trickle, 0 = never (-)",
         o.stop_trickle_fraction);
  r.real("-silo_monitor_interval", "Silo diagnostics interval and flow-rate window (s)", o.monitor_interval);
  r.real("-silo_particles_interval", "Interval of particle files for cross-sections, 0 = none (s)",
         o.particles_interval);
  auto& z = s.refine;
  r.reals("-refine_radii",
          "Refinement zones: radius of each level's ball (disc in 2D) about -refine_centre, outermost first; "
          "inside the k-th the spacing is dx/2^k (m)",
          z.radii, 4);
  r.reals("-refine_radii_outlet", "Silo: the refinement zones' radii in outlet widths, instead of -refine_radii (-)",
          z.radii_outlet, 4);
  r.reals("-refine_centre", "Centre of the refinement zones, one coordinate per axis; a silo's default: the "
          "outlet's centre (m)", z.centre, 3);
  r.real("-refine_band",
         "Refinement: the smoothing length eases from one level's to the next over this many kernel supports of "
         "the coarser level inside each zone's edge, 0 = a step; narrower is cheaper and W depends on it "
         "(doc/adaptive.md, 'How wide a band') (-)",
         z.band);
  r.reals("-refine_neighbour_skin",
          "Refinement: the neighbour-list skin of each zone's particles, outermost first, as a fraction of their "
          "support; the bulk keeps -neighbour_skin. A wider skin for the fast fine particles at an outlet "
          "rebuilds the lists less often (-)",
          z.neighbour_skin, 4);
  r.flag("-refine_drop_deep_walls",
         "Refinement: drop the split walls that lie deeper below every surface material can reach than any material "
         "particle's kernel reaches (a silo's; they cannot pair, so results are the same); 0 keeps them",
         z.drop_deep_walls);
  r.text("-restart", "Continue from a checkpoint file, or 'latest' in -output_dir", s.restart);
  r.integer("-checkpoint_every_steps", "Steps between checkpoints, 0 = off", s.checkpoint_every_steps);
  r.real("-checkpoint_every_time", "Simulated time between checkpoints, 0 = off (s)", s.checkpoint_every_time);
  r.real("-checkpoint_every_wall_minutes", "Wall-clock time between checkpoints, 0 = off (min)",
         s.checkpoint_every_wall_minutes);
  r.integer("-checkpoint_keep", "Newest checkpoints kept, 0 = all", s.checkpoint_keep);
  r.flag("-checkpoint_at_end", "Write a checkpoint when the run ends", s.checkpoint_at_end);
  r.real("-snapshot_every_time", "Simulated time between ParaView (HDF5 + XDMF) snapshots, 0 = off (s)",
         s.snapshot_every_time);
  auto& x = s.relax;
  r.flag("-relax", "Relax to the state at rest (outlet closed) before the run; PETSc TS under -relax_ts_*",
         x.enabled);
  r.choice("-relax_damping", "Relaxation damping: viscous|kinetic", {"viscous", "kinetic"}, x.damping);
  r.real("-relax_damping_rate", "Viscous relaxation damping rate, 0 = critical for the bed's first mode (1/s)",
         x.damping_rate);
  r.real("-relax_viscosity_alpha", "Artificial viscosity alpha during relaxation, < 0 = as the run (-)",
         x.viscosity_alpha);
  r.real("-relax_force_rtol", "Converged when |F_unbalanced|/|m g| is below this (-)", x.force_rtol);
  r.real("-relax_ke_rtol", "and kinetic energy / (M g H) is below this (-)", x.ke_rtol);
  r.integer("-relax_monitor_every", "Iterations between relaxation monitor lines, 0 = none", x.monitor_every);
  r.integer("-relax_fill_layers",
            "Relax as a filling in this many lifts by initial height, bottom up: each lift is added once "
            "the ones below have settled (1 = the whole bed at once)",
            x.fill_layers);
  r.real("-relax_wall_slip",
         "Coulomb walls: during the first three periods of the bed's first mode, the side walls slide "
         "up by this fraction of the bed's elastic settlement, so the bed settles along them and the "
         "friction is mobilised as in filling (0 = walls at rest) (-)",
         x.wall_slip);
  // Sections after the run's own options: -help lists those first.
  for (const auto& section : sections)
    if (section.read) section.read(r, s);
  PetscOptionsEnd();
  return 0;
}

}  // namespace

Settings read_settings(const std::vector<OptionSection>& sections) {
  Settings s;
  std::vector<std::string> known;
  PetscPushErrorHandler(PetscIgnoreErrorHandler, nullptr);
  PetscErrorCode ierr = 0;
  try {
    ierr = read_all(s, known, sections);
  } catch (...) {
    PetscPopErrorHandler();
    throw;
  }
  PetscPopErrorHandler();
  if (ierr) throw InputError("could not read the options");

  // Anything given but never read is an error: a misspelt option must not be silently ignored.
  PetscInt n = 0;
  char** names = nullptr;
  char** values = nullptr;
  PetscOptionsLeftGet(nullptr, &n, &names, &values);
  std::string unknown;
  for (PetscInt i = 0; i < n && unknown.empty(); ++i)
    if (!is_petsc_option(names[i])) unknown = names[i];
  PetscOptionsLeftRestore(nullptr, &n, &names, &values);
  if (!unknown.empty()) {
    std::string best;
    std::size_t best_d = 1000;
    for (const auto& k : known) {
      std::size_t d = edit_distance(unknown, k);
      if (d < best_d) best_d = d, best = k;
    }
    std::string msg = "unknown option -" + unknown;
    if (best_d <= 3) msg += " (did you mean -" + best + "?)";
    throw InputError(msg + "; see -help");
  }
  validate(s);
  for (const auto& section : sections)
    if (section.finish) section.finish(s);
  return s;
}

namespace {

void validate_silo(const Settings& s) {
  const auto& o = s.silo;
  // The outlet's spacing: with refinement zones (centred on the outlet, or where -refine_centre
  // puts them) the finest zone's.
  const double dx = std::ldexp(s.spacing, -s.refine.levels());
  if (!(o.diameter > 0.0)) bad("-silo_diameter", fmt(o.diameter) + " must be > 0");
  if (s.dim == 3 && o.shape == SiloShape::Box && !(o.depth > 0.0)) bad("-silo_depth", fmt(o.depth) + " must be > 0");
  if (!(o.height > 0.0)) bad("-silo_height", fmt(o.height) + " must be > 0");
  if (!(o.fill_height > 0.0)) bad("-silo_fill_height", fmt(o.fill_height) + " must be > 0");
  if (o.fill_height > o.height)
    bad("-silo_fill_height", fmt(o.fill_height) + " is above the silo wall height " + fmt(o.height));
  if (!(o.outlet_width > 0.0)) bad("-silo_outlet_width", fmt(o.outlet_width) + " must be > 0");
  if (o.outlet_width < 2.0 * dx)
    bad("-silo_outlet_width", fmt(o.outlet_width) + " is narrower than two particle spacings (" + fmt(dx) + " m)");
  if (std::abs(o.outlet_offset) + 0.5 * o.outlet_width > 0.5 * o.diameter + 1e-12)
    bad("-silo_outlet_width", "the outlet (width " + fmt(o.outlet_width) + ", offset " + fmt(o.outlet_offset) +
                                  ") does not fit in the silo of diameter " + fmt(o.diameter));
  const bool box = s.dim == 3 && o.shape == SiloShape::Box;
  // Hopper walls must meet the outlet's edge all round: anything else leaves a flat floor
  // strip beside the outlet that the user did not ask for.
  if (o.bottom == SiloBottom::Pyramid) {
    if (!box) bad("-silo_bottom", "pyramid needs -silo_shape box in 3D (a cylinder's hopper is -silo_bottom hopper)");
    if (o.outlet != OutletShape::Rectangle)
      bad("-silo_outlet_shape", "a pyramidal hopper ends in a rectangular outlet (-silo_outlet_shape rectangle)");
  }
  if (o.outlet == OutletShape::Rectangle) {
    if (!box) bad("-silo_outlet_shape", "a rectangular outlet needs -silo_shape box in 3D (plane strain: slot)");
    if (!(o.outlet_length > 0.0)) bad("-silo_outlet_length", fmt(o.outlet_length) + " must be > 0");
    if (o.outlet_length < 2.0 * dx)
      bad("-silo_outlet_length", fmt(o.outlet_length) + " is shorter than two particle spacings (" + fmt(dx) + " m)");
    if (o.outlet_length > o.depth + 1e-12)
      bad("-silo_outlet_length", fmt(o.outlet_length) + " is longer than the box's depth " + fmt(o.depth));
  }
  if (o.bottom == SiloBottom::Hopper && box && o.outlet != OutletShape::Slot)
    bad("-silo_outlet_shape", "a box's wedge hopper converges along x to a slot across the full depth; a " +
                                  std::string(o.outlet == OutletShape::Circle ? "circular" : "rectangular") +
                                  " outlet would leave a flat floor beside it (-silo_outlet_shape slot, or "
                                  "-silo_bottom pyramid with a rectangle)");
  if (o.bottom != SiloBottom::Flat) {
    if (!(o.hopper_half_angle > 0.0 && o.hopper_half_angle < 90.0))
      bad("-silo_hopper_half_angle", fmt(o.hopper_half_angle) + " is outside (0, 90) degrees");
    if (o.outlet_offset != 0.0) bad("-silo_outlet_offset", "an eccentric outlet needs -silo_bottom flat");
  }
  if (s.dim == 3 && o.shape == SiloShape::Cylinder && o.outlet == OutletShape::Slot)
    bad("-silo_outlet_shape", "a slot outlet needs -silo_shape box (or plane strain)");
  if (o.build == SiloBuild::Fitted && s.dim == 3 && o.shape == SiloShape::Box)
    bad("-silo_build", "fitted is built for cylindrical and plane-strain silos; a box silo needs -silo_build lattice");
  if (o.packing_iterations < 0) bad("-silo_packing_iterations", std::to_string(o.packing_iterations) + " must be >= 0");
  if (o.packing_iterations > 0 && o.build != SiloBuild::Fitted)
    bad("-silo_packing_iterations", "packs the material against fitted walls only (-silo_build fitted)");
  if (o.valve_opening < 0.0) bad("-silo_valve_opening", fmt(o.valve_opening) + " must be >= 0");
  if (o.valve_opening > o.outlet_width)
    bad("-silo_valve_opening", fmt(o.valve_opening) + " is wider than the outlet " + fmt(o.outlet_width));
  if (o.valve_opening > 0.0 && o.valve_opening < 2.0 * dx)
    bad("-silo_valve_opening", fmt(o.valve_opening) + " is narrower than two particle spacings (" + fmt(dx) + " m)");
  if (o.open_time < 0.0) bad("-silo_open_time", fmt(o.open_time) + " must be >= 0");
  if (o.removal_depth < 0.0) bad("-silo_removal_depth", fmt(o.removal_depth) + " must be >= 0");
  if (!(o.grain_diameter > 0.0)) bad("-silo_grain_diameter", fmt(o.grain_diameter) + " must be > 0");
  if (o.stop_flow_rate < 0.0) bad("-silo_stop_flow_rate", fmt(o.stop_flow_rate) + " must be >= 0");
  if (!(o.stop_duration > 0.0)) bad("-silo_stop_duration", fmt(o.stop_duration) + " must be > 0");
  if (!(o.stop_trickle_fraction >= 0.0 && o.stop_trickle_fraction < 1.0))
    bad("-silo_stop_trickle_fraction", fmt(o.stop_trickle_fraction) + " is outside [0, 1)");
  if (!(o.monitor_interval > 0.0)) bad("-silo_monitor_interval", fmt(o.monitor_interval) + " must be > 0");
  if (o.particles_interval < 0.0) bad("-silo_particles_interval", fmt(o.particles_interval) + " must be >= 0");
  if (o.diameter < 4.0 * s.spacing)
    bad("-particle_spacing", fmt(s.spacing) + " leaves fewer than four particles across the silo");
}

void validate_chute(const Settings& s) {
  const auto& c = s.chute;
  if (!(c.angle >= 0.0 && c.angle < 60.0)) bad("-chute_angle", fmt(c.angle) + " is outside [0, 60) degrees");
  if (!(chute_period(c.depth, s.spacing) >= 2.0 * s.spacing))
    bad("-chute_depth", fmt(c.depth) + " leaves fewer than two particles across the layer");
  // A period shorter than two list radii would need images of images.
  const double radius = kernel_support_factor(s.kernel) * s.smoothing_length() * (1.0 + s.neighbour_skin);
  if (!(chute_period(c.length, s.spacing) >= 2.0 * radius))
    bad("-chute_length", fmt(c.length) + " is shorter than two neighbour-list radii (" + fmt(2.0 * radius) + " m)");
  if (s.dim == 3 && !(chute_period(c.width, s.spacing) >= 2.0 * radius))
    bad("-chute_width", fmt(c.width) + " is shorter than two neighbour-list radii (" + fmt(2.0 * radius) + " m)");
  if (s.relax.enabled)
    bad("-relax", "relaxes a bed at rest under vertical gravity: not a chute (start it with -scene_geostatic)");
  if (s.refine.levels() > 0) bad("-refine_radii", "refinement zones are not available on a chute");
  if (s.dim == 3 && s.model != Model::Auto && s.model != Model::ThreeD)
    bad("-model", "a chute has no symmetry plane to exploit (it is periodic): use -model 3d");
}

void validate_refinement(const Settings& s) {
  const auto& z = s.refine;
  if (!z.radii.empty() && !z.radii_outlet.empty())
    bad("-refine_radii_outlet", "give the zones' radii once: -refine_radii (m) or -refine_radii_outlet (outlet widths)");
  if (!z.radii_outlet.empty() && s.scene != "silo")
    bad("-refine_radii_outlet", "measures the zones in outlet widths: a silo scene only (use -refine_radii)");
  const bool by_outlet = !z.radii_outlet.empty();
  const auto& radii = by_outlet ? z.radii_outlet : z.radii;
  const char* name = by_outlet ? "-refine_radii_outlet" : "-refine_radii";
  for (std::size_t k = 0; k < radii.size(); ++k) {
    if (!(radii[k] > 0.0)) bad(name, fmt(radii[k]) + " must be > 0");
    if (k > 0 && !(radii[k] < radii[k - 1]))
      bad(name, "the zones nest: each radius must be smaller than the one before (" + fmt(radii[k]) + " after " +
                    fmt(radii[k - 1]) + ")");
  }
  if (!(z.band >= 0.0 && z.band <= 10.0)) bad("-refine_band", fmt(z.band) + " is outside [0, 10]");
  if (z.levels() == 0) {
    if (!z.centre.empty()) bad("-refine_centre", "needs the zones' radii (-refine_radii)");
    if (!z.neighbour_skin.empty()) bad("-refine_neighbour_skin", "needs the zones' radii (-refine_radii)");
    return;
  }
  if (!z.neighbour_skin.empty()) {
    if (static_cast<int>(z.neighbour_skin.size()) != z.levels())
      bad("-refine_neighbour_skin", std::to_string(z.neighbour_skin.size()) + " skins given for " +
                                        std::to_string(z.levels()) + " zones");
    for (int k = 1; k <= z.levels(); ++k) {
      const double skin = z.neighbour_skin[k - 1];
      if (!(skin >= 0.0 && skin <= 4.0))
        bad("-refine_neighbour_skin", fmt(skin) + " for zone " + std::to_string(k) + " is outside [0, 4]");
      if (s.pair_skin() > 0.0 && !(skin > s.neighbour_pair_skin))
        bad("-refine_neighbour_skin", fmt(skin) + " for zone " + std::to_string(k) +
                                          " is not above -neighbour_pair_skin " + fmt(s.neighbour_pair_skin));
      // No particle may list beyond the cells (edge: the bulk's list radius), at its zone's scale
      // or easing towards the coarser one's.
      for (int q = 0; q <= 64; ++q) {
        const double scale = std::ldexp(1.0, -k) * (1.0 + q / 64.0);
        if (scale * (1.0 + s.skin_at_scale(scale)) > (1.0 + s.neighbour_skin) * (1.0 + 1e-12))
          bad("-refine_neighbour_skin", fmt(skin) + " for zone " + std::to_string(k) + " lists beyond the cells' reach: " +
                                            "h/h_bulk (1 + skin) must stay within 1 + -neighbour_skin (at h/h_bulk " +
                                            fmt(scale) + ")");
      }
    }
  }
  if (!z.centre.empty() && static_cast<int>(z.centre.size()) != s.dim)
    bad("-refine_centre", std::to_string(z.centre.size()) + " coordinates given for a " + std::to_string(s.dim) +
                              "D scene");
  if (z.centre.empty() && s.scene != "silo")
    bad("-refine_centre", "is needed: only a silo has a default centre (its outlet)");
  // The finest zone should hold a few of its own particles across.
  const double finest = by_outlet ? radii.back() * s.silo.outlet_width : radii.back();
  const double fine_dx = std::ldexp(s.spacing, -z.levels());
  if (finest < 2.0 * fine_dx)
    bad(name, "the finest zone (radius " + fmt(finest) + " m) is under two of its spacings (" + fmt(fine_dx) +
                  " m) across");
}

}  // namespace

void validate(const Settings& s) {
  if (s.dim != 2 && s.dim != 3) bad("-scene_dim", std::to_string(s.dim) + " is not 2 or 3");
  if (s.scene != "column" && s.scene != "silo" && s.scene != "rings" && !s.is_chute())
    bad("-scene_type", "unknown scene '" + s.scene + "' (expected column|silo|rings|chute)");
  if (!(s.spacing > 0.0)) bad("-particle_spacing", fmt(s.spacing) + " must be > 0");
  if (!(s.h_ratio >= 0.8 && s.h_ratio <= 3.0)) bad("-kernel_h_ratio", fmt(s.h_ratio) + " is outside [0.8, 3]");
  if (!(s.neighbour_skin >= 0.0 && s.neighbour_skin <= 1.0))
    bad("-neighbour_skin", fmt(s.neighbour_skin) + " is outside [0, 1]");
  if (!(s.neighbour_pair_skin >= 0.0 && s.neighbour_pair_skin <= 1.0))
    bad("-neighbour_pair_skin", fmt(s.neighbour_pair_skin) + " is outside [0, 1]");
  if (!(s.viscosity_alpha >= 0.0)) bad("-viscosity_alpha", fmt(s.viscosity_alpha) + " must be >= 0");
  if (!(s.viscosity_beta >= 0.0)) bad("-viscosity_beta", fmt(s.viscosity_beta) + " must be >= 0");
  if (!(s.viscosity_hourglass >= 0.0 && s.viscosity_hourglass <= 10.0))
    bad("-viscosity_hourglass", fmt(s.viscosity_hourglass) + " is outside [0, 10]");
  if (s.force_correction && !s.gradient_correction)
    bad("-kernel_force_correction", "needs -kernel_gradient_correction (the correction is the velocity gradient's)");
  if (s.viscosity_hourglass_elastic && s.viscosity_hourglass == 0.0)
    bad("-viscosity_hourglass_elastic", "needs -viscosity_hourglass > 0 (hourglass control is off)");
  if (s.artificial_stress_exponent < 1 || s.artificial_stress_exponent > 8)
    bad("-artificial_stress_exponent", std::to_string(s.artificial_stress_exponent) + " is outside [1, 8]");
  if (s.artificial_stress > 1.0) bad("-artificial_stress", fmt(s.artificial_stress) + " is above 1");
  if (!(s.density_floor >= 0.0 && s.density_floor < 1.0)) bad("-density_floor", fmt(s.density_floor) + " is outside [0, 1)");
  if (!(s.ring_split_area == 0.0 || (s.ring_split_area >= 1.2 && s.ring_split_area <= 10.0)))
    bad("-ring_split_area", fmt(s.ring_split_area) + " is neither 0 (off) nor in [1.2, 10]");
  if (s.stress_filter_every < 0) bad("-stress_filter_every", "must be >= 0");
  if (!(s.gravity >= 0.0)) bad("-gravity", fmt(s.gravity) + " must be >= 0");
  if (!(s.time_end > 0.0)) bad("-time_end", fmt(s.time_end) + " must be > 0");
  // Above 1 the explicit step is unstable; allowed (with a warning) so that blow-up detection
  // can be exercised, but no further.
  if (!(s.cfl > 0.0 && s.cfl <= 10.0)) bad("-time_cfl", fmt(s.cfl) + " is outside (0, 10]");
  if (s.max_steps < 1) bad("-time_max_steps", "must be >= 1");
  if (!(s.max_particles >= 0.0)) bad("-max_particles", fmt(s.max_particles) + " must be >= 0");
  if (!(s.damping >= 0.0)) bad("-time_damping", fmt(s.damping) + " must be >= 0");
  if (!(s.rest_min_time >= 0.0)) bad("-stop_min_time", fmt(s.rest_min_time) + " must be >= 0");
  if (!(s.rest_ratio > 0.0 && s.rest_ratio < 1.0)) bad("-stop_rest_ratio", fmt(s.rest_ratio) + " is outside (0, 1)");
  if (s.series_every < 1) bad("-output_series_every", "must be >= 1");
  if (s.progress_every < 1) bad("-output_progress_every", "must be >= 1");
  if (s.output_dir.empty()) bad("-output_dir", "must not be empty");
  if (s.decomp_subcells && s.refine.levels() == 0) bad("-decomp_subcells", "partitions the sub-cells of refined runs: give refinement zones (-refine_radii*)");
  if (!(s.rebalance_threshold >= 1.0)) bad("-decomp_rebalance_threshold", fmt(s.rebalance_threshold) + " must be >= 1");
  if (s.rebalance_check_every < 1) bad("-decomp_rebalance_every", "must be >= 1");
  if (s.checkpoint_every_steps < 0) bad("-checkpoint_every_steps", "must be >= 0");
  if (!(s.checkpoint_every_time >= 0.0)) bad("-checkpoint_every_time", fmt(s.checkpoint_every_time) + " must be >= 0");
  if (!(s.checkpoint_every_wall_minutes >= 0.0))
    bad("-checkpoint_every_wall_minutes", fmt(s.checkpoint_every_wall_minutes) + " must be >= 0");
  if (s.checkpoint_keep < 0) bad("-checkpoint_keep", "must be >= 0");
  if (!(s.snapshot_every_time >= 0.0)) bad("-snapshot_every_time", fmt(s.snapshot_every_time) + " must be >= 0");
  if (!(s.relax.damping_rate >= 0.0)) bad("-relax_damping_rate", fmt(s.relax.damping_rate) + " must be >= 0");
  if (!(s.relax.force_rtol > 0.0)) bad("-relax_force_rtol", fmt(s.relax.force_rtol) + " must be > 0");
  if (!(s.relax.ke_rtol > 0.0)) bad("-relax_ke_rtol", fmt(s.relax.ke_rtol) + " must be > 0");
  if (s.relax.monitor_every < 0) bad("-relax_monitor_every", "must be >= 0");
  if (s.relax.fill_layers < 1 || s.relax.fill_layers > 1000)
    bad("-relax_fill_layers", std::to_string(s.relax.fill_layers) + " is outside [1, 1000]");
  if (!(s.relax.wall_slip >= 0.0 && s.relax.wall_slip <= 2.0))
    bad("-relax_wall_slip", fmt(s.relax.wall_slip) + " is outside [0, 2]");
  if (s.relax.wall_slip > 0.0 && s.wall != WallCondition::Coulomb)
    bad("-relax_wall_slip", "slides Coulomb walls only (-wall_condition coulomb)");
  if (s.scene == "silo") validate_silo(s);
  if (s.is_chute()) validate_chute(s);
  validate_refinement(s);
  if (s.scene == "rings") {
    const auto& g = s.rings;
    if (s.dim != 2) bad("-scene_dim", "the rings scene is plane strain (-scene_dim 2)");
    if (!(g.inner_radius >= 0.0)) bad("-rings_inner_radius", fmt(g.inner_radius) + " must be >= 0");
    if (!(g.outer_radius > g.inner_radius + 2.0 * s.spacing))
      bad("-rings_outer_radius", fmt(g.outer_radius) + " leaves fewer than two particles across the ring");
    if (!(g.gap >= 0.0)) bad("-rings_gap", fmt(g.gap) + " must be >= 0");
    if (!(g.speed >= 0.0)) bad("-rings_speed", fmt(g.speed) + " must be >= 0");
    return;
  }
  if (s.scene != "column") return;
  const auto& c = s.column;
  if (c.cylinder()) {
    if (s.dim != 3)
      bad("-column_shape", "cylinder needs -scene_dim 3 (its 2D model is -model axisymmetric)");
    if (c.right_wall) bad("-column_right_wall", "confines a box column only (a confined cylinder is a silo)");
    if (!(c.radius > 0.0)) bad("-column_radius", fmt(c.radius) + " must be > 0");
    if (!(c.height > 0.0)) bad("-column_height", fmt(c.height) + " must be > 0");
    if (c.radius < 2.0 * s.spacing || c.height < 2.0 * s.spacing)
      bad("-particle_spacing", fmt(s.spacing) + " leaves fewer than two particles across the column");
    if (!(c.domain_radius >= c.radius))
      bad("-column_domain_radius", fmt(c.domain_radius) + " is smaller than -column_radius");
    return;
  }
  if (!(c.length > 0.0)) bad("-column_length", fmt(c.length) + " must be > 0");
  if (!(c.height > 0.0)) bad("-column_height", fmt(c.height) + " must be > 0");
  if (s.dim == 3 && !(c.width > 0.0)) bad("-column_width", fmt(c.width) + " must be > 0");
  if (c.length < 2.0 * s.spacing || c.height < 2.0 * s.spacing || (s.dim == 3 && c.width < 2.0 * s.spacing))
    bad("-particle_spacing", fmt(s.spacing) + " leaves fewer than two particles across the column");
  if (!(c.domain_length >= c.length)) bad("-column_domain_length", fmt(c.domain_length) + " is shorter than -column_length");
}

}  // namespace gransph
