// Requirement (issue 26): the discretisation's queries and the state operations MixtureProblem
// wires (assembly/discretisation.h, assembly/discretisation_tools.h, assembly/initial_state.h,
// solvers/field_layout.h, solvers/jacobian_check.h, io/material_parameters.h's spaces) compute
// what their closed forms say: the spaces of the parameters, the matrix pattern of one cell,
// the reference volume of a box and of an axisymmetric hollow cylinder, the mixture's material
// ids, the per-field norms, the initial p-tilde = -R theta Phi c (per region too), a stage's
// solute at constant fluid pressure, the displacement nodes and their Q1 weights, and the
// block-wise Jacobian error.

#include <deal.II/distributed/tria.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/grid/grid_generator.h>
#include <deal.II/lac/trilinos_vector.h>

#include <thrombosim/assembly/discretisation.h>
#include <thrombosim/assembly/discretisation_tools.h>
#include <thrombosim/assembly/initial_state.h>
#include <thrombosim/base/text.h>
#include <thrombosim/io/material_parameters.h>
#include <thrombosim/io/parameters.h>
#include <thrombosim/solvers/field_layout.h>
#include <thrombosim/solvers/jacobian_check.h>

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <string>
#include <utility>
#include <vector>

using namespace thrombosim;
using namespace dealii;

namespace
{
  template <int dim>
  typename Discretisation<dim>::Spaces
  spaces(const unsigned int degree_u, const std::vector<unsigned int> &solid = {})
  {
    typename Discretisation<dim>::Spaces s;
    s.degree_u      = degree_u;
    s.degree_p      = 1;
    s.degree_c      = 1;
    s.solid_regions = solid;
    return s;
  }

  /**
   * @p f(component, the dof's node (a Q1 element's shape is its vertex), the dof) for every
   * owned dof of @p disc (degree 1 everywhere).
   */
  template <int dim, typename F>
  void
  for_each_dof(const Discretisation<dim> &disc, F f)
  {
    std::vector<types::global_dof_index> dofs;
    for (const auto &cell : disc.dof_handler.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          dofs.resize(cell->get_fe().n_dofs_per_cell());
          cell->get_dof_indices(dofs);
          for (unsigned int i = 0; i < dofs.size(); ++i)
            if (disc.owned.is_element(dofs[i]))
              {
                const auto [c, shape] = cell->get_fe().system_to_component_index(i);
                f(c, cell->vertex(shape), dofs[i]);
              }
        }
  }

  /** A node as a key. */
  std::pair<double, double>
  key(const Point<2> &x)
  {
    return {x[0], x[1]};
  }
} // namespace

TEST(Discretisation, ReferenceVolumeOfABox)
{
  // A 1 x 2 x 3 box: 6 mm^3; the quadrature of a constant on affine cells is exact (round-off).
  parallel::distributed::Triangulation<3> tria(MPI_COMM_WORLD);
  GridGenerator::subdivided_hyper_rectangle(tria, {2, 3, 2}, Point<3>(), Point<3>(1., 2., 3.));
  Discretisation<3> disc(MPI_COMM_WORLD, false, 0, tria);
  disc.distribute(spaces<3>(1));
  EXPECT_NEAR(reference_volume(disc), 6., 1e-12);
}

TEST(Discretisation, ReferenceVolumeOfAnAxisymmetricHollowCylinder)
{
  // r in [0.5, 2], z in [0, 3]: pi (2^2 - 0.5^2) 3; 2 pi r is linear, so Gauss is exact.
  parallel::distributed::Triangulation<2> tria(MPI_COMM_WORLD);
  GridGenerator::subdivided_hyper_rectangle(tria, {3, 4}, Point<2>(0.5, 0.), Point<2>(2., 3.));
  Discretisation<2> disc(MPI_COMM_WORLD, true, 1, tria);
  disc.distribute(spaces<2>(2));
  EXPECT_NEAR(reference_volume(disc), numbers::PI * (4. - 0.25) * 3., 1e-12);
}

TEST(Discretisation, MixtureMaterialIdsLeaveTheSolidOnesOut)
{
  parallel::distributed::Triangulation<2> tria(MPI_COMM_WORLD);
  GridGenerator::subdivided_hyper_cube(tria, 3);
  const std::vector<types::material_id> ids = {4, 1, 2};
  unsigned int                          n   = 0;
  for (const auto &cell : tria.active_cell_iterators())
    cell->set_material_id(ids[n++ % 3]);
  Discretisation<2> disc(MPI_COMM_WORLD, false, 1, tria);
  disc.distribute(spaces<2>(1, {4}));
  EXPECT_EQ(mixture_material_ids(disc), (std::vector<types::material_id>{1, 2}));
}

TEST(Discretisation, FieldNormsCountTheFieldsUnknowns)
{
  // v = 1 everywhere: each field's norm is the square root of its number of unknowns; without
  // the constrained ones, of that number less the constrained.
  parallel::distributed::Triangulation<2> tria(MPI_COMM_WORLD);
  GridGenerator::subdivided_hyper_cube(tria, 2);
  Discretisation<2> disc(MPI_COMM_WORLD, false, 1, tria);
  disc.distribute(spaces<2>(2));
  TrilinosWrappers::MPI::Vector v(disc.owned, MPI_COMM_WORLD);
  v = 1.;
  std::vector<double> norms;
  field_norms(disc, v, nullptr, norms);
  // Q2^2 on 2 x 2 cells: 25 nodes, 50 u unknowns; Q1 p-tilde and c: 9 each.
  ASSERT_EQ(norms.size(), 3u);
  EXPECT_NEAR(norms[0], std::sqrt(50.), 1e-14);
  EXPECT_NEAR(norms[1], 3., 1e-14);
  EXPECT_NEAR(norms[2], 3., 1e-14);
  AffineConstraints<double> constraints;
  constraints.add_line(0); // a u unknown
  constraints.close();
  field_norms(disc, v, &constraints, norms);
  EXPECT_NEAR(norms[0], std::sqrt(49.), 1e-14);
  EXPECT_NEAR(norms[1], 3., 1e-14);
}

TEST(InitialState, PTildeCancelsTheOsmoticPressure)
{
  // p = p-tilde + R theta Phi c = 0 at t = 0: p-tilde = -R theta Phi c at every node, with
  // c = 2 in the cells of material 0 and 7 in those of material 5 (nodes they share: 7);
  // a solute a stage sets starts at 0.
  parallel::distributed::Triangulation<2> tria(MPI_COMM_WORLD);
  GridGenerator::subdivided_hyper_rectangle(tria, {4, 1}, Point<2>(), Point<2>(4., 1.));
  for (const auto &cell : tria.active_cell_iterators())
    if (cell->center()[0] > 2.)
      cell->set_material_id(5);
  Discretisation<2> disc(MPI_COMM_WORLD, false, 2, tria);
  disc.distribute(spaces<2>(1));
  std::vector<SoluteStart> solutes(2);
  solutes[0].initial                        = 2.;
  solutes[0].initial_by_region              = {{5, 7.}};
  solutes[1].initial                        = 3.;
  solutes[1].set_by_stage                   = true;
  const double                  R_theta_Phi = 0.5;
  TrilinosWrappers::MPI::Vector solution(disc.owned, MPI_COMM_WORLD);
  set_initial_state(disc, solutes, R_theta_Phi, solution);
  std::map<std::pair<double, double>, double> p, c;
  for_each_dof(disc, [&](const unsigned int comp, const Point<2> &x, const auto dof) {
    if (comp < 2)
      EXPECT_EQ(solution[dof], 0.);
    else if (comp == 2)
      p[key(x)] = solution[dof];
    else if (comp == 3)
      c[key(x)] = solution[dof];
    else
      EXPECT_EQ(solution[dof], 0.); // set by a stage: 0 before it
  });
  ASSERT_EQ(p.size(), 10u);
  ASSERT_EQ(c.size(), 10u);
  for (const auto &[x, value] : c)
    {
      EXPECT_EQ(value, x.first >= 2. ? 7. : 2.) << x.first;
      EXPECT_NEAR(p[x], -R_theta_Phi * value, 1e-15) << x.first;
    }
}

TEST(InitialState, AStageSetsASoluteAtConstantFluidPressure)
{
  // From p-tilde = 1 and c = 0: c = 2 (4 in material 5), p-tilde = 1 - R theta Phi c, so that
  // p = p-tilde + R theta Phi c stays 1; the solute the stage does not set is left as it is.
  parallel::distributed::Triangulation<2> tria(MPI_COMM_WORLD);
  GridGenerator::subdivided_hyper_rectangle(tria, {4, 1}, Point<2>(), Point<2>(4., 1.));
  for (const auto &cell : tria.active_cell_iterators())
    if (cell->center()[0] < 1.)
      cell->set_material_id(5);
  Discretisation<2> disc(MPI_COMM_WORLD, false, 2, tria);
  disc.distribute(spaces<2>(1));
  std::vector<SoluteStart> solutes(2);
  solutes[1].initial           = 2.;
  solutes[1].initial_by_region = {{5, 4.}};
  solutes[1].set_by_stage      = true;
  TrilinosWrappers::MPI::Vector solution(disc.owned, MPI_COMM_WORLD);
  for_each_dof(disc, [&](const unsigned int comp, const Point<2> &, const auto dof) {
    solution[dof] = comp == 2 ? 1. : (comp == 3 ? 0.25 : 0.);
  });
  solution.compress(VectorOperation::insert);
  const double R_theta_Phi = 0.5;
  set_stage_solutes(disc, solutes, {1}, R_theta_Phi, solution);
  std::map<std::pair<double, double>, double> p, c, other;
  for_each_dof(disc, [&](const unsigned int comp, const Point<2> &x, const auto dof) {
    if (comp == 2)
      p[key(x)] = solution[dof];
    else if (comp == 3)
      other[key(x)] = solution[dof];
    else if (comp == 4)
      c[key(x)] = solution[dof];
  });
  ASSERT_EQ(c.size(), 10u);
  for (const auto &[x, value] : c)
    {
      // A node shared by both materials takes the value of the first cell it is in (x = 0
      // to 1: material 5).
      EXPECT_EQ(value, x.first <= 1. ? 4. : 2.) << x.first;
      EXPECT_NEAR(p[x] + R_theta_Phi * value, 1., 1e-15) << x.first;
      EXPECT_EQ(other[x], 0.25);
    }
}

TEST(FieldLayout, DisplacementNodesAndTheirVertexWeights)
{
  // Q2 displacements on 2 x 2 cells: 25 nodes; their Q1 weights (the p-multigrid's coarse
  // space) are 1 entry at the 9 vertices, 2 at the 12 edge midpoints, 4 at the 4 centres,
  // each summing to 1 (Q1 is a partition of unity) and reproducing the node (linear
  // precision). Q1 displacements: 9 nodes, no coarse space.
  for (const unsigned int degree : {1u, 2u})
    {
      parallel::distributed::Triangulation<2> tria(MPI_COMM_WORLD);
      GridGenerator::subdivided_hyper_rectangle(tria, {2, 2}, Point<2>(), Point<2>(2., 4.));
      Discretisation<2> disc(MPI_COMM_WORLD, false, 1, tria);
      disc.distribute(spaces<2>(degree));
      const FieldLayout  layout  = field_layout(disc, degree);
      const unsigned int n_nodes = degree == 1 ? 9 : 25;
      ASSERT_EQ(layout.u_by_node.size(), 2 * n_nodes);
      ASSERT_EQ(layout.u_node_points.size(), 2 * n_nodes);
      EXPECT_EQ(layout.higher_order_u, degree == 2);
      if (degree == 1)
        {
          EXPECT_TRUE(layout.u_coarse_start.empty());
          continue;
        }
      ASSERT_EQ(layout.u_coarse_start.size(), n_nodes + 1);
      EXPECT_EQ(layout.u_coarse_weight.size(), 9u + 2 * 12 + 4 * 4);
      // The vertices' coordinates by their x unknown (a vertex lists itself alone).
      std::map<types::global_dof_index, Point<2>> vertex;
      for (unsigned int n = 0; n < n_nodes; ++n)
        if (layout.u_coarse_start[n + 1] - layout.u_coarse_start[n] == 1)
          vertex[layout.u_coarse_dofs[2 * layout.u_coarse_start[n]]] =
            Point<2>(layout.u_node_points[2 * n], layout.u_node_points[2 * n + 1]);
      ASSERT_EQ(vertex.size(), 9u);
      for (unsigned int n = 0; n < n_nodes; ++n)
        {
          double   sum = 0.;
          Point<2> x;
          for (unsigned int e = layout.u_coarse_start[n]; e < layout.u_coarse_start[n + 1]; ++e)
            {
              sum += layout.u_coarse_weight[e];
              x += layout.u_coarse_weight[e] * vertex.at(layout.u_coarse_dofs[2 * e]);
            }
          EXPECT_NEAR(sum, 1., 1e-14);
          EXPECT_NEAR(x[0], layout.u_node_points[2 * n], 1e-14);
          EXPECT_NEAR(x[1], layout.u_node_points[2 * n + 1], 1e-14);
        }
    }
}

TEST(JacobianCheck, BlockErrorsRelativeToTheBlock)
{
  // Fields u (rows 0, 1) and p (row 2). An entry of the u-u block off by 0.1 against the
  // block's largest entry 4: error 0.025. A p-u coupling the analytic Jacobian lacks (0 there,
  // 0.5 by differences): error 1, whatever its size.
  FullMatrix<double> K(3, 3);
  K(0, 0) = 4.;
  K(0, 1) = K(1, 0) = 1.;
  K(1, 1)           = 3.;
  K(2, 2)           = 2.;
  FullMatrix<double> K_fd(K);
  K_fd(0, 1)                                = 1.1;
  const std::vector<unsigned char> field_of = {0, 0, 1};
  const std::vector<std::string>   names    = {"u", "p"};
  std::string                      report;
  EXPECT_NEAR(jacobian_block_error(K, K, field_of, names), 0., 1e-15);
  EXPECT_NEAR(jacobian_block_error(K, K_fd, field_of, names, &report), 0.1 / 4., 1e-14);
  EXPECT_NE(report.find("u-u: max|K| " + scientific(4.) + ", max|K_FD| " + scientific(4.) +
                        ", error " + scientific(0.025)),
            std::string::npos)
    << report;
  K_fd(2, 0) = 0.5;
  EXPECT_NEAR(jacobian_block_error(K, K_fd, field_of, names), 1., 1e-15);
  // A block below 1e-3 of its row's largest entry is measured against that floor: 1e-9 off
  // in a p-u block of 1e-6 when the row's largest is 2 is an error 1e-9 / 2e-3.
  K(2, 0)    = 1e-6;
  K_fd(2, 0) = 1e-6 + 1e-9;
  EXPECT_NEAR(jacobian_block_error(K, K_fd, field_of, names), 0.1 / 4., 1e-14);
  K_fd(0, 1) = 1.;
  EXPECT_NEAR(jacobian_block_error(K, K_fd, field_of, names), 1e-9 / 2e-3, 1e-12);
}

// Requirement: the spaces are the Finite element section's degrees, Mesh/Solid regions and
// whether the solid region's Formulation is three-field.
TEST(Discretisation, SpacesOfTheParameters)
{
  Parameters p;
  p.fe.degree_u          = 1;
  p.fe.degree_p          = 2;
  p.fe.degree_c          = 3;
  p.mesh.solid_regions   = {4, 7};
  DiscretisationSpaces s = discretisation_spaces(p);
  EXPECT_EQ(s.degree_u, 1u);
  EXPECT_EQ(s.degree_p, 2u);
  EXPECT_EQ(s.degree_c, 3u);
  EXPECT_EQ(s.solid_regions, (std::vector<unsigned int>{4, 7}));
  EXPECT_TRUE(s.three_field_wall); // the default formulation
  p.solid_region.formulation = Parameters::SolidRegion::Formulation::displacement;
  EXPECT_FALSE(discretisation_spaces(p).three_field_wall);
}

// Requirement: the matrix of one Q1/Q1 mixture cell couples all its 8 x 3 + 8 = 32 dofs
// (32^2 entries), a constrained dof's row and column included (x_0 = x_1: the pattern must
// hold what any later constraint set couples; without them it would have 32^2 - 2 x 31).
TEST(Discretisation, MatrixPatternOfOneCell)
{
  parallel::distributed::Triangulation<3> tria(MPI_COMM_WORLD);
  GridGenerator::hyper_cube(tria);
  Discretisation<3> disc(MPI_COMM_WORLD, false, 0, tria);
  disc.distribute(spaces<3>(1));
  ASSERT_EQ(disc.dof_handler.n_dofs(), 32u);
  AffineConstraints<double> constraints(disc.relevant);
  constraints.add_line(0);
  constraints.add_entry(0, 1, 1.);
  constraints.close();
  TrilinosWrappers::SparseMatrix matrix;
  reinit_matrix(disc, constraints, matrix);
  EXPECT_EQ(matrix.m(), 32u);
  EXPECT_EQ(matrix.n(), 32u);
  EXPECT_EQ(matrix.n_nonzero_elements(), 32u * 32u);
}
