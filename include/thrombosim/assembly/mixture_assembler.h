#pragma once

/**
 * @file
 * The residual and the exact Jacobian of the mixture problem (MODEL.md section 2), cell by
 * cell and face by face, in Total Lagrangian form with backward Euler:
 *
 *   R_u = int P : Grad du dV + int p_n J F^-T N . du dA,           P = F S + P_fluid,
 *   R_f = int df [s_f - s_f,n] - dt Grad df . W_f dV + dt int df q_f dA,
 *
 * for the fluid (s = J - phi_s, W the referential Darcy flux) and each solute
 * (s = (J - phi_s) c, W its referential flux). The point terms come from the run's
 * MixtureMaterial with their exact derivatives. Also the one loop over the quadrature points
 * of the converged state (for_each_point) behind the history commit, the amounts and the
 * output, and the quadrature-point history itself.
 *
 * Solid-only cells with the decoupled neo-Hookean wall law (the venous wall, MODEL.md
 * section 7) are assembled by the condensed three-field kernel of assembly/wall_cell.h
 * (or its plain displacement variant) instead of the point loop; their points report the
 * kernel's Cauchy stress (J^-1 F S_iso F^T + pbar I, the condensed pbar) in for_each_point.
 */

#include <deal.II/base/quadrature_point_data.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/hp/fe_values.h>
#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/trilinos_sparse_matrix.h>
#include <deal.II/lac/trilinos_vector.h>
#include <deal.II/lac/vector.h>

#include <thrombosim/assembly/boundary_conditions.h>
#include <thrombosim/assembly/discretisation.h>
#include <thrombosim/assembly/wall_cell.h>
#include <thrombosim/materials/fibre_family.h>
#include <thrombosim/physics/mixture_material.h>
#include <thrombosim/physics/point_state.h>

#include <memory>
#include <string>
#include <vector>

namespace thrombosim
{
  /** What the residual of one step depends on besides the state. */
  struct StepData
  {
    double time = 0.;
    /** The weight of the fluxes and supplies: the step, or BDF2's dt_eff (base/time_integrator.h).
     */
    double dt = 1.;
    /**
     * The storage S enters as S - (a_n S_n - a_nm1 S_{n-1}) (base/time_integrator.h), written
     * as its differences (S - S_n) - a_nm1 (S_n - S_{n-1}) (a_n = 1 + a_nm1), so that a
     * constant storage gives exactly 0 whatever the step ratio (BDF2's weights are not exact
     * in floating point).
     */
    double    a_nm1       = 0.;
    double    reaction_dt = 0.; // the part of the step with reactions on
    double    T_a         = 0.; // the active tension at time
    FaceLoads loads;
  };

  /** What MixtureAssembler::assemble computes. */
  struct AssemblyOptions
  {
    /** Also the Jacobian dR/dstate (into the matrix given). */
    bool with_matrix = false;
    /** Distributed with the current constraints; false: the plain sums (boundary reports). */
    bool apply_constraints = true;

    /** The residual's plain sums, without constraints (boundary reports, diagnostics). */
    static AssemblyOptions
    unconstrained()
    {
      AssemblyOptions options;
      options.apply_constraints = false;
      return options;
    }
  };

  /** How MixtureAssembler::for_each_point evaluates the points of the converged state. */
  struct PointLoop
  {
    /** The fibres react over this time [s] (0: the stored history as it is). */
    double reaction_dt = 0.;
    /** The active tension [MPa]. */
    double T_a = 0.;
    /** The fibres leave their end-of-step values in the trial block. */
    bool write_trial = false;
    /** Wall points carry the three-field kernel's stress (the output); else it is not run. */
    bool wall_stress = false;

    /** The step's end: the fibres react over its reaction part, into the trial block. */
    static PointLoop
    step_end(const StepData &step)
    {
      PointLoop loop;
      loop.reaction_dt = step.reaction_dt;
      loop.T_a         = step.T_a;
      loop.write_trial = true;
      return loop;
    }
  };

  template <int dim>
  class MixtureAssembler
  {
  public:
    using Vector = dealii::TrilinosWrappers::MPI::Vector;

    MixtureAssembler(const Discretisation<dim>      &disc,
                     const physics::MixtureMaterial &material,
                     const BoundaryConditions<dim>  &bcs);

    /** Every locally owned cell's point histories, at the state of t = 0. */
    void
    setup_history(const std::vector<double> &initial_concentrations);

    /**
     * residual = -R(state) (and, with @p options.with_matrix, jacobian = dR/dstate),
     * distributed with the current constraints if @p options.apply_constraints, else the
     * plain sums (boundary reports). Throws PhysicsError on every rank if any point is
     * inadmissible.
     */
    void
    assemble(const Vector                           &state,
             Vector                                 &residual,
             const StepData                         &step,
             const AssemblyOptions                  &options,
             dealii::TrilinosWrappers::SparseMatrix *jacobian = nullptr);

    /**
     * Evaluates the converged state @p ghosted at every quadrature point of the locally owned
     * cells that @p select accepts and calls point(cell, fv, q, values, e, history) there,
     * then cell_done(cell) after each cell, the points evaluated as @p loop says (the
     * reaction step, the active tension, the trial block, the wall's stress).
     */
    template <typename Select, typename Point, typename CellDone>
    void
    for_each_point(const Vector    &ghosted,
                   const Select    &select,
                   const Point     &point,
                   const CellDone  &cell_done,
                   const PointLoop &loop);

    /** True if @p cell is assembled by the wall kernel (a solid cell of the decoupled law). */
    bool
    is_wall(const typename dealii::DoFHandler<dim>::active_cell_iterator &cell) const
    {
      return wall_kernel && disc.is_solid(cell);
    }

    /** Commits every point's history to the converged state; returns the fibre memory. */
    materials::HistoryMemory
    commit_history(const Vector &ghosted,
                   const double  react_dt,
                   const double  T_a,
                   double       &n_points);

    /**
     * Everything at one point from the FE values of the fields there (dim-vectors, embedded
     * into 3D with the hoop terms at radius R).
     */
    void
    evaluate_point(const dealii::Vector<double>              &values,
                   const std::vector<dealii::Tensor<1, dim>> &gradients,
                   const double                               R,
                   const physics::PointRequest               &request,
                   physics::PointEvaluation                  &e) const;

    const physics::PointHistory &
    point_history(const typename dealii::Triangulation<dim>::cell_iterator &cell,
                  const unsigned int                                        q) const
    {
      return *history.get_data(cell)[q];
    }

    /** The same, to restore it from a checkpoint (io/checkpoint.h). */
    physics::PointHistory &
    point_history(const typename dealii::Triangulation<dim>::cell_iterator &cell,
                  const unsigned int                                        q)
    {
      return *history.get_data(cell)[q];
    }

  private:
    const Discretisation<dim>      &disc;
    const physics::MixtureMaterial &material;
    const BoundaryConditions<dim>  &bcs;
    dealii::CellDataStorage<typename dealii::Triangulation<dim>::cell_iterator,
                            physics::PointHistory>
      history;

    /** The wall's cell kernel, built once in setup_history (null: no decoupled wall law). */
    std::unique_ptr<const assembly::WallCell<dim>> wall_kernel;
    /** Work arrays of the wall cells, reused from cell to cell. */
    struct WallScratch
    {
      assembly::WallCellData<dim> data;
      assembly::WallCellResult    result;
      std::vector<unsigned int>   u_dofs;
      std::vector<double>         u_values;
      dealii::Vector<double>      dof_values;
    };

    /**
     * Everything one thread needs to assemble a cell: the FE values on cells and faces, the
     * point values and gradients of the fields, per-dof shape data and the wall kernel's
     * arrays. Reused from cell to cell (no allocation per cell); the assembly loop gives each
     * thread its own copy (deal.II's WorkStream), for_each_point uses main_scratch.
     */
    struct Scratch
    {
      Scratch(const Discretisation<dim> &disc);
      Scratch(const Scratch &other);

      const Discretisation<dim>                       &disc;
      dealii::hp::FEValues<dim>                        cell_values;
      dealii::hp::FEFaceValues<dim>                    face_values;
      std::vector<dealii::Vector<double>>              vals;  // field values at the points
      std::vector<std::vector<dealii::Tensor<1, dim>>> grads; // and their gradients
      std::vector<unsigned int>                        comp;  // component of each dof
      std::vector<double>                              N_val; // shape values at a point
      std::vector<dealii::Tensor<1, 3>>                gradN; // 3D-embedded shape gradients
      std::vector<double>                              Dj;    // d out / d dof_j
      physics::PointEvaluation                         e;
      std::vector<dealii::Vector<double>>              face_vals;
      std::vector<std::vector<dealii::Tensor<1, dim>>> face_grads;
      WallScratch                                      wall;
    };
    /** What one cell hands to the global matrix and residual. */
    struct CellCopy
    {
      dealii::FullMatrix<double>                   matrix;
      dealii::Vector<double>                       rhs;
      std::vector<dealii::types::global_dof_index> dofs;
      bool                                         failed = false;
      std::string                                  failure;
    };
    /** The serial loops' work arrays (for_each_point), built on first use. */
    std::unique_ptr<Scratch> main_scratch;
    Scratch &
    serial_scratch();

    /**
     * Runs the wall kernel on @p cell (@p fv reinit'ed there) at @p state_ghosted: the result
     * lands in @p ws.result. Every dof of a solid cell is a u dof (FE_Q^dim + FE_Nothing), so
     * the kernel's dof j is the cell's dof j.
     */
    void
    evaluate_wall_cell(const typename dealii::DoFHandler<dim>::active_cell_iterator &cell,
                       const dealii::FEValues<dim>                                  &fv,
                       const Vector                                                 &state_ghosted,
                       const bool                                                    with_tangent,
                       WallScratch                                                  &ws) const;

    /**
     * Replaces the point stress of @p e by the wall kernel's Cauchy stress at point @p q of
     * the last evaluate_wall_cell() into @p ws: S = J F^-1 sigma F^-T, so that J^-1 F S F^T =
     * sigma.
     */
    static void
    set_wall_stress(const unsigned int q, const WallScratch &ws, physics::PointEvaluation &e);

    /** One cell's residual and matrix (the matrix only @p with_matrix). */
    void
    assemble_cell(const typename dealii::DoFHandler<dim>::active_cell_iterator &cell,
                  const Vector                                                 &state_ghosted,
                  const bool                                                    with_matrix,
                  const StepData                                               &step,
                  Scratch                                                      &sc,
                  dealii::FullMatrix<double>                                   &cell_matrix,
                  dealii::Vector<double>                                       &cell_rhs);

    /**
     * The matrix terms of one quadrature point (point data in scratch): the linearised first
     * Piola stress against the u test functions, the storage and flux derivatives against
     * the fluid and solute ones.
     */
    void
    add_point_matrix(const unsigned int          n,
                     const unsigned int          nx,
                     const unsigned int          no,
                     const double                R,
                     const double                w,
                     const double                dt,
                     Scratch                    &sc,
                     dealii::FullMatrix<double> &cell_matrix) const;

    /** One cell's boundary terms: the face term of each kind with a load on a face. */
    void
    assemble_faces(const typename dealii::DoFHandler<dim>::active_cell_iterator &cell,
                   const Vector                                                 &state_ghosted,
                   const bool                                                    with_matrix,
                   const StepData                                               &step,
                   Scratch                                                      &sc,
                   dealii::FullMatrix<double>                                   &cell_matrix,
                   dealii::Vector<double>                                       &cell_rhs) const;
  };

  /** Sizes @p vals and @p grads for @p nq points of @p n_comp components (no-op if they fit). */
  template <int dim>
  void
  resize_point_data(const unsigned int                                nq,
                    const unsigned int                                n_comp,
                    std::vector<dealii::Vector<double>>              &vals,
                    std::vector<std::vector<dealii::Tensor<1, dim>>> &grads)
  {
    if (vals.size() != nq || (nq > 0 && vals[0].size() != n_comp))
      vals.assign(nq, dealii::Vector<double>(n_comp));
    if (grads.size() != nq || (nq > 0 && grads[0].size() != n_comp))
      grads.assign(nq, std::vector<dealii::Tensor<1, dim>>(n_comp));
  }



  template <int dim>
  template <typename Select, typename Point, typename CellDone>
  void
  MixtureAssembler<dim>::for_each_point(const Vector    &ghosted,
                                        const Select    &select,
                                        const Point     &point,
                                        const CellDone  &cell_done,
                                        const PointLoop &loop)
  {
    Scratch                                          &sc           = serial_scratch();
    dealii::hp::FEValues<dim>                        &hp_fe_values = sc.cell_values;
    std::vector<dealii::Vector<double>>              &vals         = sc.vals;
    std::vector<std::vector<dealii::Tensor<1, dim>>> &grads        = sc.grads;
    physics::PointEvaluation                          e;
    for (const auto &cell : disc.dof_handler.active_cell_iterators())
      if (cell->is_locally_owned() && select(cell))
        {
          hp_fe_values.reinit(cell);
          const dealii::FEValues<dim> &fv = hp_fe_values.get_present_fe_values();
          const unsigned int           nq = fv.n_quadrature_points;
          resize_point_data<dim>(nq, disc.n_components, vals, grads);
          fv.get_function_values(ghosted, vals);
          fv.get_function_gradients(ghosted, grads);
          const auto hist = history.get_data(cell);
          // The wall kernel's stress only where it is read (the output).
          const bool wall = loop.wall_stress && is_wall(cell);
          if (wall)
            evaluate_wall_cell(cell, fv, ghosted, false, sc.wall);
          for (unsigned int q = 0; q < nq; ++q)
            {
              physics::PointRequest request;
              request.history     = hist[q].get();
              request.reaction_dt = loop.reaction_dt;
              request.T_a         = loop.T_a;
              request.write_trial = loop.write_trial;
              request.solid       = disc.is_solid(cell);
              evaluate_point(vals[q], grads[q], fv.quadrature_point(q)[0], request, e);
              if (wall)
                set_wall_stress(q, sc.wall, e);
              point(cell, fv, q, vals[q], e, *hist[q]);
            }
          cell_done(cell);
        }
  }
} // namespace thrombosim
