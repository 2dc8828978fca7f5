#pragma once

/**
 * @file
 * The parameters of a run. Each group declares its own subsection of the parameter file with a
 * range pattern and the unit in its help text; parse() reads them back into plain structs so
 * that nothing downstream compares strings in a loop.
 *
 * This header is deliberately light (no deal.II): the application and the tests include it.
 */

#include <thrombosim/assembly/boundary_condition_settings.h>
#include <thrombosim/base/time_loop.h>
#include <thrombosim/materials/decoupled_neo_hookean_parameters.h>
#include <thrombosim/materials/reactive_fibre_parameters.h>
#include <thrombosim/solvers/jacobian_reuse.h>

#include <array>
#include <memory>
#include <string>
#include <vector>

namespace dealii
{
  class ParameterHandler;
}

namespace thrombosim
{
  class ParameterVisitor;
}

namespace thrombosim::materials
{
  class TransportLaw;
}

namespace thrombosim::mesh
{
  class Generator;
}

namespace thrombosim
{
  struct ProbePoint
  {
    std::string           name;
    std::array<double, 3> x{{0., 0., 0.}};
  };

  struct Parameters
  {
    // Problem
    bool axisymmetric = false;
    /** Declares (or reads) the section Problem. */
    void
    problem_parameters(ParameterVisitor &v);

    struct Mesh
    {
      /** Mesh/Type: the name of one of mesh::mesh_types() (the default: the registry's first). */
      std::string type;
      /** That type's mesh with its parameters (mesh/mesh_type.h). */
      std::shared_ptr<const mesh::Generator> generator;
      /**
       * Mesh/Outer radius (of the radial types), whatever the type: the length scale of the
       * axis tolerance of the axisymmetric boundary conditions.
       */
      double       outer_radius = 1.;
      unsigned int refinements  = 0;
      /** Refuse a mesh whose estimated memory exceeds the machine's (Mesh/Check size). */
      bool   check_size = true;
      double distortion = 0.;
      /** Material ids set by box: (id, lower corner, upper corner), applied to cell centres. */
      struct RegionBox
      {
        unsigned int          id = 0;
        std::array<double, 3> lo{{0., 0., 0.}}, hi{{0., 0., 0.}};
      };
      std::vector<RegionBox>    region_boxes;
      std::vector<unsigned int> solid_regions;      // material ids with u only (a vessel wall)
      unsigned int              interface_id = 100; // names the mixture/solid interface

      /**
       * Declares (or reads) what every type shares, in the current section (Mesh): Global
       * refinements, Check size, Distortion, Region boxes, Solid regions, Interface id.
       */
      void
      shared_parameters(ParameterVisitor &v);
    } mesh;

    /**
     * The solid-only regions' material: compressible neo-Hookean (mu, lambda) or the
     * decoupled neo-Hookean venous wall with axial prestretch (MODEL.md section 7) in a
     * three-field or a plain displacement element.
     */
    struct SolidRegion
    {
      double mu     = 0.1;
      double lambda = 0.4;
      enum class Law
      {
        neo_hookean,
        decoupled_neo_hookean
      } law = Law::neo_hookean;
      /** G, K, lambda^z of Law = decoupled neo-Hookean. */
      materials::DecoupledNeoHookeanParameters decoupled;
      enum class Formulation
      {
        three_field,
        displacement
      } formulation = Formulation::three_field;

      /** Subsection Solid region of the current section (Material). */
      void
      parameters(ParameterVisitor &v);
    } solid_region;

    struct FiniteElement
    {
      unsigned int degree_u = 2;
      unsigned int degree_p = 1;
      unsigned int degree_c = 1;

      /** Declares (or reads) the section; the defaults are the initial values above. */
      void
      parameters(ParameterVisitor &v);
    } fe;

    /** One solute (MODEL.md sections 1, 2, 5). */
    struct Solute
    {
      std::string name;
      double      molar_mass = 80.; // kDa = ug/nmol
      /** d(J, b, phi_s) (Diffusivity law, d0, d1 ...), mm^2/s. */
      std::shared_ptr<const materials::TransportLaw> diffusivity;
      double d_free  = 0.; // mm^2/s; 0 on input means the reference value of d
      double initial = 0.; // nmol/mm^3
      std::vector<std::pair<unsigned int, double>> initial_by_region; // (material id, c)
      bool held_fixed = false; // c = initial everywhere, always

      /** Declares (or reads) subsection <name> of Solutes (the current section). */
      void
      parameters(ParameterVisitor &v);
    };

    struct Solutes
    {
      std::vector<Solute> list;
      double              gas_constant        = 8.314e-6; // N mm/(nmol K)
      double              temperature         = 310.;     // K
      double              osmotic_coefficient = 1.;

      /** Names, Gas constant, Temperature, Osmotic coefficient, in the current section. */
      void
      parameters(ParameterVisitor &v);
    } solutes;

    struct Material
    {
      double mu     = 0.0038;
      double lambda = 0.058;
      /** Solid volume fraction; its default is the fibre matrix's (Table 1: 0.2). */
      double phi_s0 = materials::ReactiveFibreParameters().phi_s0;
      /** k(J, b, phi_s) (Permeability/Law, p0, p1 ...), mm^4/(N s). */
      std::shared_ptr<const materials::TransportLaw> permeability;

      /** Solid volume fraction and Ground substance, in the current section (Material). */
      void
      parameters(ParameterVisitor &v);
      /** Subsection Permeability: the law and its parameters. */
      void
      permeability_parameters(ParameterVisitor &v);
    } material;

    /**
     * The thrombus material of the mixture cells: fibrin and collagen on the microsphere with
     * their kinetics (materials/reactive_fibre_parameters.h), and the active platelet stress
     * (MODEL.md sections 3, 4). parameters() declares (or reads) the section Thrombus with its
     * subsections Fibrin and Collagen, each default the member's initial value.
     */
    struct Thrombus
    {
      bool fibres = false;
      /** The fibres' laws and kinetics; its phi_s0 is set from Material/Solid volume fraction. */
      materials::ReactiveFibreParameters matrix;
      double                             reactions_start = 0.; // s; reactions off before
      std::string                        plasmin_solute;       // a name of Solutes/Names, or empty
      std::string                        fibroblast_solute;
      double      plasmin_concentration    = 0.; // used without a plasmin solute
      double      fibroblast_concentration = 0.;
      double      active_stress            = 0.; // T^a, MPa
      std::string active_stress_curve;

      void
      parameters(ParameterVisitor &v);
    } thrombus;

    /**
     * The material-point driver (thrombosim point): per axis x, y, z of a diagonal F either a
     * prescribed stretch or a prescribed Cauchy normal stress; or a full prescribed F.
     */
    struct PointDriver
    {
      std::array<std::string, 3> mode{{"stretch", "stretch", "stress"}};
      std::array<double, 3>      value{{1., 1., 0.}};
      std::array<std::string, 3> curve;
      std::vector<double>        deformation_gradient; // 9 values, row-major; empty: by axis
      std::string                deformation_curve;
      std::string                plasmin_curve, fibroblast_curve;
      std::string                output_file = "point.csv";

      /**
       * Declares (or reads) the section; the defaults are the initial values above. Each Axis
       * entry 'mode value [curve]' is written from mode, value and curve, and parse_parameters()
       * parses it back, as it does the Deformation gradient's list.
       */
      void
      parameters(ParameterVisitor &v);
    } point;

    /**
     * The Time section: the adaptive stepper's settings as they are (base/time_stepper.h owns
     * their defaults; run_time_settings() adds the start time, the must-points of the curves
     * and the stages' segments) and the guard on the number of steps (base/time_loop.h).
     */
    struct Time : TimeStepper::Settings
    {
      unsigned int max_steps = TimeLoop::Settings().max_steps; // a run that needs more is refused

      /** Declares (or reads) the section; the defaults are the initial values above. */
      void
      parameters(ParameterVisitor &v);
    } time;

    /**
     * One stage before the evolution (MODEL.md section 7: blood pressure, platelets,
     * perfusion): the stages run one after the other before t = 0, so that the evolution
     * starts at t = 0 (day 0). Reactions are off in a stage unless it says otherwise.
     */
    struct Stage
    {
      std::string name;
      double      duration     = 0.; // s
      double      initial_step = 0.; // s; 0: Time/Initial step
      double      max_step     = 0.; // s; 0: Time/Maximum step
      /** Load curves the stage defines: 0 before it, ramped to 1 over the time given, held. */
      std::vector<std::pair<std::string, double>> ramps;
      /** Load curves the stage defines as switched on (0 -> 1) at its start. */
      std::vector<std::string> switch_on;
      /** Solutes set to their initial concentration in the mixture at the stage start. */
      std::vector<std::string> set_solutes;
      bool                     reactions = false;
    };
    std::vector<Stage> stages;

    /** When the first stage starts: minus the sum of the stage durations (0 without). */
    double
    start_time() const
    {
      double t = 0.;
      for (const Stage &s : stages)
        t -= s.duration;
      return t;
    }

    struct Newton
    {
      unsigned int max_iterations     = 15;
      double       residual_tolerance = 1e-8;
      double       update_tolerance   = 1e-8;
      double       absolute_residual  = 1e-13;
      bool         line_search        = true;
      /** When the Jacobian and its factorisation are kept (solvers/jacobian_reuse.h). */
      JacobianReuse jacobian_reuse;

      /** Declares (or reads) the section; the defaults are the initial values above. */
      void
      parameters(ParameterVisitor &v);
    } newton;

    struct LinearSolver
    {
      std::string  type                   = "auto";
      double       tolerance              = 1e-10;
      unsigned int max_iterations         = 2000;
      unsigned int amg_above              = 40000;   // auto: unknowns above which amg is used (3D)
      unsigned int amg_above_axisymmetric = 1000000; // the same in axisymmetry
      bool         amg_reuse              = true;
      bool         amg_p_multigrid        = true; // Amg displacements = p-multigrid (else amg)

      /** Declares (or reads) the section; the defaults are the initial values above. */
      void
      parameters(ParameterVisitor &v);
    } solver;

    std::string load_curves;

    BoundaryConditionSettings bc; // by kind (assembly/boundary_condition_settings.h)

    struct Output
    {
      std::string               directory = "output";
      bool                      vtu       = true;
      unsigned int              vtu_every = 1;
      std::vector<ProbePoint>   probes;
      std::vector<unsigned int> boundary_reports;
      bool                      progress = true;

      /** Declares (or reads) the section; the defaults are the initial values above. */
      void
      parameters(ParameterVisitor &v);
    } output;

    /** Checkpoints of the run's state for a restart (io/checkpoint.h, doc/running.md). */
    struct Checkpoint
    {
      unsigned int every_steps   = 0;    // 0: not by step count
      double       every_seconds = 900.; // wall time; 0: not by wall time
      bool         must_points   = true;
      unsigned int keep          = 2;

      /** Declares (or reads) the section; the defaults are the initial values above. */
      void
      parameters(ParameterVisitor &v);
    } checkpoint;

    unsigned int
    dim() const
    {
      return axisymmetric ? 2 : 3;
    }
  };

  /** One parameter as the reference lists it. */
  struct ParameterDescription
  {
    std::string section, name, default_value, allowed, help;
    /**
     * Declared by its owner's parameters() (base/parameter_visitor.h), the default the
     * member's initial value; false: declared with a literal default (a second one).
     */
    bool by_owner = false;
  };

  /** Every parameter, in declaration order. */
  std::vector<ParameterDescription>
  parameter_descriptions();

  /** Declares every parameter of thrombosim in @p prm, with a subsection per solute. */
  void
  declare_parameters(dealii::ParameterHandler &prm, const std::vector<std::string> &solutes = {});

  /** Reads the values back; throws InputError on malformed list entries. */
  Parameters
  parse_parameters(dealii::ParameterHandler &prm);

  /**
   * Reads @p file (or, if @p is_text, the parameter text itself), then applies each override
   * "Section/Sub/Name=value". Throws InputError with one clear message naming the file, the
   * line or the parameter, the bad value and what is allowed.
   */
  Parameters
  read_parameters(dealii::ParameterHandler       &prm,
                  const std::string              &file_or_text,
                  const bool                      is_text,
                  const std::vector<std::string> &overrides);
} // namespace thrombosim
