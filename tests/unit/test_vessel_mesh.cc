// Tests of the built-in vessel mesh (mesh/vessel_mesh.h): volumes, boundary areas and ids,
// the conforming thrombus-wall interface, and the grading, in both forms (axisymmetric r-z and
// the 3D quarter segment). References are the exact measures of the cylinders and annuli.

#include <deal.II/base/quadrature_lib.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/fe/mapping_q.h>
#include <deal.II/grid/tria.h>
#include <deal.II/lac/affine_constraints.h>

#include <thrombosim/mesh/vessel_mesh.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <map>
#include <set>
#include <vector>

using namespace dealii;
using namespace thrombosim::mesh;

namespace
{
  const double pi = numbers::PI;

  /** Volumes of the materials (2D: with the 2 pi r weight) and boundary measures by id (2D:
   * plain lengths), with a mapping of degree @p degree (it follows the manifolds). */
  template <int dim>
  void
  measures(const Triangulation<dim>       &tria,
           const unsigned int              degree,
           std::map<unsigned int, double> &volume,
           std::map<unsigned int, double> &area)
  {
    const MappingQ<dim> mapping(degree);
    const FE_Q<dim>     fe(1);
    DoFHandler<dim>     dh(tria);
    dh.distribute_dofs(fe);
    FEValues<dim>     fv(mapping,
                     fe,
                     QGauss<dim>(degree + 2),
                     update_quadrature_points | update_JxW_values);
    FEFaceValues<dim> ffv(mapping, fe, QGauss<dim - 1>(degree + 2), update_JxW_values);
    for (const auto &cell : dh.active_cell_iterators())
      {
        fv.reinit(cell);
        for (unsigned int q = 0; q < fv.n_quadrature_points; ++q)
          volume[cell->material_id()] +=
            fv.JxW(q) * (dim == 2 ? 2. * pi * fv.quadrature_point(q)[0] : 1.);
        for (const unsigned int f : cell->face_indices())
          if (cell->face(f)->at_boundary())
            {
              ffv.reinit(cell, f);
              for (unsigned int q = 0; q < ffv.n_quadrature_points; ++q)
                area[cell->face(f)->boundary_id()] += ffv.JxW(q);
            }
      }
  }

  VesselMesh
  graded_geometry()
  {
    VesselMesh g;
    g.grading = 3.;
    return g;
  }
} // namespace

// Requirement: the axisymmetric mesh has the exact volumes pi R^2 L_t (thrombus) and
// pi ((R+t)^2 - R^2) L_w (wall) with the 2 pi r weight, the boundary ids 0-5 with their exact
// lengths (0: R + t, 1: L_t, 2: R, 3: L_w - L_t, 4: L_w, 5: t), all to round-off (straight
// cells, Gauss quadrature exact for the weight), uniform and graded.
TEST(VesselMesh, AxisymmetricMeasures)
{
  for (const double grading : {1., 3.})
    {
      VesselMesh g;
      g.grading = grading;
      Triangulation<2> tria;
      make_vessel_mesh(g, tria);
      std::map<unsigned int, double> volume, area;
      measures(tria, 1, volume, area);
      EXPECT_EQ(volume.size(), 2u);
      EXPECT_NEAR(volume[0], pi * 0.36 * 2., 1e-12);
      EXPECT_NEAR(volume[1], pi * (0.49 - 0.36) * 4., 1e-12);
      const std::map<unsigned int, double> expected{
        {0, 0.7}, {1, 2.}, {2, 0.6}, {3, 2.}, {4, 4.}, {5, 0.1}};
      EXPECT_EQ(area.size(), expected.size());
      for (const auto &[id, length] : expected)
        EXPECT_NEAR(area[id], length, 1e-12) << "boundary id " << id;
      EXPECT_EQ(tria.n_active_cells(), 6u * 8u + 2u * 12u);
    }
}

// Requirement: the 3D quarter has the exact volumes pi R^2 L_t / 4 and pi ((R+t)^2 - R^2) L_w
// / 4 and the boundary ids 0, 2-7 with their exact areas, to the accuracy of a degree-4
// mapping that follows the cylindrical manifolds (error ~ (angle step)^8 ~ 1e-9: tolerance 1e-7
// relative); a degree-1 mapping is within 3 % (the chord error ~ (angle step)^2 / 6: measured
// 1.1 % uniform, 2.6 % graded, whose core has fewer cells around), and one global refinement
// along the manifolds divides that error by about 4.
TEST(VesselMesh, QuarterSegmentMeasures)
{
  for (const double grading : {1., 3.})
    {
      VesselMesh g;
      g.grading = grading;
      Triangulation<3> tria;
      make_vessel_mesh(g, tria);
      std::map<unsigned int, double> volume, area;
      measures(tria, 4, volume, area);
      const double V0 = pi * 0.36 * 2. / 4., V1 = pi * (0.49 - 0.36) * 4. / 4.;
      EXPECT_NEAR(volume[0] / V0, 1., 1e-7);
      EXPECT_NEAR(volume[1] / V1, 1., 1e-7);
      const std::map<unsigned int, double> expected{{0, pi * 0.49 / 4.},
                                                    {2, pi * 0.36 / 4.},
                                                    {3, pi / 2. * 0.6 * 2.},
                                                    {4, pi / 2. * 0.7 * 4.},
                                                    {5, pi * 0.13 / 4.},
                                                    {6, 0.6 * 2. + 0.1 * 4.},
                                                    {7, 0.6 * 2. + 0.1 * 4.}};
      EXPECT_EQ(area.size(), expected.size());
      for (const auto &[id, a] : expected)
        EXPECT_NEAR(area[id] / a, 1., 1e-7) << "boundary id " << id;

      std::map<unsigned int, double> v1, a1;
      measures(tria, 1, v1, a1);
      const double e_coarse = std::abs(v1[0] / V0 - 1.);
      tria.refine_global(1);
      std::map<unsigned int, double> v2, a2;
      measures(tria, 1, v2, a2);
      const double e_fine = std::abs(v2[0] / V0 - 1.);
      std::cout << "  3D quarter, grading " << grading << ": Q1-mapping volume error " << e_coarse
                << ", after one refinement " << e_fine << std::endl;
      EXPECT_LT(e_coarse, 3e-2);
      EXPECT_LT(e_fine, 0.35 * e_coarse);
      EXPECT_NEAR(v2[1] / V1, 1., 0.35 * std::abs(v1[1] / V1 - 1.) + 1e-12);
    }
}

// Requirement: thrombus and wall share nodes on r = R, 0 <= z <= L_t: the mesh is conforming
// (no hanging-node constraints for Q2), every interface face has a neighbour of the other
// material, and the interface measure is L_t (2D) or pi/2 R L_t (3D, degree-4 mapping).
template <int dim>
void
check_interface()
{
  Triangulation<dim> tria;
  make_vessel_mesh(graded_geometry(), tria);
  const FE_Q<dim> fe(2);
  DoFHandler<dim> dh(tria);
  dh.distribute_dofs(fe);
  AffineConstraints<double> constraints;
  DoFTools::make_hanging_node_constraints(dh, constraints);
  EXPECT_EQ(constraints.n_constraints(), 0u);

  const MappingQ<dim> mapping(4);
  FEFaceValues<dim>   ffv(mapping, fe, QGauss<dim - 1>(6), update_JxW_values);
  double              measure = 0.;
  unsigned int        n_faces = 0;
  for (const auto &cell : dh.active_cell_iterators())
    if (cell->material_id() == vessel_ids::thrombus)
      for (const unsigned int f : cell->face_indices())
        if (!cell->face(f)->at_boundary() && cell->neighbor(f)->material_id() == vessel_ids::wall)
          {
            EXPECT_FALSE(cell->neighbor(f)->has_children());
            EXPECT_EQ(cell->neighbor(f)->neighbor(cell->neighbor_of_neighbor(f)), cell);
            ffv.reinit(cell, f);
            for (unsigned int q = 0; q < ffv.n_quadrature_points; ++q)
              measure += ffv.JxW(q);
            ++n_faces;
          }
  EXPECT_GT(n_faces, 0u);
  EXPECT_NEAR(measure / (dim == 2 ? 2. : pi / 2. * 0.6 * 2.), 1., 1e-7);
}

TEST(VesselMesh, ConformingInterfaceAxisymmetric)
{
  check_interface<2>();
}

TEST(VesselMesh, ConformingInterface3D)
{
  check_interface<3>();
}

// Requirement: the grading ratio is respected: along the thrombus radius (z = 0) and along its
// axis (r = 0) the largest cell is `grading` times the smallest, the smallest at r = R and at
// z = L_t; beyond the thrombus (along the outer wall) the smallest is at z = L_t, the same
// ratio; consecutive cells differ by a constant factor. The 3D quarter carries the same radial
// nodes on its x axis. Round-off (1e-12).
TEST(VesselMesh, Grading)
{
  const VesselMesh g = graded_geometry();
  Triangulation<2> tria;
  make_vessel_mesh(g, tria);
  std::set<double> r_axis, z_axis, z_outer;
  for (const auto &v : tria.get_vertices())
    {
      if (std::abs(v[1]) < 1e-12 && v[0] <= 0.6 + 1e-12)
        r_axis.insert(v[0]);
      if (std::abs(v[0]) < 1e-12)
        z_axis.insert(v[1]);
      if (std::abs(v[0] - 0.7) < 1e-12 && v[1] >= 2. - 1e-12)
        z_outer.insert(v[1]);
    }
  const auto sizes = [](const std::set<double> &x) {
    std::vector<double> h;
    for (auto it = std::next(x.begin()); it != x.end(); ++it)
      h.push_back(*it - *std::prev(it));
    return h;
  };
  const std::vector<double> hr = sizes(r_axis), hz = sizes(z_axis), hw = sizes(z_outer);
  ASSERT_EQ(hr.size(), g.n_radial_thrombus);
  ASSERT_EQ(hz.size(), g.n_axial_thrombus);
  ASSERT_EQ(hw.size(), g.n_axial_wall);
  EXPECT_NEAR(hr.front() / hr.back(), 3., 1e-12);
  EXPECT_NEAR(hz.front() / hz.back(), 3., 1e-12);
  EXPECT_NEAR(hw.back() / hw.front(), 3., 1e-12);
  for (unsigned int k = 1; k + 1 < hr.size(); ++k)
    EXPECT_NEAR(hr[k] / hr[k - 1], hr[k + 1] / hr[k], 1e-12);

  Triangulation<3> tria3;
  make_vessel_mesh(g, tria3);
  std::set<double> x_axis;
  for (const auto &v : tria3.get_vertices())
    if (std::abs(v[1]) < 1e-12 && std::abs(v[2]) < 1e-12 && v[0] <= 0.6 + 1e-12)
      x_axis.insert(v[0]);
  ASSERT_EQ(x_axis.size(), r_axis.size());
  for (auto a = x_axis.begin(), b = r_axis.begin(); a != x_axis.end(); ++a, ++b)
    EXPECT_NEAR(*a, *b, 1e-12);
}
