/**
 * @file
 * The finite-strain mixture problem: a fluid-saturated porous solid (MODEL.md sections 1, 2, 5)
 * in Total Lagrangian form, with unknowns u (FE_Q(k_u)^dim) and p-tilde (FE_Q(k_p)).
 *
 *   Div P = 0,                P = F S - p J F^-T,
 *   (J - phi_r^s)^. + Div W = 0,   W = -K Grad p-tilde,  K = J F^-1 k F^-T,
 *
 * discretised in time by backward Euler and solved by Newton's method with the exact
 * consistent Jacobian. The residual of the fluid equation is multiplied by the step dt:
 *
 *   R_u = int P : Grad du dV + int p_n J F^-T N . du dA,
 *   R_p = int dp [(J - phi_s) - (J_n - phi_s_n)] + dt Grad dp . K Grad p dV + dt int dp q dA.
 *
 * Axisymmetric runs use dim = 2 with x = r, y = z: every point quantity is a 3x3 tensor whose
 * third index is the hoop direction, F_tt = 1 + u_r / R, and integrals carry 2 pi R.
 */

#include <deal.II/base/conditional_ostream.h>
#include <deal.II/base/data_out_base.h>
#include <deal.II/base/function.h>
#include <deal.II/base/index_set.h>
#include <deal.II/base/mpi.h>
#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/base/quadrature_point_data.h>
#include <deal.II/base/symmetric_tensor.h>
#include <deal.II/base/tensor.h>
#include <deal.II/base/timer.h>
#include <deal.II/base/utilities.h>
#include <deal.II/differentiation/ad.h>
#include <deal.II/distributed/tria.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/dofs/dof_renumbering.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_nothing.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_system.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/fe/mapping_q.h>
#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/grid_in.h>
#include <deal.II/grid/grid_tools.h>
#include <deal.II/grid/manifold_lib.h>
#include <deal.II/grid/tria.h>
#include <deal.II/hp/fe_collection.h>
#include <deal.II/hp/fe_values.h>
#include <deal.II/hp/mapping_collection.h>
#include <deal.II/hp/q_collection.h>
#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/sparsity_tools.h>
#include <deal.II/lac/trilinos_precondition.h>
#include <deal.II/lac/trilinos_solver.h>
#include <deal.II/lac/trilinos_sparse_matrix.h>
#include <deal.II/lac/trilinos_vector.h>
#include <deal.II/lac/vector.h>
#include <deal.II/numerics/vector_tools.h>

#include <thrombosim/base/exceptions.h>
#include <thrombosim/base/load_curve.h>
#include <thrombosim/base/text.h>
#include <thrombosim/base/time_stepper.h>
#include <thrombosim/io/output_files.h>
#include <thrombosim/io/parameters.h>
#include <thrombosim/materials/kinetics.h>
#include <thrombosim/materials/neo_hookean.h>
#include <thrombosim/materials/permeability.h>
#include <thrombosim/materials/thrombus.h>
#include <thrombosim/physics/mixture_point.h>
#include <thrombosim/thrombosim.h>

#include <Amesos.h>
#include <Amesos_BaseSolver.h>
#include <Epetra_CrsMatrix.h>
#include <Epetra_LinearProblem.h>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iomanip>
#include <map>
#include <memory>
#include <random>
#include <set>
#include <sstream>
#include <unistd.h>

namespace thrombosim
{
  using namespace dealii;

  namespace
  {
    // Forward AD numbers: fixed storage (no heap traffic in the quadrature loop) while the point
    // inputs fit, dynamic beyond that (more than four solutes).
    constexpr unsigned int max_static_inputs = 32;
    using ADStatic                           = Sacado::Fad::SLFad<double, max_static_inputs>;
    using ADDynamic                          = Sacado::Fad::DFad<double>;

    /**
     * The outputs of the mixture point and D = d out / d (x, phi_s), row-major with nx + 1
     * columns: the last one is the sensitivity to the solid volume fraction, which the
     * reactions make a function of the state.
     */
    template <typename AD>
    void
    point_derivatives(const physics::MixtureTransport &transport,
                      const std::vector<double>       &x,
                      const double                     phi_s,
                      std::vector<double>             &out,
                      std::vector<double>             &D)
    {
      const unsigned int nx = x.size(), no = out.size(), nv = nx + 1;
      // Kept between calls: no allocation per quadrature point.
      static thread_local std::vector<AD> xa, oa;
      xa.resize(nx);
      oa.resize(no);
      for (unsigned int i = 0; i < nx; ++i)
        xa[i] = AD(nv, i, x[i]);
      const AD phi(nv, nx, phi_s);
      physics::evaluate_mixture_point(transport, xa, phi, oa);
      D.resize(no * nv);
      for (unsigned int o = 0; o < no; ++o)
        {
          out[o] = oa[o].val();
          for (unsigned int i = 0; i < nv; ++i)
            D[o * nv + i] = oa[o].dx(i);
        }
    }

    /**
     * The last evaluation of the reactive fibres at a point: the exact inputs (C, c_pl, c_fb,
     * the reaction step and the active stress, which with C fix the stress before the fibres
     * are added) and the results. The fibres are a pure function of these and of the history
     * at t_n, so an evaluation with the same inputs (the converged state is evaluated again for
     * the reports, the amounts and the commit) reuses them. Invalid after a commit.
     */
    struct FibreCache
    {
      bool                                valid         = false;
      bool                                trial_matches = false; // the trial block is from it
      std::array<double, 10>              key{};
      materials::StressResponse<double>   r;
      materials::ReactionResponse<double> reaction;
    };

    /** Quadrature-point history: the converged state of the last step. */
    struct PointHistory
    {
      double              J_n     = 1.;
      double              phi_s_n = 0.;
      double              phi_s   = 0.;
      std::vector<double> storage_n; // (J - phi_s) and (J - phi_s) c_i at t_n
      /** Thrombus cells: the fibre histories (t_n) and the latest end-of-step trial. */
      std::unique_ptr<materials::ReactiveFibrePointState> fibres;
      /** Thrombus cells: the latest fibre evaluation (allocated with fibres). */
      std::unique_ptr<FibreCache> fibre_cache;
    };

    /**
     * The point inputs, outputs and their derivatives D = d out / d x (row-major), the
     * solid's S and CC = 2 dS/dC, and the end-of-step reaction quantities. With reactions
     * the sensitivities of phi_s and of S to the concentrations are already folded into D.
     */
    struct PointEvaluation
    {
      Tensor<2, 3>                        F;
      double                              J     = 1.;
      double                              phi_s = 0.;
      SymmetricTensor<2, 3>               S;
      SymmetricTensor<4, 3>               CC;
      std::vector<double>                 x, out, D, D_phi;
      materials::ReactionResponse<double> reaction;
    };

    /**
     * row[j] += sum_k a[k] d[k][j], j < n, for K = 1..4 terms: the row updates of the cell
     * matrix. Out of line with restrict-qualified pointers and split at an even count, so that
     * the compiler vectorises the main loop (the same operations per entry as a plain loop).
     */
    template <unsigned int K>
    __attribute__((noinline)) void
    add_rows(double *__restrict row,
             const double *const (&d)[K],
             const double (&a)[K],
             const unsigned int n)
    {
      const double *__restrict d0 = d[0];
      const double *__restrict d1 = d[K > 1 ? 1 : 0];
      const double *__restrict d2 = d[K > 2 ? 2 : 0];
      const double *__restrict d3 = d[K > 3 ? 3 : 0];
      const double a0 = a[0], a1 = a[K > 1 ? 1 : 0], a2 = a[K > 2 ? 2 : 0], a3 = a[K > 3 ? 3 : 0];
      const unsigned int n2 = n & ~1u;
      for (unsigned int j = 0; j < n2; ++j)
        {
          double v = a0 * d0[j];
          if constexpr (K > 1)
            v += a1 * d1[j];
          if constexpr (K > 2)
            v += a2 * d2[j];
          if constexpr (K > 3)
            v += a3 * d3[j];
          row[j] += v;
        }
      for (unsigned int j = n2; j < n; ++j)
        {
          double v = a0 * d0[j];
          if constexpr (K > 1)
            v += a1 * d1[j];
          if constexpr (K > 2)
            v += a2 * d2[j];
          if constexpr (K > 3)
            v += a3 * d3[j];
          row[j] += v;
        }
    }

    /** The 3x3 gradient of a dim-vector field, with the hoop term u_r/R in axisymmetry. */
    template <int dim>
    Tensor<2, 3>
    embed_gradient(const Tensor<2, dim> &grad,
                   const Tensor<1, dim> &value,
                   const double          R,
                   const bool            axisymmetric)
    {
      Tensor<2, 3> G;
      for (unsigned int a = 0; a < dim; ++a)
        for (unsigned int b = 0; b < dim; ++b)
          G[a][b] = grad[a][b];
      if (axisymmetric)
        G[2][2] = value[0] / R;
      return G;
    }

    template <int dim>
    Tensor<1, 3>
    embed_vector(const Tensor<1, dim> &v)
    {
      Tensor<1, 3> r;
      for (unsigned int a = 0; a < dim; ++a)
        r[a] = v[a];
      return r;
    }


    /** Time-integrated flow and forces of one boundary, per step. */
    struct BoundaryReport
    {
      std::vector<double> force;
      double              outflow = 0.;
    };

    std::string
    fmt(const double v, const int prec = 3)
    {
      std::ostringstream s;
      s << std::setprecision(prec) << std::scientific << v;
      return s.str();
    }
  } // namespace

  template <int dim>
  class MixtureProblem
  {
  public:
    MixtureProblem(const Parameters &par, const bool quiet, const std::string &prm_text);

    void
    setup();

    RunSummary
    run();

    double
    jacobian_error(const unsigned int steps, const double perturbation);

    /** Mesh and dof counts after setup(). */
    const RunSummary &
    setup_summary() const
    {
      return summary;
    }

  private:
    using Vector = TrilinosWrappers::MPI::Vector;

    MPI_Comm                                  mpi;
    const Parameters                          par;
    const bool                                axisymmetric;
    const bool                                quiet;
    const std::string                         prm_text;
    ConditionalOStream                        pcout;
    LoadCurveRegistry                         curves;
    parallel::distributed::Triangulation<dim> tria;
    hp::FECollection<dim>                     fe;
    hp::QCollection<dim>                      quadrature;
    hp::QCollection<dim - 1>                  face_quadrature;
    hp::MappingCollection<dim>                mapping;
    DoFHandler<dim>                           dof_handler;
    IndexSet                                  owned, relevant;
    std::vector<unsigned char>                field_of_owned; // field of each owned dof

    materials::NeoHookean            ground;
    materials::StrainDependentTensor permeability;
    materials::NeoHookean            wall;
    /** The thrombus fibres and kinetics (Thrombus/Fibres = true), else null. */
    std::unique_ptr<materials::ReactiveFibreMatrix> fibres;
    int                                             plasmin_index    = -1; // solute, or -1
    int                                             fibroblast_index = -1;
    std::set<types::material_id>                    solid_ids;
    std::vector<types::material_id> mixture_ids; // every material id of mixture cells
    physics::MixtureTransport       transport;
    const unsigned int              n_solutes;
    const unsigned int              n_fields; // u, p-tilde, one per solute
    std::vector<std::string>        field_names;

    AffineConstraints<double>                 constraints; // current Newton constraints
    std::map<types::global_dof_index, double> dirichlet_targets;

    TrilinosWrappers::SparseMatrix jacobian;
    Vector                         solution, solution_ghosted, rhs, newton_update;

    CellDataStorage<typename Triangulation<dim>::cell_iterator, PointHistory> history;

    /** The direct solver, its linear problem and the matrix it was set up for. */
    std::unique_ptr<Epetra_LinearProblem> direct_problem;
    std::unique_ptr<Amesos_BaseSolver>    direct_solver;
    const Epetra_CrsMatrix               *direct_matrix = nullptr;

    /** FE values on cells and faces, built on first use and kept for the run. */
    std::unique_ptr<hp::FEValues<dim>>     cached_cell_values;
    std::unique_ptr<hp::FEFaceValues<dim>> cached_face_values;
    /** Point values and gradients of the fields, reused from cell to cell. */
    std::vector<dealii::Vector<double>>      scratch_values;
    std::vector<std::vector<Tensor<1, dim>>> scratch_gradients;

    hp::FEValues<dim> &
    cell_values()
    {
      if (!cached_cell_values)
        cached_cell_values =
          std::make_unique<hp::FEValues<dim>>(mapping,
                                              fe,
                                              quadrature,
                                              update_values | update_gradients |
                                                update_quadrature_points | update_JxW_values);
      return *cached_cell_values;
    }
    hp::FEFaceValues<dim> &
    face_values()
    {
      if (!cached_face_values)
        cached_face_values =
          std::make_unique<hp::FEFaceValues<dim>>(mapping,
                                                  fe,
                                                  face_quadrature,
                                                  update_values | update_gradients |
                                                    update_quadrature_points |
                                                    update_normal_vectors | update_JxW_values);
      return *cached_face_values;
    }
    /** Sizes @p vals and @p grads for @p nq points of @p n_comp components (no-op if they fit). */
    static void
    resize_point_data(const unsigned int                        nq,
                      const unsigned int                        n_comp,
                      std::vector<dealii::Vector<double>>      &vals,
                      std::vector<std::vector<Tensor<1, dim>>> &grads)
    {
      if (vals.size() != nq || (nq > 0 && vals[0].size() != n_comp))
        vals.assign(nq, dealii::Vector<double>(n_comp));
      if (grads.size() != nq || (nq > 0 && grads[0].size() != n_comp))
        grads.assign(nq, std::vector<Tensor<1, dim>>(n_comp));
    }

    double              time = 0., dt = 1.;
    double              reaction_dt = 0.; // the part of the step with reactions on
    std::string         history_report;   // memory of the fibre history, after each commit
    std::vector<double> solution_scale;   // largest field norms of the run
    std::vector<double> residual_run;     // largest first residuals of the run, per field
    std::ofstream       log;
    RunSummary          summary;
    std::vector<std::pair<double, std::string>> pvd_records;

    void
    make_mesh();
    void
    check_boundary_ids() const;
    void
    setup_history();
    void
    compute_dirichlet_targets(const double t);
    /** The dofs of boundary @p id in the components of @p mask (cached: the mesh is fixed). */
    const std::vector<types::global_dof_index> &
    boundary_dofs(const types::boundary_id id, const ComponentMask &mask);
    std::map<std::pair<types::boundary_id, std::vector<bool>>, std::vector<types::global_dof_index>>
      boundary_dof_cache;
    void
    make_constraints(const bool homogeneous);
    /**
     * Everything at one quadrature point. @p h: the point's history (null at probes: ground
     * substance only); the fibres react over @p react_dt (0: elastic with the stored history)
     * and write their end-of-step values to h->fibres->trial if @p write_trial.
     */
    void
    evaluate_point(const dealii::Vector<double>      &values,
                   const std::vector<Tensor<1, dim>> &gradients,
                   const double                       R,
                   PointHistory                      *h,
                   const double                       react_dt,
                   const bool                         write_trial,
                   const bool                         derivatives,
                   PointEvaluation                   &e,
                   const bool                         solid = false) const;
    /** The reaction part of the step t_old -> t_new (reactions on from Thrombus/Reactions start).
     */
    double
    reaction_step(const double t_old, const double t_new) const
    {
      return std::max(0., t_new - std::max(t_old, par.thrombus.reactions_start));
    }
    /** Concentration of solute @p index at a point, or the constant @p fixed if index < 0. */
    double
    concentration(const dealii::Vector<double> &values, const int index, const double fixed) const
    {
      return index < 0 ? fixed : values[dim + 1 + index];
    }
    bool
    is_solid(const typename DoFHandler<dim>::active_cell_iterator &cell) const
    {
      return cell->active_fe_index() == 1;
    }
    unsigned int
    field_of_component(const unsigned int c) const
    {
      return c < dim ? 0 : c - dim + 1;
    }
    unsigned int
    solute_index(const std::string &name) const;
    double
    bath_concentration(const unsigned int k, const types::boundary_id b, const double t) const;
    void
    assemble(const bool    with_matrix,
             const Vector &state,
             Vector       &residual,
             const bool    apply_constraints);
    void
    field_norms(const Vector &v, std::vector<double> &norms) const;
    void
    solve_linear();
    unsigned int
    newton(NewtonHistory &hist);
    void
    commit_history();
    /**
     * Evaluates the converged solution at every quadrature point of the locally owned cells
     * that @p select accepts and calls point(cell, fv, q, values, e, history) there, then
     * cell_done(cell) after each cell. The one loop behind history, amounts and output.
     * The fibres react over @p react_dt (0: the stored history as it is) and, if
     * @p write_trial, leave their end-of-step values in the trial block.
     */
    template <typename Select, typename Point, typename CellDone>
    void
    for_each_point(const Select   &select,
                   const Point    &point,
                   const CellDone &cell_done,
                   const double    react_dt,
                   const bool      write_trial);
    void
    write_output(const unsigned int step);
    void
    record_probes_and_boundaries();
    double
    weight(const Point<dim> &x) const
    {
      return axisymmetric ? 2. * numbers::PI * x[0] : 1.;
    }
    void
    log_line(const std::string &s)
    {
      if (log.is_open())
        log << s << '\n' << std::flush;
      if (!quiet && !isatty(STDOUT_FILENO))
        pcout << s << '\n';
    }
  };

  template <int dim>
  MixtureProblem<dim>::MixtureProblem(const Parameters  &par_in,
                                      const bool         quiet_in,
                                      const std::string &prm_text_in)
    : mpi(MPI_COMM_WORLD)
    , par(par_in)
    , axisymmetric(par_in.axisymmetric)
    , quiet(quiet_in)
    , prm_text(prm_text_in)
    , pcout(std::cout, Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0 && !quiet_in)
    , tria(MPI_COMM_WORLD)
    , dof_handler(tria)
    , ground(par_in.material.mu, par_in.material.lambda)
    , permeability(par_in.material.p0,
                   par_in.material.p1,
                   par_in.material.permeability_law == "isochoric")
    , wall(par_in.solid_region.mu, par_in.solid_region.lambda)
    , solid_ids(par_in.mesh.solid_regions.begin(), par_in.mesh.solid_regions.end())
    , n_solutes(par_in.solutes.list.size())
    , n_fields(2 + par_in.solutes.list.size())
  {
    transport.p0          = par.material.p0;
    transport.p1          = par.material.p1;
    transport.m           = par.material.permeability_law == "isochoric" ? 1. / 3. : -1.;
    transport.R_theta     = par.solutes.gas_constant * par.solutes.temperature;
    transport.R_theta_Phi = transport.R_theta * par.solutes.osmotic_coefficient;
    field_names           = {"u", "p"};
    for (const auto &sol : par.solutes.list)
      {
        physics::SoluteTransport st;
        st.d0     = sol.d0;
        st.d1     = sol.d1;
        st.m      = sol.isochoric ? 1. / 3. : -1.;
        st.d_free = sol.d_free;
        transport.solutes.push_back(st);
        field_names.push_back(sol.name);
      }
    solution_scale.assign(n_fields, 0.);
    residual_run.assign(n_fields, 0.);
    curves.parse(par.load_curves);
    for (const auto *list : {&par.bc.displacement,
                             &par.bc.pressure,
                             &par.bc.fluid_pressure,
                             &par.bc.fluid_flux,
                             &par.bc.concentration,
                             &par.bc.solute_flux})
      for (const BoundaryEntry &e : *list)
        if (!curves.has(e.curve))
          throw InputError("Boundary conditions: boundary " + std::to_string(e.boundary_id) +
                           " uses load curve '" + e.curve +
                           "', which 'Load curves/Curves' does not define");
    if (!curves.has(par.thrombus.active_stress_curve))
      throw InputError("Thrombus/Active stress curve: '" + par.thrombus.active_stress_curve +
                       "' is not defined in 'Load curves/Curves'");
    if (par.thrombus.fibres)
      {
        fibres = std::make_unique<materials::ReactiveFibreMatrix>(
          materials::reactive_fibre_parameters(par));
        for (unsigned int k = 0; k < n_solutes; ++k)
          {
            if (par.solutes.list[k].name == par.thrombus.plasmin_solute)
              plasmin_index = k;
            if (par.solutes.list[k].name == par.thrombus.fibroblast_solute)
              fibroblast_index = k;
          }
      }
    for (const BoundaryEntry &e : par.bc.displacement)
      {
        const std::string              allowed = axisymmetric ? "r z" : "x y z";
        const std::vector<std::string> ok      = thrombosim::words(allowed);
        if (ok.end() == std::find(ok.begin(), ok.end(), e.component))
          throw InputError("Boundary conditions/Displacement: component '" + e.component +
                           "' of boundary " + std::to_string(e.boundary_id) +
                           " is not one of: " + allowed);
      }
  }

  template <int dim>
  void
  MixtureProblem<dim>::make_mesh()
  {
    Triangulation<dim> coarse;
    const auto        &m = par.mesh;
    if (m.type == "box")
      {
        Point<dim>                p2;
        std::vector<unsigned int> reps(dim);
        for (unsigned int d = 0; d < dim; ++d)
          {
            p2[d]   = m.box_size[d];
            reps[d] = m.box_subdivisions[d];
          }
        GridGenerator::subdivided_hyper_rectangle(coarse, reps, Point<dim>(), p2, true);
      }
    else if (m.type == "annulus")
      {
        Point<dim> p1, p2;
        p1[0] = m.inner_radius;
        p2[0] = m.outer_radius;
        p2[1] = m.length;
        GridGenerator::subdivided_hyper_rectangle(
          coarse, {m.radial_cells, m.axial_cells}, p1, p2, true);
      }
    else if (m.type == "quarter annulus" || m.type == "quarter cylinder")
      {
        if constexpr (dim == 3)
          {
            Triangulation<2> base;
            if (m.type == "quarter annulus")
              {
                // A structured quarter ring: radial_cells x (2 radial_cells) cells.
                const unsigned int       nr = m.radial_cells, nt = 2 * m.radial_cells;
                std::vector<Point<2>>    vertices;
                std::vector<CellData<2>> cells;
                for (unsigned int j = 0; j <= nt; ++j)
                  for (unsigned int i = 0; i <= nr; ++i)
                    {
                      const double r = m.inner_radius + (m.outer_radius - m.inner_radius) * i / nr;
                      const double t = 0.5 * numbers::PI * j / nt;
                      vertices.emplace_back(r * std::cos(t), r * std::sin(t));
                    }
                for (unsigned int j = 0; j < nt; ++j)
                  for (unsigned int i = 0; i < nr; ++i)
                    {
                      CellData<2> c;
                      c.vertices[0] = j * (nr + 1) + i;
                      c.vertices[1] = j * (nr + 1) + i + 1;
                      c.vertices[2] = (j + 1) * (nr + 1) + i;
                      c.vertices[3] = (j + 1) * (nr + 1) + i + 1;
                      cells.push_back(c);
                    }
                base.create_triangulation(vertices, cells, SubCellData());
              }
            else
              {
                GridGenerator::quarter_hyper_ball(base, Point<2>(), m.outer_radius);
                base.refine_global(
                  static_cast<unsigned int>(std::round(std::log2(std::max(1u, m.radial_cells)))));
                Triangulation<2> flat;
                GridGenerator::flatten_triangulation(base, flat);
                base.clear();
                base.copy_triangulation(flat);
              }
            GridGenerator::extrude_triangulation(base, m.axial_cells + 1, m.length, coarse);
            // Boundary ids by geometry, independent of the generators' conventions.
            const double tol = 1e-8 * m.outer_radius;
            for (const auto &cell : coarse.active_cell_iterators())
              for (const auto f : cell->face_indices())
                if (cell->face(f)->at_boundary())
                  {
                    const Point<dim>   c  = cell->face(f)->center();
                    const double       r  = std::hypot(c[0], c[1]);
                    types::boundary_id id = 1;
                    if (std::abs(c[2]) < tol)
                      id = 4;
                    else if (std::abs(c[2] - m.length) < tol)
                      id = 5;
                    else if (std::abs(c[0]) < tol)
                      id = 2;
                    else if (std::abs(c[1]) < tol)
                      id = 3;
                    else if (r < 0.5 * (m.inner_radius + m.outer_radius))
                      id = 0;
                    cell->face(f)->set_boundary_id(id);
                    if (id == 0 || id == 1)
                      cell->face(f)->set_all_manifold_ids(1); // edges too
                  }
            coarse.set_manifold(1, CylindricalManifold<dim>(2));
          }
      }
    else if (m.type == "gmsh")
      {
        std::ifstream in(m.file);
        if (!in)
          throw InputError("Mesh/File: cannot open Gmsh file '" + m.file + "'");
        GridIn<dim> grid_in(coarse);
        try
          {
            grid_in.read_msh(in);
          }
        catch (const std::exception &e)
          {
            throw InputError("Mesh/File: '" + m.file + "' is not a readable " +
                             std::to_string(dim) + "D Gmsh mesh: " + exception_summary(e.what()));
          }
      }
    if (m.distortion > 0.)
      GridTools::distort_random(m.distortion, coarse, true, 12345u);
    if (axisymmetric)
      for (const auto &v : coarse.get_vertices())
        if (v[0] < -1e-12)
          throw InputError("Mesh: axisymmetric meshes need r = x >= 0; found a vertex at x = " +
                           std::to_string(v[0]));
    // Built-in generators may colour cells (subdivided_hyper_rectangle does): start from
    // material id 0 everywhere; Gmsh meshes keep their physical tags.
    if (m.type != "gmsh")
      for (const auto &cell : coarse.active_cell_iterators())
        cell->set_material_id(0);
    for (const auto &box : m.region_boxes)
      for (const auto &cell : coarse.active_cell_iterators())
        {
          const Point<dim> c      = cell->center();
          bool             inside = true;
          for (unsigned int d = 0; d < dim; ++d)
            inside = inside && c[d] >= box.lo[d] && c[d] <= box.hi[d];
          if (inside)
            cell->set_material_id(box.id);
        }
    tria.copy_triangulation(coarse);
    if (m.type == "quarter annulus" || m.type == "quarter cylinder")
      tria.set_manifold(1, CylindricalManifold<dim>(2));
    tria.refine_global(m.refinements);
  }

  template <int dim>
  void
  MixtureProblem<dim>::check_boundary_ids() const
  {
    std::vector<types::boundary_id>              local = tria.get_boundary_ids();
    std::vector<std::vector<types::boundary_id>> all   = Utilities::MPI::all_gather(mpi, local);
    std::set<types::boundary_id>                 ids;
    for (const auto &v : all)
      ids.insert(v.begin(), v.end());
    auto check = [&](const std::vector<BoundaryEntry> &list, const std::string &name) {
      for (const BoundaryEntry &e : list)
        if (!ids.count(e.boundary_id))
          {
            std::string present;
            for (const auto id : ids)
              present += " " + std::to_string(id);
            throw InputError("Boundary conditions/" + name + ": the mesh has no boundary id " +
                             std::to_string(e.boundary_id) + " (ids present:" + present + ")");
          }
    };
    check(par.bc.displacement, "Displacement");
    check(par.bc.pressure, "Pressure");
    check(par.bc.fluid_pressure, "Fluid pressure");
    check(par.bc.fluid_flux, "Fluid flux");
    if (!par.mesh.solid_regions.empty())
      ids.insert(par.mesh.interface_id);
    check(par.bc.concentration, "Concentration");
    check(par.bc.solute_flux, "Solute flux");
    for (const unsigned int id : par.output.boundary_reports)
      if (!ids.count(id))
        throw InputError("Output/Boundary reports: the mesh has no boundary id " +
                         std::to_string(id));
  }

  template <int dim>
  void
  MixtureProblem<dim>::setup()
  {
    make_mesh();
    check_boundary_ids();

    {
      const FE_Q<dim> fe_u(par.fe.degree_u), fe_p(par.fe.degree_p), fe_c(par.fe.degree_c);
      std::vector<const FiniteElement<dim> *> elements       = {&fe_u, &fe_p};
      std::vector<unsigned int>               multiplicities = {dim, 1};
      if (n_solutes > 0)
        {
          elements.push_back(&fe_c);
          multiplicities.push_back(n_solutes);
        }
      fe.push_back(FESystem<dim>(elements, multiplicities));
      // Solid-only regions: displacement alone; FE_Nothing puts no fake unknowns there, and
      // because it is dominated by FE_Q the mixture's p-tilde and c stay free on the
      // interface, which is therefore impermeable (a natural condition).
      const FE_Nothing<dim>                   nothing;
      std::vector<const FiniteElement<dim> *> solid_elements = {&fe_u, &nothing};
      std::vector<unsigned int>               solid_mult     = {dim, 1};
      if (n_solutes > 0)
        {
          solid_elements.push_back(&nothing);
          solid_mult.push_back(n_solutes);
        }
      fe.push_back(FESystem<dim>(solid_elements, solid_mult));
    }
    quadrature.push_back(QGauss<dim>(par.fe.degree_u + 1));
    face_quadrature.push_back(QGauss<dim - 1>(par.fe.degree_u + 1));
    for (const auto &cell : dof_handler.active_cell_iterators())
      if (cell->is_locally_owned() && solid_ids.count(cell->material_id()))
        cell->set_active_fe_index(1);
    quadrature.push_back(QGauss<dim>(par.fe.degree_u + 1));
    face_quadrature.push_back(QGauss<dim - 1>(par.fe.degree_u + 1));
    mapping.push_back(MappingQ<dim>(1));

    dof_handler.distribute_dofs(fe);
    // Field-wise numbering: u, p-tilde, then each solute, so that fields are contiguous.
    std::vector<unsigned int> block(dim + 1 + n_solutes, 0);
    for (unsigned int c = dim; c < block.size(); ++c)
      block[c] = field_of_component(c);
    DoFRenumbering::component_wise(dof_handler, block);
    owned    = dof_handler.locally_owned_dofs();
    relevant = DoFTools::extract_locally_relevant_dofs(dof_handler);
    field_of_owned.assign(owned.n_elements(), 0);
    {
      std::vector<types::global_dof_index> dofs;
      for (const auto &cell : dof_handler.active_cell_iterators())
        if (cell->is_locally_owned())
          {
            dofs.resize(cell->get_fe().n_dofs_per_cell());
            cell->get_dof_indices(dofs);
            for (unsigned int i = 0; i < dofs.size(); ++i)
              if (owned.is_element(dofs[i]))
                field_of_owned[owned.index_within_set(dofs[i])] =
                  field_of_component(cell->get_fe().system_to_component_index(i).first);
          }
    }

    solution.reinit(owned, mpi);
    solution_ghosted.reinit(owned, relevant, mpi);
    rhs.reinit(owned, mpi);
    newton_update.reinit(owned, mpi);

    // Initial state: u = 0, c = the initial concentrations, and p-tilde such that the fluid
    // pressure p = p-tilde + R theta Phi sum c is zero.
    {
      std::vector<double> initial(dim + 1 + n_solutes, 0.);
      for (unsigned int k = 0; k < n_solutes; ++k)
        {
          initial[dim + 1 + k] = par.solutes.list[k].initial;
          initial[dim] -= transport.R_theta_Phi * par.solutes.list[k].initial;
        }
      VectorTools::interpolate(mapping,
                               dof_handler,
                               Functions::ConstantFunction<dim>(initial),
                               solution);
      // Per-region initial concentrations (and the matching p-tilde), cell by cell; a dof shared
      // by several cells of the region is corrected once.
      std::vector<types::global_dof_index>                       dofs;
      std::set<std::pair<types::global_dof_index, unsigned int>> corrected;
      for (unsigned int k = 0; k < n_solutes; ++k)
        for (const auto &[id, value] : par.solutes.list[k].initial_by_region)
          for (const auto &cell : dof_handler.active_cell_iterators())
            if (cell->is_locally_owned() && cell->material_id() == id && !is_solid(cell))
              {
                const auto &cfe = cell->get_fe();
                dofs.resize(cfe.n_dofs_per_cell());
                cell->get_dof_indices(dofs);
                for (unsigned int i = 0; i < dofs.size(); ++i)
                  if (owned.is_element(dofs[i]))
                    {
                      const unsigned int c = cfe.system_to_component_index(i).first;
                      if (c == dim + 1 + k)
                        solution[dofs[i]] = value;
                      else if (c == dim && corrected.insert({dofs[i], k}).second)
                        solution[dofs[i]] -=
                          transport.R_theta_Phi * (value - par.solutes.list[k].initial);
                    }
              }
      solution.compress(VectorOperation::insert);
      solution_ghosted = solution;
    }

    // The sparsity pattern must hold every Dirichlet coupling that any constraint set makes.
    compute_dirichlet_targets(0.);
    make_constraints(false);
    DynamicSparsityPattern dsp(relevant);
    DoFTools::make_sparsity_pattern(dof_handler, dsp, constraints, true);
    SparsityTools::distribute_sparsity_pattern(dsp, owned, mpi, relevant);
    jacobian.reinit(owned, owned, dsp, mpi);

    setup_history();
    commit_history(); // the storage terms of the initial state, region values included
    {
      std::set<types::material_id> local_ids;
      for (const auto &cell : dof_handler.active_cell_iterators())
        if (cell->is_locally_owned() && !is_solid(cell))
          local_ids.insert(cell->material_id());
      std::set<types::material_id> all_ids;
      for (const auto &v : Utilities::MPI::all_gather(
             mpi, std::vector<types::material_id>(local_ids.begin(), local_ids.end())))
        all_ids.insert(v.begin(), v.end());
      mixture_ids.assign(all_ids.begin(), all_ids.end());
    }
    {
      hp::FEValues<dim> fv(mapping, fe, quadrature, update_quadrature_points | update_JxW_values);
      double            volume = 0.;
      for (const auto &cell : dof_handler.active_cell_iterators())
        if (cell->is_locally_owned())
          {
            fv.reinit(cell);
            const auto &v = fv.get_present_fe_values();
            for (unsigned int q = 0; q < v.n_quadrature_points; ++q)
              volume += v.JxW(q) * weight(v.quadrature_point(q));
          }
      summary.reference_volume = Utilities::MPI::sum(volume, mpi);
    }
    summary.n_dofs  = dof_handler.n_dofs();
    summary.n_cells = tria.n_global_active_cells();
  }

  template <int dim>
  void
  MixtureProblem<dim>::setup_history()
  {
    for (const auto &cell : tria.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          history.template initialize<PointHistory>(cell, quadrature[0].size());
          const bool thrombus = fibres && !solid_ids.count(cell->material_id());
          for (auto &h : history.get_data(cell))
            {
              if (thrombus)
                {
                  h->fibres      = std::make_unique<materials::ReactiveFibrePointState>();
                  h->fibre_cache = std::make_unique<FibreCache>();
                  fibres->initialize(*h->fibres);
                }
              h->J_n     = 1.;
              h->phi_s   = par.material.phi_s0;
              h->phi_s_n = par.material.phi_s0;
              h->storage_n.assign(1 + n_solutes, 1. - par.material.phi_s0);
              for (unsigned int k = 0; k < n_solutes; ++k)
                h->storage_n[1 + k] *= par.solutes.list[k].initial;
            }
        }
  }

  template <int dim>
  void
  MixtureProblem<dim>::compute_dirichlet_targets(const double t)
  {
    dirichlet_targets.clear();
    const unsigned int               n_components = dim + 1 + n_solutes;
    const FEValuesExtractors::Scalar pressure(dim);
    auto                             component_of = [&](const std::string &c) -> unsigned int {
      if (axisymmetric)
        return c == "r" ? 0 : 1;
      return c == "x" ? 0 : (c == "y" ? 1 : 2);
    };
    for (const BoundaryEntry &e : par.bc.displacement)
      {
        ComponentMask mask(n_components, false);
        mask.set(component_of(e.component), true);
        const double v = e.value * curves.get(e.curve).value(t);
        for (const auto dof : boundary_dofs(e.boundary_id, mask))
          dirichlet_targets[dof] = v;
      }
    // A prescribed fluid pressure p is continuous with a bath holding the boundary's
    // concentrations c*: p-tilde = p - R theta Phi sum c* (MODEL.md section 7).
    for (const BoundaryEntry &e : par.bc.fluid_pressure)
      {
        double v = e.value * curves.get(e.curve).value(t);
        for (unsigned int k = 0; k < n_solutes; ++k)
          v -= transport.R_theta_Phi * bath_concentration(k, e.boundary_id, t);
        for (const auto dof : boundary_dofs(e.boundary_id, fe.component_mask(pressure)))
          dirichlet_targets[dof] = v;
      }
    // Prescribed concentrations; a load curve at 0 switches the condition off (no flux).
    for (const BoundaryEntry &e : par.bc.concentration)
      {
        const double f = curves.get(e.curve).value(t);
        if (f == 0.)
          continue;
        if (!solid_ids.empty() && e.boundary_id == par.mesh.interface_id)
          {
            // On the mixture/solid interface: the mixture side's face dofs of the solute.
            const unsigned int                   c = dim + 1 + solute_index(e.component);
            std::vector<types::global_dof_index> fdofs;
            for (const auto &cell : dof_handler.active_cell_iterators())
              if (!cell->is_artificial() && !is_solid(cell))
                for (const auto face : cell->face_indices())
                  if (!cell->at_boundary(face) &&
                      solid_ids.count(cell->neighbor(face)->material_id()))
                    {
                      const auto &cfe = cell->get_fe();
                      fdofs.resize(cfe.n_dofs_per_face());
                      cell->face(face)->get_dof_indices(fdofs, cell->active_fe_index());
                      for (unsigned int i = 0; i < fdofs.size(); ++i)
                        if (cfe.face_system_to_component_index(i).first == c)
                          dirichlet_targets[fdofs[i]] = e.value * f;
                    }
            continue;
          }
        ComponentMask mask(n_components, false);
        mask.set(dim + 1 + solute_index(e.component), true);
        for (const auto dof : boundary_dofs(e.boundary_id, mask))
          dirichlet_targets[dof] = e.value * f;
      }
    // Solutes held fixed: every dof of the field.
    {
      std::vector<types::global_dof_index> dofs;
      for (const auto &cell : dof_handler.active_cell_iterators())
        if (!cell->is_artificial())
          {
            const auto &cfe = cell->get_fe();
            dofs.resize(cfe.n_dofs_per_cell());
            cell->get_dof_indices(dofs);
            for (unsigned int i = 0; i < dofs.size(); ++i)
              {
                const unsigned int c = cfe.system_to_component_index(i).first;
                if (c > dim && par.solutes.list[c - dim - 1].held_fixed)
                  dirichlet_targets[dofs[i]] = par.solutes.list[c - dim - 1].initial;
              }
          }
    }
    if (axisymmetric)
      {
        // u_r = 0 on the symmetry axis r = 0.
        const double                         tol = 1e-10 * std::max(1., par.mesh.outer_radius);
        std::vector<types::global_dof_index> dofs;
        for (const auto &cell : dof_handler.active_cell_iterators())
          if (!cell->is_artificial())
            for (const auto f : cell->face_indices())
              if (cell->face(f)->at_boundary())
                {
                  bool on_axis = true;
                  for (const auto v : cell->face(f)->vertex_indices())
                    on_axis = on_axis && std::abs(cell->face(f)->vertex(v)[0]) < tol;
                  if (!on_axis)
                    continue;
                  const auto &cfe = cell->get_fe();
                  dofs.resize(cfe.n_dofs_per_face());
                  cell->face(f)->get_dof_indices(dofs, cell->active_fe_index());
                  for (unsigned int i = 0; i < dofs.size(); ++i)
                    if (cfe.face_system_to_component_index(i).first == 0)
                      dirichlet_targets[dofs[i]] = 0.;
                }
      }
  }

  template <int dim>
  const std::vector<types::global_dof_index> &
  MixtureProblem<dim>::boundary_dofs(const types::boundary_id id, const ComponentMask &mask)
  {
    std::vector<bool> selected(mask.size());
    for (unsigned int c = 0; c < mask.size(); ++c)
      selected[c] = mask[c];
    auto it = boundary_dof_cache.find({id, selected});
    if (it == boundary_dof_cache.end())
      {
        // The dofs that interpolate_boundary_values sets: with a constant function each gets
        // the constant, so the list is all that depends on the mesh.
        std::map<types::global_dof_index, double> values;
        VectorTools::interpolate_boundary_values(mapping,
                                                 dof_handler,
                                                 id,
                                                 Functions::ConstantFunction<dim>(1., mask.size()),
                                                 values,
                                                 mask);
        std::vector<types::global_dof_index> dofs;
        dofs.reserve(values.size());
        for (const auto &entry : values)
          dofs.push_back(entry.first);
        it = boundary_dof_cache.emplace(std::make_pair(id, selected), std::move(dofs)).first;
      }
    return it->second;
  }

  template <int dim>
  unsigned int
  MixtureProblem<dim>::solute_index(const std::string &name) const
  {
    for (unsigned int k = 0; k < n_solutes; ++k)
      if (par.solutes.list[k].name == name)
        return k;
    throw InputError("unknown solute '" + name + "'");
  }

  template <int dim>
  double
  MixtureProblem<dim>::bath_concentration(const unsigned int       k,
                                          const types::boundary_id b,
                                          const double             t) const
  {
    const auto &sol = par.solutes.list[k];
    if (sol.held_fixed)
      return sol.initial;
    for (const BoundaryEntry &e : par.bc.concentration)
      if (e.boundary_id == b && e.component == sol.name)
        return e.value * curves.get(e.curve).value(t);
    return 0.;
  }

  template <int dim>
  void
  MixtureProblem<dim>::make_constraints(const bool homogeneous)
  {
    constraints.clear();
    constraints.reinit(relevant);
    DoFTools::make_hanging_node_constraints(dof_handler, constraints);
    for (const auto &[dof, target] : dirichlet_targets)
      if (relevant.is_element(dof) && !constraints.is_constrained(dof))
        {
          constraints.add_line(dof);
          if (!homogeneous)
            constraints.set_inhomogeneity(dof, target - solution_ghosted[dof]);
        }
    constraints.close();
  }

  template <int dim>
  void
  MixtureProblem<dim>::evaluate_point(const dealii::Vector<double>      &values,
                                      const std::vector<Tensor<1, dim>> &gradients,
                                      const double                       R,
                                      PointHistory                      *h,
                                      const double                       react_dt,
                                      const bool                         write_trial,
                                      const bool                         derivatives,
                                      PointEvaluation                   &e,
                                      const bool                         solid) const
  {
    Tensor<2, dim> grad_u;
    Tensor<1, dim> u;
    for (unsigned int a = 0; a < dim; ++a)
      {
        u[a]      = values[a];
        grad_u[a] = gradients[a];
      }
    e.F = unit_symmetric_tensor<3>() + embed_gradient<dim>(grad_u, u, R, axisymmetric);
    e.J = determinant(e.F);
    if (!std::isfinite(e.J) || !(e.J > 0.))
      throw PhysicsError("inadmissible state: J = " + fmt(e.J) + " (element inverted)");
    for (unsigned int k = 0; k < n_solutes; ++k)
      if (!std::isfinite(values[dim + 1 + k]))
        throw PhysicsError("concentration of '" + par.solutes.list[k].name + "' is not finite");

    const SymmetricTensor<2, 3>       C = symmetrize(transpose(e.F) * e.F);
    materials::StressResponse<double> r;
    (solid ? wall : ground).add(C, r);
    if (solid)
      {
        e.S  = r.S;
        e.CC = r.CC;
        // No fluid, no solutes: every mixture output is zero, and so are its derivatives.
        const unsigned int no = physics::n_point_outputs(n_solutes);
        e.out.assign(no, 0.);
        e.D.assign(no * physics::n_point_inputs(n_solutes), 0.);
        return;
      }

    // The thrombus: active platelet stress, fibres and their reactions over the step.
    const double T_a =
      par.thrombus.active_stress * curves.get(par.thrombus.active_stress_curve).value(time);
    materials::add_active_stress(C, T_a, r);
    const bool reacting = h != nullptr && h->fibres;
    e.reaction          = materials::ReactionResponse<double>();
    if (reacting)
      {
        const double c_pl =
          concentration(values, plasmin_index, par.thrombus.plasmin_concentration);
        const double c_fb =
          concentration(values, fibroblast_index, par.thrombus.fibroblast_concentration);
        FibreCache                  &fc  = *h->fibre_cache;
        const std::array<double, 10> key = {
          {C[0][0], C[1][1], C[2][2], C[0][1], C[0][2], C[1][2], c_pl, c_fb, react_dt, T_a}};
        if (fc.valid && std::memcmp(key.data(), fc.key.data(), sizeof(key)) == 0 &&
            (fc.trial_matches || !write_trial))
          {
            r          = fc.r;
            e.reaction = fc.reaction;
          }
        else
          {
            fibres->evaluate(C,
                             c_pl,
                             c_fb,
                             react_dt,
                             h->fibres->old,
                             r,
                             e.reaction,
                             write_trial ? &h->fibres->trial : nullptr);
            fc.valid         = true;
            fc.trial_matches = write_trial;
            fc.key           = key;
            fc.r             = r;
            fc.reaction      = e.reaction;
          }
        e.phi_s = e.reaction.phi_s;
      }
    else
      e.phi_s = h != nullptr ? h->phi_s : par.material.phi_s0;
    e.S  = r.S;
    e.CC = r.CC;
    if (!(e.J > e.phi_s))
      throw PhysicsError("inadmissible state: J = " + fmt(e.J) + " <= phi_r^s = " + fmt(e.phi_s) +
                         " (pores closed)");

    // Point inputs x = (F, p, Grad p, c_i, Grad c_i), 3D-embedded.
    const unsigned int nx = physics::n_point_inputs(n_solutes);
    const unsigned int no = physics::n_point_outputs(n_solutes);
    e.x.resize(nx);
    for (unsigned int a = 0; a < 3; ++a)
      for (unsigned int b = 0; b < 3; ++b)
        e.x[3 * a + b] = e.F[a][b];
    e.x[9] = values[dim];
    for (unsigned int a = 0; a < dim; ++a)
      e.x[10 + a] = gradients[dim][a];
    if (dim == 2)
      e.x[12] = 0.;
    for (unsigned int k = 0; k < n_solutes; ++k)
      {
        e.x[13 + k] = values[dim + 1 + k];
        for (unsigned int a = 0; a < 3; ++a)
          e.x[13 + n_solutes + 3 * k + a] = a < dim ? gradients[dim + 1 + k][a] : 0.;
      }
    e.out.resize(no);
    if (!derivatives)
      {
        physics::evaluate_mixture_point(transport, e.x, e.phi_s, e.out);
        return;
      }
    // Forward AD over the point inputs and phi_s: exact derivatives of every output.
    if (nx + 1 <= max_static_inputs)
      point_derivatives<ADStatic>(transport, e.x, e.phi_s, e.out, e.D_phi);
    else
      point_derivatives<ADDynamic>(transport, e.x, e.phi_s, e.out, e.D_phi);

    // Chain rule: phi_s(C(F), c_pl, c_fb) and S(c_pl, c_fb) of the reactions, folded into
    // D = d out / d x. dphi = dphi/dC : dC = 2 (F dphi/dC) : dF.
    const unsigned int nv = nx + 1;
    e.D.resize(no * nx);
    Tensor<2, 3> dphi_dF;
    if (reacting)
      dphi_dF = 2. * (e.F * Tensor<2, 3>(e.reaction.dphi_s_dC));
    for (unsigned int o = 0; o < no; ++o)
      {
        const double *src  = &e.D_phi[o * nv];
        double       *dst  = &e.D[o * nx];
        const double  dphi = src[nx];
        for (unsigned int i = 0; i < nx; ++i)
          dst[i] = src[i];
        if (!reacting)
          continue;
        for (unsigned int a = 0; a < 3; ++a)
          for (unsigned int b = 0; b < 3; ++b)
            dst[3 * a + b] += dphi * dphi_dF[a][b];
        if (plasmin_index >= 0)
          dst[13 + plasmin_index] += dphi * e.reaction.dphi_s_dc_pl;
        if (fibroblast_index >= 0)
          dst[13 + fibroblast_index] += dphi * e.reaction.dphi_s_dc_fb;
      }
    // The solid stress depends on the concentrations through the reactions: the u rows
    // (P_fluid outputs 0..8 enter R_u exactly as F S does) get F dS/dc.
    if (reacting)
      for (const auto &[index, dS] : {std::make_pair(plasmin_index, &e.reaction.dS_dc_pl),
                                      std::make_pair(fibroblast_index, &e.reaction.dS_dc_fb)})
        if (index >= 0)
          {
            const Tensor<2, 3> FdS = e.F * Tensor<2, 3>(*dS);
            for (unsigned int a = 0; a < 3; ++a)
              for (unsigned int b = 0; b < 3; ++b)
                e.D[(3 * a + b) * nx + 13 + index] += FdS[a][b];
          }
  }

  template <int dim>
  void
  MixtureProblem<dim>::assemble(const bool    with_matrix,
                                const Vector &state,
                                Vector       &residual,
                                const bool    apply_constraints)
  {
    Vector state_ghosted(owned, relevant, mpi);
    state_ghosted = state;

    if (with_matrix)
      jacobian = 0.;
    residual = 0.;

    const unsigned int     n_comp         = dim + 1 + n_solutes;
    const unsigned int     N              = n_solutes;
    const unsigned int     nx             = physics::n_point_inputs(N);
    const unsigned int     no             = physics::n_point_outputs(N);
    hp::FEValues<dim>     &hp_fe_values   = cell_values();
    hp::FEFaceValues<dim> &hp_face_values = face_values();

    std::map<types::boundary_id, double> pressure_at, flux_at;
    // (boundary, solute) -> prescribed outward solute flux
    std::map<std::pair<types::boundary_id, unsigned int>, double> solute_flux_at;
    for (const BoundaryEntry &e : par.bc.pressure)
      pressure_at[e.boundary_id] += e.value * curves.get(e.curve).value(time);
    for (const BoundaryEntry &e : par.bc.fluid_flux)
      flux_at[e.boundary_id] += e.value * curves.get(e.curve).value(time);
    for (const BoundaryEntry &e : par.bc.solute_flux)
      solute_flux_at[{e.boundary_id, solute_index(e.component)}] +=
        e.value * curves.get(e.curve).value(time);

    FullMatrix<double>                        cell_matrix;
    dealii::Vector<double>                    cell_rhs;
    std::vector<types::global_dof_index>      dofs;
    std::vector<dealii::Vector<double>>      &vals  = scratch_values;
    std::vector<std::vector<Tensor<1, dim>>> &grads = scratch_gradients;
    // Per-dof shape data at one quadrature point: the value and the 3D-embedded gradient.
    std::vector<unsigned int> comp;
    std::vector<double>       N_val;
    std::vector<Tensor<1, 3>> gradN;
    // d out / d dof_j, output-major (Dj[o * n + j]). For the stress outputs o < 9 it holds the
    // whole linearised first Piola stress, solid part included (see Q below).
    std::vector<double> Dj;
    PointEvaluation     e;
    // The same on faces.
    std::vector<dealii::Vector<double>>      fvals;
    std::vector<std::vector<Tensor<1, dim>>> fgrads;

    bool        failed = false;
    std::string failure;

    for (const auto &cell : dof_handler.active_cell_iterators())
      {
        if (!cell->is_locally_owned())
          continue;
        hp_fe_values.reinit(cell);
        const FEValues<dim> &fv  = hp_fe_values.get_present_fe_values();
        const auto          &cfe = cell->get_fe();
        const unsigned int   n   = cfe.n_dofs_per_cell();
        const unsigned int   nq  = fv.n_quadrature_points;
        cell_matrix.reinit(n, n);
        cell_rhs.reinit(n);
        dofs.resize(n);
        cell->get_dof_indices(dofs);
        resize_point_data(nq, n_comp, vals, grads);
        fv.get_function_values(state_ghosted, vals);
        fv.get_function_gradients(state_ghosted, grads);
        comp.resize(n);
        N_val.resize(n);
        gradN.resize(n);
        Dj.resize(n * no);
        for (unsigned int i = 0; i < n; ++i)
          comp[i] = cfe.system_to_component_index(i).first;

        const auto hist = history.get_data(cell);
        try
          {
            for (unsigned int q = 0; q < nq; ++q)
              {
                const Point<dim> &x = fv.quadrature_point(q);
                const double      R = x[0];
                const double      w = fv.JxW(q) * weight(x);
                evaluate_point(vals[q],
                               grads[q],
                               R,
                               hist[q].get(),
                               reaction_dt,
                               true,
                               with_matrix,
                               e,
                               is_solid(cell));
                Tensor<2, 3> P = e.F * Tensor<2, 3>(e.S);
                for (unsigned int a = 0; a < 3; ++a)
                  for (unsigned int b = 0; b < 3; ++b)
                    P[a][b] += e.out[3 * a + b];
                const std::vector<double> &sn = hist[q]->storage_n;

                for (unsigned int i = 0; i < n; ++i)
                  {
                    N_val[i] = fv.shape_value(i, q);
                    gradN[i] = embed_vector<dim>(fv.shape_grad(i, q));
                  }
                for (unsigned int i = 0; i < n; ++i)
                  {
                    const unsigned int c = comp[i];
                    if (c < dim)
                      {
                        // P : G_i with G_i = e_c (x) Grad N_i (+ the hoop entry N_i / R).
                        double s = 0.;
                        for (unsigned int b = 0; b < dim; ++b)
                          s += P[c][b] * gradN[i][b];
                        if (axisymmetric && c == 0)
                          s += P[2][2] * (N_val[i] / R);
                        cell_rhs(i) -= s * w;
                      }
                    else
                      {
                        // storage and flux outputs of this field
                        const unsigned int f        = c - dim; // 0: fluid, 1 + k: solute k
                        const unsigned int os       = f == 0 ? 9 : 13 + (f - 1);
                        const unsigned int of       = f == 0 ? 10 : 13 + N + 3 * (f - 1);
                        double             flux_dot = 0.;
                        for (unsigned int a = 0; a < 3; ++a)
                          flux_dot += gradN[i][a] * e.out[of + a];
                        cell_rhs(i) -= (N_val[i] * (e.out[os] - sn[f]) - dt * flux_dot) * w;
                      }
                  }
                if (!with_matrix)
                  continue;

                // The linearised first Piola stress for a displacement gradient G is
                //   dP(G) = D_P : G + G S + F (CC : sym(F^T G)),
                // and the u rows take G_i : dP(G_j) (because sym(F^T G_i) : A = G_i : F A for
                // a symmetric A). dP is linear in G: Q[3a+b] = dP(e_a (x) e_b), so that a
                // u dof, whose G_j has one row (plus the hoop entry), needs 3 (4) terms.
                const double      *D = e.D.data();
                double             Q[9][9];
                const Tensor<2, 3> FT = transpose(e.F);
                for (unsigned int a = 0; a < 3; ++a)
                  for (unsigned int b = 0; b < 3; ++b)
                    {
                      double *q_ab = Q[3 * a + b];
                      // sym(F^T (e_a (x) e_b)) = sym(F[a][.] (x) e_b)
                      SymmetricTensor<2, 3> dE;
                      for (unsigned int r = 0; r < 3; ++r)
                        dE[r][b] += (r == b ? 1. : 0.5) * FT[r][a];
                      const Tensor<2, 3> T = e.F * Tensor<2, 3>(e.CC * dE);
                      for (unsigned int r = 0; r < 3; ++r)
                        for (unsigned int s = 0; s < 3; ++s)
                          q_ab[3 * r + s] =
                            D[(3 * r + s) * nx + 3 * a + b] + T[r][s] + (r == a ? e.S[b][s] : 0.);
                    }

                // Everything that depends on j alone.
                for (unsigned int j = 0; j < n; ++j)
                  {
                    const unsigned int c = comp[j];
                    if (c < dim)
                      {
                        // the non-zero entries of G_j: (c, b) and the hoop entry (2, 2)
                        unsigned int idx[4];
                        double       v[4];
                        unsigned int m = 0;
                        for (unsigned int b = 0; b < dim; ++b, ++m)
                          {
                            idx[m] = 3 * c + b;
                            v[m]   = gradN[j][b];
                          }
                        if (axisymmetric && c == 0)
                          {
                            idx[m] = 8;
                            v[m]   = N_val[j] / R;
                            ++m;
                          }
                        for (unsigned int o = 0; o < 9; ++o)
                          {
                            double s = 0.;
                            for (unsigned int k = 0; k < m; ++k)
                              s += v[k] * Q[idx[k]][o];
                            Dj[o * n + j] = s;
                          }
                        for (unsigned int o = 9; o < no; ++o)
                          {
                            const double *row = &D[o * nx];
                            double        s   = 0.;
                            for (unsigned int k = 0; k < m; ++k)
                              s += v[k] * row[idx[k]];
                            Dj[o * n + j] = s;
                          }
                      }
                    else
                      {
                        const unsigned int f  = c - dim;
                        const unsigned int iv = f == 0 ? 9 : 13 + (f - 1);
                        const unsigned int ig = f == 0 ? 10 : 13 + N + 3 * (f - 1);
                        const double       nj = N_val[j];
                        const double       g0 = gradN[j][0], g1 = gradN[j][1], g2 = gradN[j][2];
                        for (unsigned int o = 0; o < no; ++o)
                          {
                            const double *row = &D[o * nx];
                            Dj[o * n + j] =
                              row[iv] * nj + row[ig] * g0 + row[ig + 1] * g1 + row[ig + 2] * g2;
                          }
                      }
                  }
                for (unsigned int i = 0; i < n; ++i)
                  {
                    const unsigned int ci  = comp[i];
                    double *const      row = &cell_matrix(i, 0);
                    if (ci < dim)
                      {
                        // G_i : dP_j over the non-zero entries of G_i
                        const double *d0 = &Dj[(3 * ci) * n];
                        const double *d1 = &Dj[(3 * ci + 1) * n];
                        const double  a0 = gradN[i][0] * w, a1 = gradN[i][1] * w;
                        if (dim == 3)
                          add_rows<3>(row,
                                      {d0, d1, &Dj[(3 * ci + 2) * n]},
                                      {a0, a1, gradN[i][2] * w},
                                      n);
                        else
                          add_rows<2>(row, {d0, d1}, {a0, a1}, n);
                        if (axisymmetric && ci == 0)
                          add_rows<1>(row, {&Dj[8 * n]}, {N_val[i] / R * w}, n);
                      }
                    else
                      {
                        const unsigned int f  = ci - dim;
                        const unsigned int os = f == 0 ? 9 : 13 + (f - 1);
                        const unsigned int of = f == 0 ? 10 : 13 + N + 3 * (f - 1);
                        add_rows<4>(
                          row,
                          {&Dj[os * n], &Dj[of * n], &Dj[(of + 1) * n], &Dj[(of + 2) * n]},
                          {N_val[i] * w,
                           -dt * w * gradN[i][0],
                           -dt * w * gradN[i][1],
                           -dt * w * gradN[i][2]},
                          n);
                      }
                  }
              }
            // Boundary terms: follower pressure, prescribed fluid and solute fluxes.
            for (const auto f : cell->face_indices())
              {
                if (!cell->face(f)->at_boundary())
                  continue;
                const types::boundary_id bid             = cell->face(f)->boundary_id();
                const auto               pit             = pressure_at.find(bid);
                const auto               fit             = flux_at.find(bid);
                bool                     any_solute_flux = false;
                for (unsigned int k = 0; k < N; ++k)
                  any_solute_flux = any_solute_flux || solute_flux_at.count({bid, k});
                if (pit == pressure_at.end() && fit == flux_at.end() && !any_solute_flux)
                  continue;
                hp_face_values.reinit(cell, f);
                const FEFaceValues<dim> &ff = hp_face_values.get_present_fe_values();
                const unsigned int       nf = ff.n_quadrature_points;
                resize_point_data(nf, n_comp, fvals, fgrads);
                ff.get_function_values(state_ghosted, fvals);
                ff.get_function_gradients(state_ghosted, fgrads);
                for (unsigned int q = 0; q < nf; ++q)
                  {
                    const Point<dim> &x = ff.quadrature_point(q);
                    const double      w = ff.JxW(q) * weight(x);
                    for (unsigned int i = 0; i < n; ++i)
                      {
                        if (comp[i] == dim && fit != flux_at.end())
                          cell_rhs(i) -= dt * ff.shape_value(i, q) * fit->second * w;
                        if (comp[i] > dim)
                          {
                            const auto it = solute_flux_at.find({bid, comp[i] - dim - 1});
                            if (it != solute_flux_at.end())
                              cell_rhs(i) -= dt * ff.shape_value(i, q) * it->second * w;
                          }
                      }
                    if (pit == pressure_at.end())
                      continue;
                    const double   pn = pit->second;
                    Tensor<2, dim> gu;
                    Tensor<1, dim> uv;
                    for (unsigned int a = 0; a < dim; ++a)
                      {
                        uv[a] = fvals[q][a];
                        gu[a] = fgrads[q][a];
                      }
                    const Tensor<2, 3> F =
                      unit_symmetric_tensor<3>() + embed_gradient<dim>(gu, uv, x[0], axisymmetric);
                    const double       J      = determinant(F);
                    const Tensor<2, 3> F_inv  = invert(F);
                    const Tensor<1, 3> N0     = embed_vector<dim>(ff.normal_vector(q));
                    const Tensor<1, 3> FinvTN = transpose(F_inv) * N0;
                    const Tensor<1, 3> t      = (pn * J) * FinvTN; // = -traction * da/dA
                    for (unsigned int i = 0; i < n; ++i)
                      if (comp[i] < dim)
                        cell_rhs(i) -= ff.shape_value(i, q) * t[comp[i]] * w;
                    if (!with_matrix)
                      continue;
                    for (unsigned int i = 0; i < n; ++i)
                      N_val[i] = ff.shape_value(i, q);
                    for (unsigned int j = 0; j < n; ++j)
                      {
                        const unsigned int cj = comp[j];
                        if (cj >= dim)
                          continue;
                        Tensor<2, 3>         Gj;
                        const Tensor<1, dim> gN = ff.shape_grad(j, q);
                        for (unsigned int b = 0; b < dim; ++b)
                          Gj[cj][b] = gN[b];
                        if (axisymmetric && cj == 0)
                          Gj[2][2] = N_val[j] / x[0];
                        const Tensor<2, 3> Lj = Gj * F_inv;
                        const Tensor<1, 3> dt_vec =
                          (pn * J) * (trace(Lj) * FinvTN - transpose(Lj) * FinvTN);
                        for (unsigned int i = 0; i < n; ++i)
                          if (comp[i] < dim)
                            cell_matrix(i, j) += N_val[i] * dt_vec[comp[i]] * w;
                      }
                  }
              }
          }
        catch (const PhysicsError &ex)
          {
            failed  = true;
            failure = ex.what();
            break;
          }

        if (apply_constraints)
          {
            if (with_matrix)
              constraints.distribute_local_to_global(
                cell_matrix, cell_rhs, dofs, jacobian, residual);
            else
              constraints.distribute_local_to_global(cell_rhs, dofs, residual);
          }
        else
          residual.add(dofs, cell_rhs);
      }

    // Every rank learns of a failure anywhere, so that all of them cut the step together.
    if (with_matrix)
      jacobian.compress(VectorOperation::add);
    residual.compress(VectorOperation::add);
    if (Utilities::MPI::max(failed ? 1 : 0, mpi) > 0)
      throw PhysicsError(failed ? failure : std::string("inadmissible state on another rank"));
  }

  template <int dim>
  void
  MixtureProblem<dim>::field_norms(const Vector &v, std::vector<double> &norms) const
  {
    std::vector<double> local(n_fields, 0.);
    norms.assign(n_fields, 0.);
    unsigned int k = 0;
    for (const auto i : owned)
      {
        const unsigned int f = field_of_owned[k++];
        if (constraints.is_constrained(i))
          continue;
        local[f] += v[i] * v[i];
      }
    for (unsigned int f = 0; f < n_fields; ++f)
      norms[f] = std::sqrt(Utilities::MPI::sum(local[f], mpi));
  }

  template <int dim>
  void
  MixtureProblem<dim>::solve_linear()
  {
    newton_update = 0.;
    if (par.solver.type == "direct")
      {
        // KLU through Amesos, as TrilinosWrappers::SolverDirect does, but keeping the solver:
        // the ordering (symbolic factorisation) depends on the sparsity pattern alone, which
        // is fixed, so only the numeric factorisation (with pivoting) is redone per solve.
        const Epetra_CrsMatrix &A = jacobian.trilinos_matrix();
        if (!direct_solver || direct_matrix != &A)
          {
            direct_solver.reset();
            direct_problem =
              std::make_unique<Epetra_LinearProblem>(const_cast<Epetra_CrsMatrix *>(&A),
                                                     &newton_update.trilinos_vector(),
                                                     &rhs.trilinos_vector());
            Amesos factory;
            direct_solver.reset(factory.Create("Amesos_Klu", *direct_problem));
            AssertThrow(direct_solver != nullptr,
                        ExcMessage("Trilinos was not configured with Amesos_Klu"));
            const int ierr = direct_solver->SymbolicFactorization();
            AssertThrow(ierr == 0, TrilinosWrappers::SolverDirect::ExcTrilinosError(ierr));
            direct_matrix = &A;
          }
        direct_problem->SetLHS(&newton_update.trilinos_vector());
        direct_problem->SetRHS(&rhs.trilinos_vector());
        int ierr = direct_solver->NumericFactorization();
        AssertThrow(ierr == 0, TrilinosWrappers::SolverDirect::ExcTrilinosError(ierr));
        ierr = direct_solver->Solve();
        AssertThrow(ierr == 0, TrilinosWrappers::SolverDirect::ExcTrilinosError(ierr));
      }
    else
      {
        SolverControl                                     control(par.solver.max_iterations,
                              par.solver.tolerance * std::max(rhs.l2_norm(), 1e-300));
        TrilinosWrappers::PreconditionILU                 ilu;
        TrilinosWrappers::PreconditionILU::AdditionalData data(2, 0., 1., 0);
        ilu.initialize(jacobian, data);
        TrilinosWrappers::SolverGMRES gmres(control,
                                            TrilinosWrappers::SolverGMRES::AdditionalData(false,
                                                                                          200));
        try
          {
            gmres.solve(jacobian, newton_update, rhs, ilu);
          }
        catch (const std::exception &)
          {
            throw PhysicsError("iterative linear solver did not converge in " +
                               std::to_string(par.solver.max_iterations) + " iterations");
          }
      }
    constraints.distribute(newton_update);
  }

  template <int dim>
  unsigned int
  MixtureProblem<dim>::newton(NewtonHistory &hist)
  {
    const auto          &np = par.newton;
    std::vector<double>  ref(n_fields, 0.), res(n_fields, 0.), sol(n_fields, 0.);
    std::vector<double>  last_upd(n_fields, 0.);
    std::vector<double> &scale = solution_scale;
    std::fill(last_upd.begin(), last_upd.end(), std::numeric_limits<double>::infinity());
    hist.residual.clear();
    hist.update.clear();
    auto merit = [&](const std::vector<double> &r) {
      double m = 0.;
      for (unsigned int f = 0; f < n_fields; ++f)
        m += std::pow(r[f] / std::max(ref[f], 1e-300), 2);
      return std::sqrt(m);
    };

    for (unsigned int it = 0; it <= np.max_iterations; ++it)
      {
        make_constraints(it > 0);
        assemble(true, solution, rhs, true);
        field_norms(rhs, res);
        for (unsigned int f = 0; f < n_fields; ++f)
          if (it <= 1)
            {
              ref[f]          = std::max(ref[f], res[f]);
              residual_run[f] = std::max(residual_run[f], ref[f]);
            }
        field_norms(solution, sol);

        bool converged = it > 0;
        for (unsigned int f = 0; f < n_fields; ++f)
          {
            const bool r_ok =
              res[f] <= np.residual_tolerance * residual_run[f] || res[f] <= np.absolute_residual;
            // Relative to the largest norm the field has had in the run: a field that decays
            // to zero (the pore pressure after consolidation) must not demand ever more digits.
            scale[f]        = std::max(scale[f], sol[f]);
            const bool u_ok = last_upd[f] <= np.update_tolerance * std::max(scale[f], 1e-12) ||
                              last_upd[f] <= 1e-15;
            converged = converged && r_ok && u_ok;
          }
        std::vector<double> rr(n_fields), uu(n_fields);
        for (unsigned int f = 0; f < n_fields; ++f)
          {
            rr[f] = res[f] / std::max(ref[f], 1e-300);
            uu[f] = it == 0 ? 1. : last_upd[f] / std::max(scale[f], 1e-300);
          }
        hist.residual.push_back(rr);
        hist.update.push_back(uu);
        {
          std::ostringstream s;
          s << "    it " << std::setw(2) << it;
          for (unsigned int f = 0; f < n_fields; ++f)
            s << "  |R_" << field_names[f] << "| " << fmt(res[f]) << " (" << fmt(rr[f], 2) << ")";
          for (unsigned int f = 0; f < n_fields; ++f)
            s << "  |du_" << field_names[f] << "| " << fmt(uu[f], 2);
          if (log.is_open())
            log << s.str() << '\n';
        }
        if (converged)
          return it;
        if (it == np.max_iterations)
          break;

        solve_linear();
        // Update norms over all dofs (the constrained ones carry the boundary increment).
        {
          std::vector<double> local(n_fields, 0.);
          unsigned int        k = 0;
          for (const auto i : owned)
            local[field_of_owned[k++]] += newton_update[i] * newton_update[i];
          for (unsigned int f = 0; f < n_fields; ++f)
            last_upd[f] = std::sqrt(Utilities::MPI::sum(local[f], mpi));
        }

        // Backtracking line search on the normalised residual, from the second iteration on
        // (the first carries the boundary increment and is taken whole).
        const double m0    = merit(res);
        double       alpha = 1.;
        Vector       trial(solution);
        trial.add(alpha, newton_update);
        if (np.line_search && it > 0)
          {
            make_constraints(true);
            for (unsigned int ls = 0; ls < 6; ++ls)
              {
                bool                ok = true;
                std::vector<double> r_trial(n_fields, 0.);
                try
                  {
                    assemble(false, trial, rhs, true);
                    field_norms(rhs, r_trial);
                    bool small = true; // at the round-off floor there is nothing to decrease
                    for (unsigned int f = 0; f < n_fields; ++f)
                      small = small && (r_trial[f] <= np.residual_tolerance * residual_run[f] ||
                                        r_trial[f] <= np.absolute_residual);
                    ok = small || merit(r_trial) <= (1. - 1e-4 * alpha) * m0;
                  }
                catch (const PhysicsError &)
                  {
                    ok = false;
                  }
                if (ok)
                  break;
                alpha *= 0.5;
                trial = solution;
                trial.add(alpha, newton_update);
              }
            if (alpha < 1. && log.is_open())
              log << "    line search: step " << alpha << '\n';
          }
        solution         = trial;
        solution_ghosted = solution;
        for (unsigned int f = 0; f < n_fields; ++f)
          last_upd[f] *= alpha;
      }
    throw PhysicsError("Newton did not converge in " + std::to_string(np.max_iterations) +
                       " iterations");
  }

  template <int dim>
  template <typename Select, typename Point, typename CellDone>
  void
  MixtureProblem<dim>::for_each_point(const Select   &select,
                                      const Point    &point,
                                      const CellDone &cell_done,
                                      const double    react_dt,
                                      const bool      write_trial)
  {
    hp::FEValues<dim>                        &hp_fe_values = cell_values();
    const unsigned int                        n_comp       = dim + 1 + n_solutes;
    std::vector<dealii::Vector<double>>      &vals         = scratch_values;
    std::vector<std::vector<Tensor<1, dim>>> &grads        = scratch_gradients;
    PointEvaluation                           e;
    for (const auto &cell : dof_handler.active_cell_iterators())
      if (cell->is_locally_owned() && select(cell))
        {
          hp_fe_values.reinit(cell);
          const FEValues<dim> &fv = hp_fe_values.get_present_fe_values();
          const unsigned int   nq = fv.n_quadrature_points;
          resize_point_data(nq, n_comp, vals, grads);
          fv.get_function_values(solution_ghosted, vals);
          fv.get_function_gradients(solution_ghosted, grads);
          const auto hist = history.get_data(cell);
          for (unsigned int q = 0; q < nq; ++q)
            {
              evaluate_point(vals[q],
                             grads[q],
                             fv.quadrature_point(q)[0],
                             hist[q].get(),
                             react_dt,
                             write_trial,
                             false,
                             e,
                             is_solid(cell));
              point(cell, fv, q, vals[q], e, *hist[q]);
            }
          cell_done(cell);
        }
  }

  template <int dim>
  void
  MixtureProblem<dim>::commit_history()
  {
    materials::HistoryMemory memory;
    double                   n_points = 0.;
    for_each_point([](const auto &) { return true; },
                   [&](const auto &,
                       const auto &,
                       unsigned int,
                       const auto &,
                       const PointEvaluation &e,
                       PointHistory          &h) {
                     h.J_n = e.J;
                     if (h.fibres && h.fibres->trial.valid)
                       {
                         h.fibre_cache->valid = false;
                         fibres->commit(*h.fibres);
                         h.phi_s = h.fibres->old.phi_s;
                       }
                     if (h.fibres)
                       {
                         memory += h.fibres->memory();
                         n_points += 1.;
                       }
                     h.phi_s_n      = h.phi_s;
                     h.storage_n[0] = e.out[9];
                     for (unsigned int k = 0; k < n_solutes; ++k)
                       h.storage_n[1 + k] = e.out[13 + k];
                   },
                   [](const auto &) {},
                   reaction_dt,
                   true);
    if (fibres)
      {
        const double sums[3] = {double(memory.bytes), double(memory.n_generations), n_points};
        double       total[3];
        Utilities::MPI::sum(ArrayView<const double>(sums, 3), mpi, ArrayView<double>(total, 3));
        summary.max_generations = Utilities::MPI::max(memory.max_generations_per_direction, mpi);
        summary.history_bytes_per_point = total[0] / std::max(total[2], 1.);
        history_report = "fibre history: " + fmt(total[1] / std::max(total[2], 1.), 3) +
                         " generations and " + fmt(summary.history_bytes_per_point, 3) +
                         " bytes per point, at most " + std::to_string(summary.max_generations) +
                         " generations in one direction";
      }
  }



  template <int dim>
  void
  MixtureProblem<dim>::record_probes_and_boundaries()
  {
    const unsigned int n_comp = dim + 1 + n_solutes;
    const unsigned int zz     = axisymmetric ? 1 : 2; // the z axis in the 3x3 embedding
    // Probes: the rank owning the cell around the point evaluates; a sum gathers the values.
    // Per probe: u (dim), p-tilde, J, then per solute c and d_zz; with fibres rho_f, rho_c,
    // phi_s and the 45 + 45 densities per direction, from the nearest quadrature point.
    constexpr unsigned int n_dir       = materials::n_microsphere_directions;
    const unsigned int     n_basic     = dim + 2 + 2 * n_solutes;
    const unsigned int     n_per_probe = n_basic + (fibres ? 3 + 2 * n_dir : 0);
    std::vector<double>    local(par.output.probes.size() * n_per_probe, 0.);
    std::vector<double>    found(par.output.probes.size(), 0.);
    for (unsigned int k = 0; k < par.output.probes.size(); ++k)
      {
        Point<dim> x;
        for (unsigned int d = 0; d < dim; ++d)
          x[d] = par.output.probes[k].x[d];
        try
          {
            const auto cp = GridTools::find_active_cell_around_point(mapping, dof_handler, x);
            if (cp.first.state() != IteratorState::valid || !cp.first->is_locally_owned())
              continue;
            const Quadrature<dim> qx(GeometryInfo<dim>::project_to_unit_cell(cp.second));
            FEValues<dim> fv(mapping[0], cp.first->get_fe(), qx, update_values | update_gradients);
            fv.reinit(cp.first);
            std::vector<dealii::Vector<double>>      v(1, dealii::Vector<double>(n_comp));
            std::vector<std::vector<Tensor<1, dim>>> g(1, std::vector<Tensor<1, dim>>(n_comp));
            fv.get_function_values(solution_ghosted, v);
            fv.get_function_gradients(solution_ghosted, g);
            PointEvaluation e;
            evaluate_point(
              v[0], g[0], std::max(x[0], 1e-12), nullptr, 0., false, false, e, is_solid(cp.first));
            double *out = &local[k * n_per_probe];
            for (unsigned int a = 0; a <= dim; ++a)
              out[a] = v[0][a];
            out[dim + 1]                   = e.J;
            const SymmetricTensor<2, 3> bb = symmetrize(e.F * transpose(e.F));
            for (unsigned int s = 0; s < n_solutes; ++s)
              {
                const auto &st           = transport.solutes[s];
                out[dim + 2 + 2 * s]     = v[0][dim + 1 + s];
                out[dim + 2 + 2 * s + 1] = st.d0 + st.d1 * std::pow(e.J, st.m - 1.) * bb[zz][zz];
              }
            if (fibres && !is_solid(cp.first))
              {
                // The quadrature point of the cell nearest to the probe.
                FEValues<dim> fq(mapping[0],
                                 cp.first->get_fe(),
                                 quadrature[0],
                                 update_quadrature_points);
                fq.reinit(cp.first);
                unsigned int best = 0;
                for (unsigned int q = 1; q < fq.n_quadrature_points; ++q)
                  if (fq.quadrature_point(q).distance(x) < fq.quadrature_point(best).distance(x))
                    best = q;
                const auto &st = *history.get_data(cp.first)[best]->fibres;
                const bool  tr = st.trial.valid; // the step's end state
                double     *fo = out + n_basic;
                fo[2]          = tr ? st.trial.phi_s : st.old.phi_s;
                const auto &w  = materials::microsphere_rule().weights;
                for (unsigned int b = 0; b < n_dir; ++b)
                  {
                    fo[3 + b]         = tr ? st.trial.rho_f[b] : st.old.fibrin.rho[b];
                    fo[3 + n_dir + b] = tr ? st.trial.rho_c[b] : st.old.collagen.rho[b];
                    fo[0] += w[b] * fo[3 + b];
                    fo[1] += w[b] * fo[3 + n_dir + b];
                  }
              }
            found[k] = 1.;
          }
        catch (const std::exception &)
          {}
      }
    Utilities::MPI::sum(local, mpi, local);
    Utilities::MPI::sum(found, mpi, found);
    for (unsigned int k = 0; k < found.size(); ++k)
      {
        if (found[k] == 0.)
          throw InputError("Output/Probes: point '" + par.output.probes[k].name +
                           "' is outside the mesh");
        for (unsigned int j = 0; j < n_per_probe; ++j)
          local[k * n_per_probe + j] /= found[k];
      }

    // Boundary reports from the unconstrained residual: at a boundary dof the internal force
    // of the converged state is the reaction; for p-tilde and each solute it is the step's
    // change of the amount, -dt times the outflow.
    std::vector<double> bvals;
    if (!par.output.boundary_reports.empty())
      {
        Vector full(owned, mpi);
        assemble(false, solution, full, false);
        std::vector<double>                  sums(par.output.boundary_reports.size() * n_comp, 0.);
        std::vector<types::global_dof_index> fdofs;
        for (unsigned int k = 0; k < par.output.boundary_reports.size(); ++k)
          {
            std::set<types::global_dof_index> seen;
            // Ghost cells too: a dof this rank owns may lie only on a neighbour's face.
            for (const auto &cell : dof_handler.active_cell_iterators())
              if (!cell->is_artificial())
                for (const auto f : cell->face_indices())
                  if (cell->face(f)->at_boundary() &&
                      cell->face(f)->boundary_id() == par.output.boundary_reports[k])
                    {
                      const auto &cfe = cell->get_fe();
                      fdofs.resize(cfe.n_dofs_per_face());
                      cell->face(f)->get_dof_indices(fdofs, cell->active_fe_index());
                      for (unsigned int i = 0; i < fdofs.size(); ++i)
                        if (owned.is_element(fdofs[i]) && seen.insert(fdofs[i]).second)
                          sums[k * n_comp + cfe.face_system_to_component_index(i).first] -=
                            full[fdofs[i]];
                    }
          }
        Utilities::MPI::sum(sums, mpi, sums);
        for (unsigned int k = 0; k < par.output.boundary_reports.size(); ++k)
          {
            // Sum of R_u at the boundary's dofs: the force the supports apply, int P N dA.
            for (unsigned int c = 0; c < dim; ++c)
              bvals.push_back(sums[k * n_comp + c]);
            for (unsigned int c = dim; c < n_comp; ++c)
              bvals.push_back(-sums[k * n_comp + c] / dt);
          }
      }

    // Total amount of each solute, int (J - phi_s) c dV, and the fluid volume.
    // With several mixture regions, also per region (material id) after the totals.
    const unsigned int n_per    = 1 + n_solutes;
    const unsigned int n_groups = mixture_ids.size() > 1 ? 1 + mixture_ids.size() : 1;
    // With fibres, after the groups: mixture volume int J, solid volume int phi_s, and the
    // fibrin and collagen masses int rho dV (referential densities, reference volume).
    const unsigned int  n_fibre_amounts = fibres ? 4 : 0;
    std::vector<double> amounts(n_per * n_groups + n_fibre_amounts, 0.);
    for_each_point([&](const auto &cell) { return !is_solid(cell); }, // the mixture's amounts only
                   [&](const auto        &cell,
                       const auto        &fv,
                       const unsigned int q,
                       const auto &,
                       const PointEvaluation &e,
                       const PointHistory &) {
                     const double       w = fv.JxW(q) * weight(fv.quadrature_point(q));
                     const unsigned int g =
                       n_groups == 1 ?
                         0 :
                         1 +
                           (std::find(mixture_ids.begin(), mixture_ids.end(), cell->material_id()) -
                            mixture_ids.begin());
                     // The total (group 0), and the region's own group when there are several.
                     const unsigned int groups[2] = {0u, g};
                     for (unsigned int k = 0; k < (g > 0 ? 2u : 1u); ++k)
                       {
                         amounts[groups[k] * n_per] += e.out[9] * w;
                         for (unsigned int s = 0; s < n_solutes; ++s)
                           amounts[groups[k] * n_per + 1 + s] += e.out[13 + s] * w;
                       }
                     if (n_fibre_amounts > 0)
                       {
                         double *fa = &amounts[n_per * n_groups];
                         fa[0] += e.J * w;
                         fa[1] += e.phi_s * w;
                         fa[2] += e.reaction.rho_f * w;
                         fa[3] += e.reaction.rho_c * w;
                       }
                   },
                   [](const auto &) {},
                   reaction_dt,
                   true);
    Utilities::MPI::sum(amounts, mpi, amounts);

    if (summary.probes.columns.empty())
      {
        const std::vector<std::string> cn = axisymmetric ?
                                              std::vector<std::string>{"ur", "uz"} :
                                              std::vector<std::string>{"ux", "uy", "uz"};
        summary.probes.columns.push_back("time");
        for (const auto &pp : par.output.probes)
          {
            for (const auto &c : cn)
              summary.probes.columns.push_back(pp.name + "_" + c);
            summary.probes.columns.push_back(pp.name + "_p");
            summary.probes.columns.push_back(pp.name + "_J");
            for (const auto &sol : par.solutes.list)
              {
                summary.probes.columns.push_back(pp.name + "_" + sol.name);
                summary.probes.columns.push_back(pp.name + "_" + sol.name + "_dzz");
              }
            if (fibres)
              for (const char *c : {"_rho_f", "_rho_c", "_phi_s"})
                summary.probes.columns.push_back(pp.name + c);
          }
        if (fibres)
          for (const auto &pp : par.output.probes)
            for (const char *family : {"fibrin", "collagen"})
              {
                Table t;
                t.columns.push_back("time");
                for (unsigned int b = 0; b < n_dir; ++b)
                  t.columns.push_back("d" + Utilities::int_to_string(b + 1, 2));
                summary.direction_tables.emplace_back("probe_" + pp.name + "_" + family + ".csv",
                                                      t);
              }
        const std::vector<std::string> fn = axisymmetric ?
                                              std::vector<std::string>{"Fr", "Fz"} :
                                              std::vector<std::string>{"Fx", "Fy", "Fz"};
        summary.boundaries.columns.push_back("time");
        for (const auto id : par.output.boundary_reports)
          {
            for (const auto &c : fn)
              summary.boundaries.columns.push_back("b" + std::to_string(id) + "_" + c);
            summary.boundaries.columns.push_back("b" + std::to_string(id) + "_Q");
            for (const auto &sol : par.solutes.list)
              summary.boundaries.columns.push_back("b" + std::to_string(id) + "_" + sol.name +
                                                   "_Q");
          }
        summary.amounts.columns = {"time", "fluid_volume"};
        for (const auto &sol : par.solutes.list)
          summary.amounts.columns.push_back(sol.name);
        if (mixture_ids.size() > 1)
          for (const auto id : mixture_ids)
            {
              summary.amounts.columns.push_back("fluid_volume@" + std::to_string(id));
              for (const auto &sol : par.solutes.list)
                summary.amounts.columns.push_back(sol.name + "@" + std::to_string(id));
            }
        if (fibres)
          for (const char *c : {"mixture_volume", "solid_volume", "fibrin", "collagen"})
            summary.amounts.columns.push_back(c);
      }
    std::vector<double> row{time};
    for (unsigned int k = 0; k < par.output.probes.size(); ++k)
      {
        const double *pv = &local[k * n_per_probe];
        row.insert(row.end(), pv, pv + n_basic + (fibres ? 3 : 0));
        if (fibres)
          for (unsigned int f = 0; f < 2; ++f)
            {
              std::vector<double> drow{time};
              drow.insert(drow.end(),
                          pv + n_basic + 3 + f * n_dir,
                          pv + n_basic + 3 + (f + 1) * n_dir);
              summary.direction_tables[2 * k + f].second.rows.push_back(drow);
            }
      }
    summary.probes.rows.push_back(row);
    std::vector<double> brow{time};
    brow.insert(brow.end(), bvals.begin(), bvals.end());
    summary.boundaries.rows.push_back(brow);
    std::vector<double> arow{time};
    arow.insert(arow.end(), amounts.begin(), amounts.end());
    summary.amounts.rows.push_back(arow);

    if (Utilities::MPI::this_mpi_process(mpi) == 0 && !par.output.directory.empty())
      for (const auto &[t, name] : {std::make_pair(&summary.probes, "probes.csv"),
                                    std::make_pair(&summary.boundaries, "boundaries.csv"),
                                    std::make_pair(&summary.amounts, "amounts.csv")})
        {
          write_atomically(par.output.directory + "/" + name, table_csv(*t));
        }
    if (Utilities::MPI::this_mpi_process(mpi) == 0 && !par.output.directory.empty())
      for (const auto &[name, t] : summary.direction_tables)
        write_atomically(par.output.directory + "/" + name, direction_table_csv(t));
  }


  template <int dim>
  void
  MixtureProblem<dim>::write_output(const unsigned int step)
  {
    if (!par.output.vtu || par.output.directory.empty())
      return;
    // Cell averages of the quadrature-point quantities: J, p, Cauchy stress, fluid flux, and
    // per solute its flux and d_zz.
    const unsigned int             n_sig = 6;
    const std::vector<std::string> sig_names =
      axisymmetric ?
        std::vector<std::string>{
          "sigma_rr", "sigma_zz", "sigma_tt", "sigma_rz", "sigma_zt", "sigma_rt"} :
        std::vector<std::string>{
          "sigma_xx", "sigma_yy", "sigma_zz", "sigma_xy", "sigma_yz", "sigma_xz"};
    const unsigned int sig_i[6] = {0, 1, 2, 0, 1, 0}, sig_j[6] = {0, 1, 2, 1, 2, 2};
    const unsigned int zz      = axisymmetric ? 1 : 2;
    const unsigned int n_cells = tria.n_active_cells();
    const unsigned int n_comp  = dim + 1 + n_solutes;
    // J, p, sigma (6), w (dim), per solute: j (dim), d_zz; then region.
    const unsigned int n_base = 2 + n_sig + dim;
    // With fibres: rho_f, rho_c, phi_s and the mass-weighted mean stretch of each family's
    // fibres relative to their natural state, before the region.
    const unsigned int                 n_fib0 = n_base + n_solutes * (dim + 1);
    const unsigned int                 n_fib  = fibres ? 5 : 0;
    std::vector<dealii::Vector<float>> cellv(n_fib0 + n_fib + 1, dealii::Vector<float>(n_cells));
    double                             vol = 0.;
    std::vector<double>                acc(cellv.size(), 0.);
    for_each_point(
      [](const auto &) { return true; },
      [&](const auto &,
          const auto            &fv,
          const unsigned int     q,
          const auto            &v,
          const PointEvaluation &e,
          const PointHistory    &h) {
        const double w = fv.JxW(q);
        vol += w;
        if (n_fib > 0 && h.fibres)
          {
            const auto                 &old  = h.fibres->old;
            const auto                 &rule = materials::microsphere_rule();
            const SymmetricTensor<2, 3> C    = symmetrize(transpose(e.F) * e.F);
            const double lp2  = par.thrombus.collagen.prestretch * par.thrombus.collagen.prestretch;
            double       m[2] = {0., 0.}, ml[2] = {0., 0.};
            for (unsigned int b = 0; b < rule.size(); ++b)
              {
                const double IV = C * rule.M[b];
                const double wb = rule.weights[b];
                for (const auto &g : old.fibrin.generations[b])
                  {
                    m[0] += wb * g.mass;
                    ml[0] += wb * g.mass * std::sqrt(IV / g.IV);
                  }
                for (const auto &g : old.collagen.generations[b])
                  {
                    m[1] += wb * g.mass;
                    ml[1] += wb * g.mass * std::sqrt(lp2 * IV / g.IV);
                  }
              }
            acc[n_fib0] += old.fibrin.total_density(rule) * w;
            acc[n_fib0 + 1] += old.collagen.total_density(rule) * w;
            acc[n_fib0 + 2] += old.phi_s * w;
            acc[n_fib0 + 3] += (m[0] > 0. ? ml[0] / m[0] : 1.) * w;
            acc[n_fib0 + 4] += (m[1] > 0. ? ml[1] / m[1] : lp2 > 0. ? std::sqrt(lp2) : 1.) * w;
          }
        Tensor<2, 3> P = e.F * Tensor<2, 3>(e.S);
        for (unsigned int a = 0; a < 3; ++a)
          for (unsigned int b = 0; b < 3; ++b)
            P[a][b] += e.out[3 * a + b];
        const Tensor<2, 3> sigma   = (1. / e.J) * (P * transpose(e.F));
        double             p_total = v[dim];
        for (unsigned int k = 0; k < n_solutes; ++k)
          p_total += transport.R_theta_Phi * v[dim + 1 + k];
        acc[0] += e.J * w;
        acc[1] += p_total * w;
        for (unsigned int k = 0; k < n_sig; ++k)
          acc[2 + k] += sigma[sig_i[k]][sig_j[k]] * w;
        // Spatial fluxes from the referential ones: w = J^-1 F W, j = J^-1 F J_i.
        Tensor<1, 3> W;
        for (unsigned int a = 0; a < 3; ++a)
          W[a] = e.out[10 + a];
        const Tensor<1, 3> wflux = (1. / e.J) * (e.F * W);
        for (unsigned int d = 0; d < dim; ++d)
          acc[2 + n_sig + d] += wflux[d] * w;
        const SymmetricTensor<2, 3> bb = symmetrize(e.F * transpose(e.F));
        for (unsigned int k = 0; k < n_solutes; ++k)
          {
            Tensor<1, 3> Jk;
            for (unsigned int a = 0; a < 3; ++a)
              Jk[a] = e.out[13 + n_solutes + 3 * k + a];
            const Tensor<1, 3> jk = (1. / e.J) * (e.F * Jk);
            for (unsigned int d = 0; d < dim; ++d)
              acc[n_base + k * (dim + 1) + d] += jk[d] * w;
            const auto &st = transport.solutes[k];
            acc[n_base + k * (dim + 1) + dim] +=
              (st.d0 + st.d1 * std::pow(e.J, st.m - 1.) * bb[zz][zz]) * w;
          }
      },
      [&](const auto &cell) {
        for (unsigned int k = 0; k + 1 < cellv.size(); ++k)
          cellv[k][cell->active_cell_index()] = acc[k] / vol;
        cellv.back()[cell->active_cell_index()] = cell->material_id();
        vol                                     = 0.;
        std::fill(acc.begin(), acc.end(), 0.);
      },
      0.,
      false);

    // Patches are built here, one per locally owned cell with the values at its vertices, and
    // written by DataOutBase: DataOut's own vector handling builds a partitioner collectively,
    // which deadlocked on two ranks in deal.II 9.4 (seen in write_output under mpirun -np 2).
    std::vector<std::string> names(dim, "u");
    names.push_back("p_tilde");
    for (const auto &sol : par.solutes.list)
      names.push_back(sol.name);
    const std::vector<std::string> axes =
      axisymmetric ? std::vector<std::string>{"r", "z"} : std::vector<std::string>{"x", "y", "z"};
    std::vector<std::string> cell_names = {"J", "p"};
    for (unsigned int k = 0; k < n_sig; ++k)
      cell_names.push_back(sig_names[k]);
    for (unsigned int d = 0; d < dim; ++d)
      cell_names.push_back("w_" + axes[d]);
    for (unsigned int k = 0; k < n_solutes; ++k)
      {
        for (unsigned int d = 0; d < dim; ++d)
          cell_names.push_back("j_" + par.solutes.list[k].name + "_" + axes[d]);
        cell_names.push_back("d_" + par.solutes.list[k].name + "_zz");
      }
    if (n_fib > 0)
      for (const char *c : {"rho_f", "rho_c", "phi_s", "fibrin_stretch", "collagen_stretch"})
        cell_names.push_back(c);
    cell_names.push_back("region");
    cell_names.push_back("rank");
    names.insert(names.end(), cell_names.begin(), cell_names.end());
    std::vector<std::tuple<unsigned int,
                           unsigned int,
                           std::string,
                           DataComponentInterpretation::DataComponentInterpretation>>
      vector_ranges = {{0, dim - 1, "u", DataComponentInterpretation::component_is_part_of_vector}};

    std::vector<DataOutBase::Patch<dim, dim>> patches;
    {
      const QTrapezoid<dim> vertices_quadrature; // lexicographic, as the patch's points
      hp::QCollection<dim>  vq;
      for (unsigned int i = 0; i < fe.size(); ++i)
        vq.push_back(vertices_quadrature);
      hp::FEValues<dim>                   hp_vertex_values(mapping, fe, vq, update_values);
      std::vector<dealii::Vector<double>> vv;
      unsigned int                        index = 0;
      for (const auto &cell : dof_handler.active_cell_iterators())
        if (cell->is_locally_owned())
          {
            hp_vertex_values.reinit(cell);
            const FEValues<dim> &fv = hp_vertex_values.get_present_fe_values();
            const unsigned int   nv = fv.n_quadrature_points;
            vv.assign(nv, dealii::Vector<double>(n_comp));
            fv.get_function_values(solution_ghosted, vv);
            DataOutBase::Patch<dim, dim> patch;
            // A default Patch has an invalid reference cell, for which write_vtu writes no
            // cell offsets and types at all: VTK's reader then loads nothing.
            patch.reference_cell = cell->reference_cell();
            for (const unsigned int v : cell->vertex_indices())
              patch.vertices[v] = cell->vertex(v);
            patch.n_subdivisions = 1;
            patch.patch_index    = index++;
            patch.data.reinit(names.size(), nv);
            for (unsigned int q = 0; q < nv; ++q)
              {
                for (unsigned int c = 0; c < n_comp; ++c)
                  patch.data(c, q) = vv[q][c];
                for (unsigned int k = 0; k + 1 < cellv.size(); ++k)
                  patch.data(n_comp + k, q) = cellv[k][cell->active_cell_index()];
                patch.data(n_comp + cellv.size() - 1, q) = cellv.back()[cell->active_cell_index()];
                patch.data(n_comp + cellv.size(), q)     = tria.locally_owned_subdomain();
              }
            patches.push_back(std::move(patch));
          }
    }
    DataOutBase::VtkFlags flags;
    flags.time = time;

    const unsigned int rank   = Utilities::MPI::this_mpi_process(mpi);
    const unsigned int nranks = Utilities::MPI::n_mpi_processes(mpi);
    const std::string  base   = "solution-" + Utilities::int_to_string(step, 5);
    {
      std::ostringstream s;
      DataOutBase::write_vtu(patches, names, vector_ranges, flags, s);
      write_atomically(par.output.directory + "/" + base + "." + Utilities::int_to_string(rank, 4) +
                         ".vtu",
                       s.str());
    }
    MPI_Barrier(mpi);
    if (rank == 0)
      {
        std::vector<std::string> pieces;
        for (unsigned int r = 0; r < nranks; ++r)
          pieces.push_back(base + "." + Utilities::int_to_string(r, 4) + ".vtu");
        std::ostringstream s;
        DataOutBase::write_pvtu_record(s, pieces, names, vector_ranges, flags);
        write_atomically(par.output.directory + "/" + base + ".pvtu", s.str());
        pvd_records.emplace_back(time, base + ".pvtu");
        std::ostringstream pvd;
        DataOutBase::write_pvd_record(pvd, pvd_records);
        write_atomically(par.output.directory + "/solution.pvd", pvd.str());
      }
  }

  template <int dim>
  RunSummary
  MixtureProblem<dim>::run()
  {
    Timer      timer;
    const bool root = Utilities::MPI::this_mpi_process(mpi) == 0;
    if (!par.output.directory.empty())
      {
        if (root)
          {
            make_directory(par.output.directory);
            write_atomically(par.output.directory + "/parameters.prm", prm_text);
            log.open(par.output.directory + "/log.txt");
          }
        MPI_Barrier(mpi);
      }
    log_line("thrombosim: " + std::string(axisymmetric ? "axisymmetric" : "3d") + ", " +
             std::to_string(summary.n_cells) + " cells, " + std::to_string(summary.n_dofs) +
             " dofs, volume " + fmt(summary.reference_volume) + " mm^3, " +
             std::to_string(Utilities::MPI::n_mpi_processes(mpi)) + " rank(s)");

    const TimeStepper::Settings ts = run_time_settings(par, curves);
    TimeStepper                 stepper(ts);

    time             = 0.;
    dt               = ts.initial_step;
    solution_ghosted = solution;
    record_probes_and_boundaries();
    write_output(0);

    unsigned int step = 0;
    const bool   tty  = root && !quiet && par.output.progress && isatty(STDOUT_FILENO);
    while (!stepper.finished())
      {
        dt                 = stepper.next_step();
        const double t_old = time;
        time               = t_old + dt;
        reaction_dt        = reaction_step(t_old, time);
        Vector        saved(solution);
        NewtonHistory hist;
        hist.time = time;
        if (log.is_open())
          log << "step " << step + 1 << ": t = " << time << " dt = " << dt << '\n';
        try
          {
            solution_ghosted = solution;
            compute_dirichlet_targets(time);
            const unsigned int its = newton(hist);
            stepper.accept(its);
            time = stepper.time();
            ++step;
            summary.newton_iterations += its;
            summary.newton.push_back(hist);
            record_probes_and_boundaries(); // before commit: reactions need the old state
            commit_history();
            if (step % par.output.vtu_every == 0 || stepper.at_must_point() || stepper.finished())
              write_output(step);
            const double       elapsed = timer.wall_time();
            const double       eta = elapsed / std::max(time, 1e-300) * (par.time.end_time - time);
            std::ostringstream s;
            s << "step " << std::setw(5) << step << "  t = " << fmt(time) << " s  dt = " << fmt(dt)
              << " s  Newton " << its << "  elapsed " << std::fixed << std::setprecision(1)
              << elapsed << " s  ETA " << eta << " s";
            if (tty)
              std::cout << '\r' << s.str() << "   " << std::flush;
            log_line(s.str());
            if (!history_report.empty() && log.is_open())
              log << "  " << history_report << '\n';
          }
        catch (const PhysicsError &e)
          {
            ++summary.failed_steps;
            solution         = saved;
            solution_ghosted = solution;
            time             = t_old;
            log_line("step failed at t = " + fmt(t_old + dt) + " (dt = " + fmt(dt) +
                     "): " + e.what() + "; cutting the step");
            if (!stepper.reject())
              throw PhysicsError("cannot continue at t = " + fmt(t_old) + ": " + e.what() +
                                 " even with the minimum step " + fmt(par.time.min_step) + " s");
          }
      }
    if (tty)
      std::cout << '\n';
    summary.steps        = step;
    summary.wall_seconds = timer.wall_time();
    log_line("done: " + std::to_string(step) + " steps, " +
             std::to_string(summary.newton_iterations) + " Newton iterations, " +
             std::to_string(summary.failed_steps) + " failed steps, " + fmt(summary.wall_seconds) +
             " s");
    return summary;
  }

  template <int dim>
  double
  MixtureProblem<dim>::jacobian_error(const unsigned int steps, const double perturbation)
  {
    // March a few steps so that the state is deformed and the history non-trivial.
    TimeStepper::Settings ts;
    ts.end_time     = par.time.end_time;
    ts.initial_step = ts.min_step = ts.max_step = par.time.initial_step;
    time                                        = 0.;
    dt                                          = par.time.initial_step;
    for (unsigned int s = 0; s < steps; ++s)
      {
        time += dt;
        reaction_dt      = reaction_step(time - dt, time);
        solution_ghosted = solution;
        compute_dirichlet_targets(time);
        NewtonHistory h;
        newton(h);
        commit_history();
      }
    // Perturb the state randomly (the Jacobian must be right away from equilibrium too).
    std::mt19937                           gen(42);
    std::uniform_real_distribution<double> dist(-1., 1.);
    for (const auto i : owned)
      solution[i] += perturbation * dist(gen) * std::max(1e-3, std::abs(solution[i]));
    solution.compress(VectorOperation::insert);
    solution_ghosted = solution;
    time += dt;
    reaction_dt = reaction_step(time - dt, time);

    constraints.clear();
    constraints.reinit(relevant);
    constraints.close();
    assemble(true, solution, rhs, true);
    const unsigned int n = dof_handler.n_dofs();
    AssertThrow(Utilities::MPI::n_mpi_processes(mpi) == 1,
                ExcMessage("the Jacobian check runs on one rank"));
    FullMatrix<double> K(n, n), KFD(n, n);
    for (unsigned int i = 0; i < n; ++i)
      for (auto it = jacobian.begin(i); it != jacobian.end(i); ++it)
        K(i, it->column()) = it->value();
    Vector rp(owned, mpi), rm(owned, mpi);
    for (unsigned int j = 0; j < n; ++j)
      {
        const double h = 1e-6 * std::max(1e-3, std::abs(solution[j]));
        Vector       s(solution);
        s[j] += h;
        s.compress(VectorOperation::insert);
        assemble(false, s, rp, false);
        s[j] -= 2 * h;
        s.compress(VectorOperation::insert);
        assemble(false, s, rm, false);
        // rhs = -R
        for (unsigned int i = 0; i < n; ++i)
          KFD(i, j) = -(rp[i] - rm[i]) / (2 * h);
      }
    // Per field-pair block, so that a small block (the dt-scaled flow terms) is held to the
    // same relative standard as the stiffness.
    std::vector<std::vector<double>> kmax(n_fields, std::vector<double>(n_fields, 0.)),
      err(n_fields, std::vector<double>(n_fields, 0.));
    for (unsigned int i = 0; i < n; ++i)
      for (unsigned int j = 0; j < n; ++j)
        {
          const unsigned int a = field_of_owned[i], b = field_of_owned[j];
          kmax[a][b] = std::max(kmax[a][b], std::abs(K(i, j)));
          err[a][b]  = std::max(err[a][b], std::abs(K(i, j) - KFD(i, j)));
        }
    double worst = 0.;
    for (unsigned int a = 0; a < n_fields; ++a)
      for (unsigned int b = 0; b < n_fields; ++b)
        if (kmax[a][b] > 0.)
          worst = std::max(worst, err[a][b] / kmax[a][b]);
    return worst;
  }

  // ---------------------------------------------------------------------------------------

  std::size_t
  Table::column(const std::string &name) const
  {
    const auto it = std::find(columns.begin(), columns.end(), name);
    if (it == columns.end())
      throw std::out_of_range("no column '" + name + "'");
    return it - columns.begin();
  }

  namespace
  {
    std::string
    used_parameters(ParameterHandler &prm)
    {
      std::ostringstream s;
      prm.print_parameters(s, ParameterHandler::ShortPRM);
      return s.str();
    }
  } // namespace

  RunSummary
  run(const RunOptions &options)
  {
    ParameterHandler prm;
    Parameters       par = read_parameters(prm, options.input, options.is_text, options.overrides);
    if (!options.output_directory.empty())
      par.output.directory = options.output_directory;
    const std::string text = used_parameters(prm);
    if (par.axisymmetric)
      {
        MixtureProblem<2> problem(par, options.quiet, text);
        problem.setup();
        if (options.check_only)
          return problem.setup_summary();
        return problem.run();
      }
    MixtureProblem<3> problem(par, options.quiet, text);
    problem.setup();
    if (options.check_only)
      return problem.setup_summary();
    return problem.run();
  }

  double
  jacobian_error(const RunOptions &options, const unsigned int steps, const double perturbation)
  {
    ParameterHandler prm;
    Parameters       par = read_parameters(prm, options.input, options.is_text, options.overrides);
    par.output.directory = "";
    if (par.axisymmetric)
      {
        MixtureProblem<2> problem(par, true, "");
        problem.setup();
        return problem.jacobian_error(steps, perturbation);
      }
    MixtureProblem<3> problem(par, true, "");
    problem.setup();
    return problem.jacobian_error(steps, perturbation);
  }

  std::string
  parameter_reference(const bool markdown)
  {
    std::ostringstream s;
    std::string        section = "\n";
    for (const ParameterDescription &d : parameter_descriptions())
      {
        if (d.section != section)
          {
            section = d.section;
            if (markdown)
              s << "\n## " << section << "\n\n| Parameter | Default | Allowed | Meaning [unit] |\n"
                << "|---|---|---|---|\n";
            else
              s << "\nsubsection " << section << "\n";
          }
        if (markdown)
          s << "| " << d.name << " | `" << d.default_value << "` | " << d.allowed << " | " << d.help
            << " |\n";
        else
          s << "  " << d.name << " = " << d.default_value << "\n      allowed: " << d.allowed
            << "\n      " << d.help << "\n";
      }
    return s.str();
  }
} // namespace thrombosim
