/**
 * @file
 * The adapters from a run's parameters to its components (io/material_parameters.h).
 */

#include <thrombosim/assembly/boundary_conditions.h>
#include <thrombosim/assembly/discretisation.h>
#include <thrombosim/assembly/initial_state.h>
#include <thrombosim/base/exceptions.h>
#include <thrombosim/base/load_curve.h>
#include <thrombosim/io/material_parameters.h>

#include <algorithm>
#include <string>
#include <vector>

namespace thrombosim
{
  materials::ReactiveFibreParameters
  reactive_fibre_parameters(const Parameters &p)
  {
    materials::ReactiveFibreParameters r = p.thrombus.matrix;
    r.phi_s0                             = p.material.phi_s0;
    return r;
  }



  physics::MixtureMaterial::Settings
  material_settings(const Parameters &p)
  {
    physics::MixtureMaterial::Settings s;
    s.ground_mu      = p.material.mu;
    s.ground_lambda  = p.material.lambda;
    s.wall_mu        = p.solid_region.mu;
    s.wall_lambda    = p.solid_region.lambda;
    s.wall_law       = p.solid_region.law == Parameters::SolidRegion::Law::decoupled_neo_hookean ?
                         physics::MixtureMaterial::Settings::WallLaw::decoupled_neo_hookean :
                         physics::MixtureMaterial::Settings::WallLaw::neo_hookean;
    s.wall_decoupled = p.solid_region.decoupled;
    s.wall_axis      = p.axisymmetric ? 1 : 2;
    s.phi_s0         = p.material.phi_s0;
    s.active_stress  = p.thrombus.active_stress;
    s.transport.permeability = p.material.permeability;
    s.transport.R_theta      = p.solutes.gas_constant * p.solutes.temperature;
    s.transport.R_theta_Phi  = s.transport.R_theta * p.solutes.osmotic_coefficient;
    for (const auto &sol : p.solutes.list)
      {
        physics::SoluteTransport st;
        st.diffusivity = sol.diffusivity;
        st.d_free      = sol.d_free;
        s.transport.solutes.push_back(st);
        s.solute_names.push_back(sol.name);
      }
    s.plasmin_concentration    = p.thrombus.plasmin_concentration;
    s.fibroblast_concentration = p.thrombus.fibroblast_concentration;
    if (p.thrombus.fibres)
      {
        s.fibres = reactive_fibre_parameters(p);
        for (unsigned int k = 0; k < p.solutes.list.size(); ++k)
          {
            if (p.solutes.list[k].name == p.thrombus.plasmin_solute)
              s.plasmin_index = k;
            if (p.solutes.list[k].name == p.thrombus.fibroblast_solute)
              s.fibroblast_index = k;
          }
      }
    return s;
  }



  void
  add_stage_curves(const Parameters &p, LoadCurveRegistry &curves)
  {
    double t = p.start_time();
    for (const Parameters::Stage &st : p.stages)
      {
        for (const auto &[name, T] : st.ramps)
          {
            if (curves.has(name))
              throw InputError("Stages/List: stage '" + st.name + "' ramps '" + name +
                               "', which Load curves/Curves or another stage defines already");
            curves.add(name, LoadCurve({{t, 0.}, {t + T, 1.}}));
          }
        for (const std::string &name : st.switch_on)
          {
            if (curves.has(name))
              throw InputError("Stages/List: stage '" + st.name + "' switches on '" + name +
                               "', which Load curves/Curves or another stage defines already");
            curves.add(name, LoadCurve({{t, 0.}, {t, 1.}}));
          }
        for (const std::string &solute : st.set_solutes)
          {
            bool found = false;
            for (const auto &sol : p.solutes.list)
              found = found || sol.name == solute;
            if (!found)
              throw InputError("Stages/List: stage '" + st.name + "' sets solute '" + solute +
                               "', which is not in Solutes/Names");
          }
        t += st.duration;
      }
  }



  double
  reaction_step(const Parameters &p, const double t_old, const double t_new)
  {
    double dt = std::max(0., t_new - std::max(t_old, p.thrombus.reactions_start));
    double t  = p.start_time();
    for (const Parameters::Stage &st : p.stages)
      {
        if (st.reactions)
          dt += std::max(0., std::min(t_new, t + st.duration) - std::max(t_old, t));
        t += st.duration;
      }
    return dt;
  }



  TimeStepper::Settings
  run_time_settings(const Parameters &p, const LoadCurveRegistry &curves)
  {
    TimeStepper::Settings ts = p.time; // the Time section's stepper settings
    ts.start_time            = p.start_time();
    // Below ten times Newton's update tolerance an error estimate is the solves' noise.
    ts.error_floor = 10. * p.newton.update_tolerance;
    for (const double b : curves.all_breakpoints())
      ts.must_points.push_back(b);
    if (p.thrombus.fibres && p.thrombus.reactions_start > 0.)
      ts.must_points.push_back(p.thrombus.reactions_start);
    double t = ts.start_time;
    for (const Parameters::Stage &st : p.stages)
      {
        TimeStepper::Settings::Segment g;
        g.start        = t;
        g.end          = t + st.duration;
        g.initial_step = st.initial_step > 0. ? st.initial_step : p.time.initial_step;
        g.max_step     = st.max_step > 0. ? st.max_step : p.time.max_step;
        ts.segments.push_back(g);
        t += st.duration;
      }
    if (!p.stages.empty())
      {
        // The evolution after the stages starts afresh, with the Time section's steps.
        TimeStepper::Settings::Segment g;
        g.start        = 0.;
        g.end          = p.time.end_time;
        g.initial_step = p.time.initial_step;
        g.max_step     = p.time.max_step;
        ts.segments.push_back(g);
      }
    return ts;
  }



  TimeLoop::Settings
  time_loop_settings(const Parameters &p, const LoadCurveRegistry &curves)
  {
    TimeLoop::Settings settings;
    settings.stepper   = run_time_settings(p, curves);
    settings.max_steps = p.time.max_steps;
    for (const Parameters::Stage &stage : p.stages)
      settings.stage_durations.push_back(stage.duration);
    return settings;
  }



  void
  read_load_curves(const Parameters &p, LoadCurveRegistry &curves)
  {
    try
      {
        curves.parse(p.load_curves);
      }
    catch (const InputError &e)
      {
        throw InputError(std::string("Load curves/Curves: ") + e.what());
      }
    add_stage_curves(p, curves);
  }



  void
  check_active_stress_curve(const Parameters &p, const LoadCurveRegistry &curves)
  {
    if (!curves.has(p.thrombus.active_stress_curve))
      throw InputError("Thrombus/Active stress curve: '" + p.thrombus.active_stress_curve +
                       "' is not defined in 'Load curves/Curves'");
  }



  DiscretisationSpaces
  discretisation_spaces(const Parameters &p)
  {
    DiscretisationSpaces s;
    s.degree_u      = p.fe.degree_u;
    s.degree_p      = p.fe.degree_p;
    s.degree_c      = p.fe.degree_c;
    s.solid_regions = p.mesh.solid_regions;
    s.three_field_wall =
      p.solid_region.formulation == Parameters::SolidRegion::Formulation::three_field;
    return s;
  }



  BoundaryContext
  boundary_context(const Parameters &p)
  {
    BoundaryContext c;
    for (const auto &sol : p.solutes.list)
      c.solutes.push_back({sol.name, sol.held_fixed, sol.initial});
    c.interface_id = p.mesh.interface_id;
    c.axis_scale   = p.mesh.outer_radius;
    return c;
  }



  std::vector<SoluteStart>
  solute_starts(const Parameters &p)
  {
    std::vector<SoluteStart> starts;
    for (const Parameters::Solute &sol : p.solutes.list)
      {
        SoluteStart s;
        s.initial           = sol.initial;
        s.initial_by_region = sol.initial_by_region;
        for (const Parameters::Stage &st : p.stages)
          for (const std::string &name : st.set_solutes)
            s.set_by_stage = s.set_by_stage || name == sol.name;
        starts.push_back(s);
      }
    return starts;
  }
} // namespace thrombosim
