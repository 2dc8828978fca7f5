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
#include <deal.II/distributed/tria.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/dofs/dof_renumbering.h>
#include <deal.II/dofs/dof_tools.h>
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
#include <deal.II/numerics/data_out.h>
#include <deal.II/numerics/vector_tools.h>

#include <thrombosim/base/exceptions.h>
#include <thrombosim/base/load_curve.h>
#include <thrombosim/base/text.h>
#include <thrombosim/base/time_stepper.h>
#include <thrombosim/io/output_files.h>
#include <thrombosim/io/parameters.h>
#include <thrombosim/materials/neo_hookean.h>
#include <thrombosim/materials/permeability.h>
#include <thrombosim/thrombosim.h>

#include <algorithm>
#include <cmath>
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
    constexpr unsigned int n_fields              = 2; // u, p-tilde (solutes: next issue)
    const char *const      field_names[n_fields] = {"u", "p"};

    /** Quadrature-point history: the converged state of the last step. */
    struct PointHistory
    {
      double J_n     = 1.;
      double phi_s_n = 0.;
      double phi_s   = 0.;
    };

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

    /** Everything the weak form needs at one quadrature point. */
    struct PointState
    {
      Tensor<2, 3>          F, F_inv, F_inv_T;
      SymmetricTensor<2, 3> C_inv;
      double                J = 1.;
      double                p = 0.;
      Tensor<1, 3>          grad_p;
      SymmetricTensor<2, 3> S;
      SymmetricTensor<4, 3> CC;
      Tensor<2, 3>          P;
      SymmetricTensor<2, 3> K;
      Tensor<1, 3>          K_grad_p, C_inv_grad_p;
    };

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

    AffineConstraints<double>                 constraints; // current Newton constraints
    std::map<types::global_dof_index, double> dirichlet_targets;

    TrilinosWrappers::SparseMatrix jacobian;
    Vector                         solution, solution_ghosted, rhs, newton_update;

    CellDataStorage<typename Triangulation<dim>::cell_iterator, PointHistory> history;

    double                                      time = 0., dt = 1.;
    std::array<double, n_fields>                solution_scale{}; // largest field norms of the run
    std::ofstream                               log;
    RunSummary                                  summary;
    std::vector<std::pair<double, std::string>> pvd_records;

    void
    make_mesh();
    void
    check_boundary_ids() const;
    void
    setup_history();
    void
    compute_dirichlet_targets(const double t);
    void
    make_constraints(const bool homogeneous);
    PointState
    point_state(const Tensor<2, dim> &grad_u,
                const Tensor<1, dim> &u,
                const double          p,
                const Tensor<1, dim> &grad_p,
                const double          R,
                const double          phi_s) const;
    void
    assemble(const bool    with_matrix,
             const Vector &state,
             Vector       &residual,
             const bool    apply_constraints);
    void
    field_norms(const Vector &v, std::array<double, n_fields> &norms) const;
    void
    solve_linear();
    unsigned int
    newton(NewtonHistory &hist);
    void
    commit_history();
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
  {
    curves.parse(par.load_curves);
    for (const auto *list :
         {&par.bc.displacement, &par.bc.pressure, &par.bc.fluid_pressure, &par.bc.fluid_flux})
      for (const BoundaryEntry &e : *list)
        if (!curves.has(e.curve))
          throw InputError("Boundary conditions: boundary " + std::to_string(e.boundary_id) +
                           " uses load curve '" + e.curve +
                           "', which 'Load curves/Curves' does not define");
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

    fe.push_back(FESystem<dim>(FE_Q<dim>(par.fe.degree_u), dim, FE_Q<dim>(par.fe.degree_p), 1));
    quadrature.push_back(QGauss<dim>(par.fe.degree_u + 1));
    face_quadrature.push_back(QGauss<dim - 1>(par.fe.degree_u + 1));
    mapping.push_back(MappingQ<dim>(1));

    dof_handler.distribute_dofs(fe);
    // Field-wise numbering: u first, then p-tilde, so that fields are contiguous blocks.
    std::vector<unsigned int> block(dim + 1, 0);
    block[dim] = 1;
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
                  cell->get_fe().system_to_component_index(i).first < dim ? 0 : 1;
          }
    }

    solution.reinit(owned, mpi);
    solution_ghosted.reinit(owned, relevant, mpi);
    rhs.reinit(owned, mpi);
    newton_update.reinit(owned, mpi);

    // The sparsity pattern must hold every Dirichlet coupling that any constraint set makes.
    compute_dirichlet_targets(0.);
    make_constraints(false);
    DynamicSparsityPattern dsp(relevant);
    DoFTools::make_sparsity_pattern(dof_handler, dsp, constraints, true);
    SparsityTools::distribute_sparsity_pattern(dsp, owned, mpi, relevant);
    jacobian.reinit(owned, owned, dsp, mpi);

    setup_history();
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
          for (auto &h : history.get_data(cell))
            {
              h->J_n     = 1.;
              h->phi_s   = par.material.phi_s0;
              h->phi_s_n = par.material.phi_s0;
            }
        }
  }

  template <int dim>
  void
  MixtureProblem<dim>::compute_dirichlet_targets(const double t)
  {
    dirichlet_targets.clear();
    const FEValuesExtractors::Scalar pressure(dim);
    auto                             component_of = [&](const std::string &c) -> unsigned int {
      if (axisymmetric)
        return c == "r" ? 0 : 1;
      return c == "x" ? 0 : (c == "y" ? 1 : 2);
    };
    for (const BoundaryEntry &e : par.bc.displacement)
      {
        ComponentMask mask(dim + 1, false);
        mask.set(component_of(e.component), true);
        const double v = e.value * curves.get(e.curve).value(t);
        VectorTools::interpolate_boundary_values(mapping,
                                                 dof_handler,
                                                 e.boundary_id,
                                                 Functions::ConstantFunction<dim>(v, dim + 1),
                                                 dirichlet_targets,
                                                 mask);
      }
    for (const BoundaryEntry &e : par.bc.fluid_pressure)
      {
        const double v = e.value * curves.get(e.curve).value(t);
        VectorTools::interpolate_boundary_values(mapping,
                                                 dof_handler,
                                                 e.boundary_id,
                                                 Functions::ConstantFunction<dim>(v, dim + 1),
                                                 dirichlet_targets,
                                                 fe.component_mask(pressure));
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
  PointState
  MixtureProblem<dim>::point_state(const Tensor<2, dim> &grad_u,
                                   const Tensor<1, dim> &u,
                                   const double          p,
                                   const Tensor<1, dim> &grad_p,
                                   const double          R,
                                   const double          phi_s) const
  {
    PointState s;
    s.F = unit_symmetric_tensor<3>() + embed_gradient<dim>(grad_u, u, R, axisymmetric);
    s.J = determinant(s.F);
    if (!(s.J > phi_s) || !std::isfinite(s.J))
      throw PhysicsError("inadmissible state: J = " + fmt(s.J) + " <= phi_r^s = " + fmt(phi_s) +
                         " (pores closed or element inverted)");
    s.F_inv                       = invert(s.F);
    s.F_inv_T                     = transpose(s.F_inv);
    const SymmetricTensor<2, 3> C = symmetrize(transpose(s.F) * s.F);
    s.C_inv                       = invert(C);
    s.p                           = p;
    s.grad_p                      = embed_vector<dim>(grad_p);

    materials::StressResponse<double> r;
    ground.add(C, r);
    s.S  = r.S;
    s.CC = r.CC;
    s.P  = s.F * Tensor<2, 3>(s.S) - (p * s.J) * s.F_inv_T;

    s.K            = permeability.referential(s.J, s.C_inv);
    s.K_grad_p     = s.K * s.grad_p;
    s.C_inv_grad_p = s.C_inv * s.grad_p;
    return s;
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

    const FEValuesExtractors::Vector disp(0);
    const FEValuesExtractors::Scalar pres(dim);
    hp::FEValues<dim>                hp_fe_values(mapping,
                                   fe,
                                   quadrature,
                                   update_values | update_gradients | update_quadrature_points |
                                     update_JxW_values);
    hp::FEFaceValues<dim>            hp_face_values(mapping,
                                         fe,
                                         face_quadrature,
                                         update_values | update_gradients |
                                           update_quadrature_points | update_normal_vectors |
                                           update_JxW_values);

    std::map<types::boundary_id, double> pressure_at, flux_at;
    for (const BoundaryEntry &e : par.bc.pressure)
      pressure_at[e.boundary_id] += e.value * curves.get(e.curve).value(time);
    for (const BoundaryEntry &e : par.bc.fluid_flux)
      flux_at[e.boundary_id] += e.value * curves.get(e.curve).value(time);

    FullMatrix<double>                   cell_matrix;
    dealii::Vector<double>               cell_rhs;
    std::vector<types::global_dof_index> dofs;
    std::vector<Tensor<2, dim>>          grad_u;
    std::vector<Tensor<1, dim>>          u_val, grad_p;
    std::vector<double>                  p_val;
    // Per-dof shape data at one quadrature point.
    std::vector<Tensor<2, 3>>          G, L, GS, LT;
    std::vector<Tensor<1, 3>>          dKg, KgN;
    std::vector<SymmetricTensor<2, 3>> dE, CC_dE;
    std::vector<double>                trL, N;
    std::vector<Tensor<1, 3>>          gradN;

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
        grad_u.resize(nq);
        u_val.resize(nq);
        grad_p.resize(nq);
        p_val.resize(nq);
        fv[disp].get_function_gradients(state_ghosted, grad_u);
        fv[disp].get_function_values(state_ghosted, u_val);
        fv[pres].get_function_values(state_ghosted, p_val);
        fv[pres].get_function_gradients(state_ghosted, grad_p);
        G.resize(n);
        L.resize(n);
        GS.resize(n);
        LT.resize(n);
        dKg.resize(n);
        KgN.resize(n);
        dE.resize(n);
        CC_dE.resize(n);
        trL.resize(n);
        N.resize(n);
        gradN.resize(n);

        const auto hist = history.get_data(cell);
        try
          {
            for (unsigned int q = 0; q < nq; ++q)
              {
                const Point<dim> &x     = fv.quadrature_point(q);
                const double      R     = x[0];
                const double      w     = fv.JxW(q) * weight(x);
                const double      phi_s = hist[q]->phi_s;
                const PointState  s =
                  point_state(grad_u[q], u_val[q], p_val[q], grad_p[q], R, phi_s);
                const double       fluid_change = (s.J - phi_s) - (hist[q]->J_n - hist[q]->phi_s_n);
                const Tensor<2, 3> FT           = transpose(s.F);

                for (unsigned int i = 0; i < n; ++i)
                  {
                    const unsigned int c = cfe.system_to_component_index(i).first;
                    if (c < dim)
                      {
                        G[i]                    = 0;
                        const Tensor<1, dim> gN = fv.shape_grad(i, q);
                        for (unsigned int b = 0; b < dim; ++b)
                          G[i][c][b] = gN[b];
                        if (axisymmetric && c == 0)
                          G[i][2][2] = fv.shape_value(i, q) / R;
                        L[i]   = G[i] * s.F_inv;
                        trL[i] = trace(L[i]);
                        dE[i]  = symmetrize(FT * G[i]);
                        cell_rhs(i) -= scalar_product(s.P, G[i]) * w;
                      }
                    else
                      {
                        N[i]     = fv.shape_value(i, q);
                        gradN[i] = embed_vector<dim>(fv.shape_grad(i, q));
                        cell_rhs(i) -= (N[i] * fluid_change + dt * (gradN[i] * s.K_grad_p)) * w;
                      }
                  }
                if (!with_matrix)
                  continue;
                // Everything that depends on j alone, so that the (i, j) loop is a few dot
                // products.
                const Tensor<2, 3> S_full(s.S);
                for (unsigned int j = 0; j < n; ++j)
                  if (cfe.system_to_component_index(j).first < dim)
                    {
                      CC_dE[j] = s.CC * dE[j];
                      GS[j]    = G[j] * S_full;
                      LT[j]    = transpose(L[j]);
                      dKg[j]   = permeability.derivative_times(
                        s.J, s.C_inv, trL[j], 2. * dE[j], s.grad_p, s.C_inv_grad_p);
                    }
                  else
                    KgN[j] = s.K * gradN[j];
                const double pJ = s.p * s.J;
                for (unsigned int i = 0; i < n; ++i)
                  {
                    const bool i_u = cfe.system_to_component_index(i).first < dim;
                    for (unsigned int j = 0; j < n; ++j)
                      {
                        const bool j_u = cfe.system_to_component_index(j).first < dim;
                        double     k;
                        if (i_u && j_u)
                          k = scalar_product(G[i], GS[j]) + dE[i] * CC_dE[j] -
                              pJ * (trL[i] * trL[j] - scalar_product(L[i], LT[j]));
                        else if (i_u)
                          k = -N[j] * s.J * trL[i];
                        else if (j_u)
                          k = N[i] * s.J * trL[j] + dt * (gradN[i] * dKg[j]);
                        else
                          k = dt * (gradN[i] * KgN[j]);
                        cell_matrix(i, j) += k * w;
                      }
                  }
              }

            // Boundary terms: follower pressure and prescribed fluid flux.
            for (const auto f : cell->face_indices())
              {
                if (!cell->face(f)->at_boundary())
                  continue;
                const types::boundary_id bid = cell->face(f)->boundary_id();
                const auto               pit = pressure_at.find(bid);
                const auto               fit = flux_at.find(bid);
                if (pit == pressure_at.end() && fit == flux_at.end())
                  continue;
                hp_face_values.reinit(cell, f);
                const FEFaceValues<dim>    &ff = hp_face_values.get_present_fe_values();
                const unsigned int          nf = ff.n_quadrature_points;
                std::vector<Tensor<2, dim>> gu(nf);
                std::vector<Tensor<1, dim>> uv(nf);
                ff[disp].get_function_gradients(state_ghosted, gu);
                ff[disp].get_function_values(state_ghosted, uv);
                for (unsigned int q = 0; q < nf; ++q)
                  {
                    const Point<dim> &x = ff.quadrature_point(q);
                    const double      w = ff.JxW(q) * weight(x);
                    if (fit != flux_at.end())
                      for (unsigned int i = 0; i < n; ++i)
                        if (cfe.system_to_component_index(i).first == dim)
                          cell_rhs(i) -= dt * ff.shape_value(i, q) * fit->second * w;
                    if (pit == pressure_at.end())
                      continue;
                    const double       pn = pit->second;
                    const Tensor<2, 3> F  = unit_symmetric_tensor<3>() +
                                           embed_gradient<dim>(gu[q], uv[q], x[0], axisymmetric);
                    const double       J      = determinant(F);
                    const Tensor<2, 3> F_inv  = invert(F);
                    const Tensor<1, 3> N0     = embed_vector<dim>(ff.normal_vector(q));
                    const Tensor<1, 3> FinvTN = transpose(F_inv) * N0;
                    const Tensor<1, 3> t      = (pn * J) * FinvTN; // = -traction * da/dA
                    for (unsigned int i = 0; i < n; ++i)
                      {
                        const unsigned int c = cfe.system_to_component_index(i).first;
                        if (c >= dim)
                          continue;
                        cell_rhs(i) -= ff.shape_value(i, q) * t[c] * w;
                      }
                    if (!with_matrix)
                      continue;
                    for (unsigned int j = 0; j < n; ++j)
                      {
                        const unsigned int cj = cfe.system_to_component_index(j).first;
                        if (cj >= dim)
                          continue;
                        Tensor<2, 3>         Gj;
                        const Tensor<1, dim> gN = ff.shape_grad(j, q);
                        for (unsigned int b = 0; b < dim; ++b)
                          Gj[cj][b] = gN[b];
                        if (axisymmetric && cj == 0)
                          Gj[2][2] = ff.shape_value(j, q) / x[0];
                        const Tensor<2, 3> Lj = Gj * F_inv;
                        const Tensor<1, 3> dt_vec =
                          (pn * J) * (trace(Lj) * FinvTN - transpose(Lj) * FinvTN);
                        for (unsigned int i = 0; i < n; ++i)
                          {
                            const unsigned int c = cfe.system_to_component_index(i).first;
                            if (c < dim)
                              cell_matrix(i, j) += ff.shape_value(i, q) * dt_vec[c] * w;
                          }
                      }
                  }
              }
          }
        catch (const PhysicsError &e)
          {
            failed  = true;
            failure = e.what();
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
    if (Utilities::MPI::max(failed ? 1 : 0, mpi) > 0)
      {
        if (with_matrix)
          jacobian.compress(VectorOperation::add);
        residual.compress(VectorOperation::add);
        throw PhysicsError(failed ? failure : std::string("inadmissible state on another rank"));
      }
    if (with_matrix)
      jacobian.compress(VectorOperation::add);
    residual.compress(VectorOperation::add);
  }

  template <int dim>
  void
  MixtureProblem<dim>::field_norms(const Vector &v, std::array<double, n_fields> &norms) const
  {
    std::array<double, n_fields> local{};
    unsigned int                 k = 0;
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
        SolverControl                                  control(1, 0);
        TrilinosWrappers::SolverDirect::AdditionalData data(false, "Amesos_Klu");
        TrilinosWrappers::SolverDirect                 direct(control, data);
        direct.solve(jacobian, newton_update, rhs);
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
    const auto                   &np = par.newton;
    std::array<double, n_fields>  ref{}, res{}, sol{};
    std::array<double, n_fields>  last_upd{};
    std::array<double, n_fields> &scale = solution_scale;
    last_upd.fill(std::numeric_limits<double>::infinity());
    hist.residual.clear();
    hist.update.clear();
    auto merit = [&](const std::array<double, n_fields> &r) {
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
            ref[f] = std::max(ref[f], res[f]);
        field_norms(solution, sol);

        bool converged = it > 0;
        for (unsigned int f = 0; f < n_fields; ++f)
          {
            const bool r_ok =
              res[f] <= np.residual_tolerance * ref[f] || res[f] <= np.absolute_residual;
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
          std::array<double, n_fields> local{};
          unsigned int                 k = 0;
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
                bool                         ok = true;
                std::array<double, n_fields> r_trial{};
                try
                  {
                    assemble(false, trial, rhs, true);
                    field_norms(rhs, r_trial);
                    bool small = true; // at the round-off floor there is nothing to decrease
                    for (unsigned int f = 0; f < n_fields; ++f)
                      small = small && (r_trial[f] <= np.residual_tolerance * ref[f] ||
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
  void
  MixtureProblem<dim>::commit_history()
  {
    const FEValuesExtractors::Vector disp(0);
    hp::FEValues<dim>                hp_fe_values(mapping,
                                   fe,
                                   quadrature,
                                   update_values | update_gradients | update_quadrature_points);
    std::vector<Tensor<2, dim>>      grad_u;
    std::vector<Tensor<1, dim>>      u_val;
    for (const auto &cell : dof_handler.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          hp_fe_values.reinit(cell);
          const FEValues<dim> &fv = hp_fe_values.get_present_fe_values();
          grad_u.resize(fv.n_quadrature_points);
          u_val.resize(fv.n_quadrature_points);
          fv[disp].get_function_gradients(solution_ghosted, grad_u);
          fv[disp].get_function_values(solution_ghosted, u_val);
          const auto hist = history.get_data(cell);
          for (unsigned int q = 0; q < fv.n_quadrature_points; ++q)
            {
              const Tensor<2, 3> F =
                unit_symmetric_tensor<3>() +
                embed_gradient<dim>(grad_u[q], u_val[q], fv.quadrature_point(q)[0], axisymmetric);
              hist[q]->J_n     = determinant(F);
              hist[q]->phi_s_n = hist[q]->phi_s;
            }
        }
  }

  template <int dim>
  void
  MixtureProblem<dim>::record_probes_and_boundaries()
  {
    // Probes: the rank owning the cell around the point evaluates; a sum gathers the values.
    const unsigned int  n_per_probe = dim + 2;
    std::vector<double> local(par.output.probes.size() * n_per_probe, 0.);
    std::vector<double> found(par.output.probes.size(), 0.);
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
            std::vector<dealii::Vector<double>>      v(1, dealii::Vector<double>(dim + 1));
            std::vector<std::vector<Tensor<1, dim>>> g(1, std::vector<Tensor<1, dim>>(dim + 1));
            fv.get_function_values(solution_ghosted, v);
            fv.get_function_gradients(solution_ghosted, g);
            Tensor<2, dim> gu;
            Tensor<1, dim> uv;
            for (unsigned int a = 0; a < dim; ++a)
              {
                uv[a] = v[0][a];
                for (unsigned int b = 0; b < dim; ++b)
                  gu[a][b] = g[0][a][b];
              }
            const Tensor<2, 3> F = unit_symmetric_tensor<3>() +
                                   embed_gradient<dim>(gu, uv, std::max(x[0], 1e-12), axisymmetric);
            for (unsigned int a = 0; a < dim; ++a)
              local[k * n_per_probe + a] = v[0][a];
            local[k * n_per_probe + dim]     = v[0][dim];
            local[k * n_per_probe + dim + 1] = determinant(F);
            found[k]                         = 1.;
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
    // of the converged state is the reaction; for p-tilde it is dt times the outflow.
    std::vector<double> bvals;
    if (!par.output.boundary_reports.empty())
      {
        Vector full(owned, mpi);
        assemble(false, solution, full, false);
        Vector full_ghosted(owned, relevant, mpi);
        full_ghosted = full;
        std::vector<double> sums(par.output.boundary_reports.size() * (dim + 1), 0.);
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
                          sums[k * (dim + 1) + cfe.face_system_to_component_index(i).first] -=
                            full[fdofs[i]];
                    }
          }
        Utilities::MPI::sum(sums, mpi, sums);
        for (unsigned int k = 0; k < par.output.boundary_reports.size(); ++k)
          {
            // Sum of R_u at the boundary's dofs: the force the supports apply, int P N dA.
            for (unsigned int c = 0; c < dim; ++c)
              bvals.push_back(sums[k * (dim + 1) + c]);
            // Sum of R_p there is the volume change of the step, -dt times the outflow.
            bvals.push_back(-sums[k * (dim + 1) + dim] / dt);
          }
      }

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
          }
      }
    std::vector<double> row{time};
    row.insert(row.end(), local.begin(), local.end());
    summary.probes.rows.push_back(row);
    std::vector<double> brow{time};
    brow.insert(brow.end(), bvals.begin(), bvals.end());
    summary.boundaries.rows.push_back(brow);

    if (Utilities::MPI::this_mpi_process(mpi) == 0 && !par.output.directory.empty())
      for (const auto *t : {&summary.probes, &summary.boundaries})
        {
          std::ostringstream s;
          s << std::setprecision(12);
          for (std::size_t c = 0; c < t->columns.size(); ++c)
            s << (c ? "," : "") << t->columns[c];
          s << '\n';
          for (const auto &r : t->rows)
            {
              for (std::size_t c = 0; c < r.size(); ++c)
                s << (c ? "," : "") << r[c];
              s << '\n';
            }
          write_atomically(par.output.directory +
                             (t == &summary.probes ? "/probes.csv" : "/boundaries.csv"),
                           s.str());
        }
  }

  template <int dim>
  void
  MixtureProblem<dim>::write_output(const unsigned int step)
  {
    if (!par.output.vtu || par.output.directory.empty())
      return;
    // Cell averages of the quadrature-point quantities: J, p, Cauchy stress, fluid flux.
    const unsigned int             n_sig = 6;
    const std::vector<std::string> sig_names =
      axisymmetric ?
        std::vector<std::string>{
          "sigma_rr", "sigma_zz", "sigma_tt", "sigma_rz", "sigma_zt", "sigma_rt"} :
        std::vector<std::string>{
          "sigma_xx", "sigma_yy", "sigma_zz", "sigma_xy", "sigma_yz", "sigma_xz"};
    const unsigned int                 sig_i[6] = {0, 1, 2, 0, 1, 0}, sig_j[6] = {0, 1, 2, 1, 2, 2};
    const unsigned int                 n_cells = tria.n_active_cells();
    std::vector<dealii::Vector<float>> cellv(2 + n_sig + dim + 1, dealii::Vector<float>(n_cells));
    const FEValuesExtractors::Vector   disp(0);
    const FEValuesExtractors::Scalar   pres(dim);
    hp::FEValues<dim>                  hp_fe_values(mapping,
                                   fe,
                                   quadrature,
                                   update_values | update_gradients | update_quadrature_points |
                                     update_JxW_values);
    std::vector<Tensor<2, dim>>        grad_u;
    std::vector<Tensor<1, dim>>        u_val, grad_p;
    std::vector<double>                p_val;
    for (const auto &cell : dof_handler.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          hp_fe_values.reinit(cell);
          const FEValues<dim> &fv = hp_fe_values.get_present_fe_values();
          const unsigned int   nq = fv.n_quadrature_points;
          grad_u.resize(nq);
          u_val.resize(nq);
          grad_p.resize(nq);
          p_val.resize(nq);
          fv[disp].get_function_gradients(solution_ghosted, grad_u);
          fv[disp].get_function_values(solution_ghosted, u_val);
          fv[pres].get_function_values(solution_ghosted, p_val);
          fv[pres].get_function_gradients(solution_ghosted, grad_p);
          const auto          hist = history.get_data(cell);
          double              vol  = 0.;
          std::vector<double> acc(cellv.size(), 0.);
          for (unsigned int q = 0; q < nq; ++q)
            {
              const PointState s = point_state(grad_u[q],
                                               u_val[q],
                                               p_val[q],
                                               grad_p[q],
                                               fv.quadrature_point(q)[0],
                                               hist[q]->phi_s);
              const double     w = fv.JxW(q);
              vol += w;
              const Tensor<2, 3> sigma = (1. / s.J) * (s.P * transpose(s.F));
              const Tensor<1, 3> wflux = -(1. / s.J) * (s.F * (s.K * s.grad_p));
              acc[0] += s.J * w;
              acc[1] += s.p * w;
              for (unsigned int k = 0; k < n_sig; ++k)
                acc[2 + k] += sigma[sig_i[k]][sig_j[k]] * w;
              for (unsigned int d = 0; d < dim; ++d)
                acc[2 + n_sig + d] += wflux[d] * w;
            }
          for (unsigned int k = 0; k + 1 < cellv.size(); ++k)
            cellv[k][cell->active_cell_index()] = acc[k] / vol;
          cellv.back()[cell->active_cell_index()] = cell->material_id();
        }

    DataOut<dim> data_out;
    data_out.attach_dof_handler(dof_handler);
    std::vector<std::string> names(dim, "u");
    names.push_back("p_tilde");
    std::vector<DataComponentInterpretation::DataComponentInterpretation> interp(
      dim, DataComponentInterpretation::component_is_part_of_vector);
    interp.push_back(DataComponentInterpretation::component_is_scalar);
    data_out.add_data_vector(solution_ghosted, names, DataOut<dim>::type_dof_data, interp);
    data_out.add_data_vector(cellv[0], "J", DataOut<dim>::type_cell_data);
    data_out.add_data_vector(cellv[1], "p", DataOut<dim>::type_cell_data);
    for (unsigned int k = 0; k < n_sig; ++k)
      data_out.add_data_vector(cellv[2 + k], sig_names[k], DataOut<dim>::type_cell_data);
    const char *wn3[3] = {"w_x", "w_y", "w_z"};
    const char *wn2[2] = {"w_r", "w_z"};
    for (unsigned int d = 0; d < dim; ++d)
      data_out.add_data_vector(cellv[2 + n_sig + d],
                               axisymmetric ? wn2[d] : wn3[d],
                               DataOut<dim>::type_cell_data);
    data_out.add_data_vector(cellv.back(), "region", DataOut<dim>::type_cell_data);
    dealii::Vector<float> subdomain(n_cells);
    for (auto &s : subdomain)
      s = tria.locally_owned_subdomain();
    data_out.add_data_vector(subdomain, "rank", DataOut<dim>::type_cell_data);
    data_out.build_patches(mapping[0], std::max(1u, par.fe.degree_u));

    const unsigned int rank   = Utilities::MPI::this_mpi_process(mpi);
    const unsigned int nranks = Utilities::MPI::n_mpi_processes(mpi);
    const std::string  base   = "solution-" + Utilities::int_to_string(step, 5);
    {
      std::ostringstream s;
      data_out.write_vtu(s);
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
        data_out.write_pvtu_record(s, pieces);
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

    TimeStepper::Settings ts;
    ts.start_time           = 0.;
    ts.end_time             = par.time.end_time;
    ts.initial_step         = par.time.initial_step;
    ts.min_step             = par.time.min_step;
    ts.max_step             = par.time.max_step;
    ts.growth               = par.time.growth;
    ts.cutback              = par.time.cutback;
    ts.easy_iterations      = par.time.easy_iterations;
    ts.must_points          = par.time.must_points;
    ts.reset_at_must_points = par.time.reset_at_must_points;
    for (const double b : curves.all_breakpoints())
      ts.must_points.push_back(b);
    TimeStepper stepper(ts);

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
    double kmax[n_fields][n_fields] = {}, err[n_fields][n_fields] = {};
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
