// The built-in vessel mesh (see include/thrombosim/mesh/vessel_mesh.h).

#include <deal.II/base/table.h>
#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/manifold_lib.h>
#include <deal.II/grid/tria.h>

#include <thrombosim/base/exceptions.h>
#include <thrombosim/mesh/vessel_mesh.h>

#include <cmath>
#include <set>
#include <string>

namespace thrombosim::mesh
{
  using dealii::Point;
  using dealii::Triangulation;

  void
  VesselMesh::check() const
  {
    const auto fail = [](const std::string &what) { throw InputError("Vessel mesh: " + what); };
    if (!(thrombus_radius > 0.))
      fail("thrombus radius = " + std::to_string(thrombus_radius) + " must be > 0");
    if (!(thrombus_half_length > 0.))
      fail("thrombus half length = " + std::to_string(thrombus_half_length) + " must be > 0");
    if (!(wall_thickness > 0.))
      fail("wall thickness = " + std::to_string(wall_thickness) + " must be > 0");
    if (!(wall_half_length > thrombus_half_length))
      fail("wall half length = " + std::to_string(wall_half_length) +
           " must exceed the thrombus half length " + std::to_string(thrombus_half_length));
    if (n_radial_thrombus < 1 || n_radial_wall < 1 || n_axial_thrombus < 1 || n_axial_wall < 1)
      fail("every cell count must be >= 1");
    if (!(grading >= 1.))
      fail("grading = " + std::to_string(grading) + " must be >= 1 (1 = uniform)");
  }

  std::vector<double>
  graded_nodes(const double       x0,
               const double       x1,
               const unsigned int n,
               const double       ratio,
               const bool         fine_at_end)
  {
    // sizes h_k = h_0 q^k, q = ratio^(-1/(n-1)) (shrinking), sum h_k = x1 - x0
    const double        q = n > 1 ? std::pow(ratio, -1. / (n - 1)) : 1.;
    std::vector<double> h(n);
    double              sum = 0.;
    for (unsigned int k = 0; k < n; ++k)
      sum += (h[k] = std::pow(q, double(k)));
    std::vector<double> x(n + 1, x0);
    for (unsigned int k = 0; k < n; ++k)
      x[k + 1] = x[k] + (x1 - x0) * h[fine_at_end ? k : n - 1 - k] / sum;
    x[n] = x1;
    return x;
  }

  namespace
  {
    /** Axial nodes 0 ... L_t ... L_w, fine toward z = L_t from both sides. */
    std::vector<double>
    axial_nodes(const VesselMesh &g)
    {
      std::vector<double> z =
        graded_nodes(0., g.thrombus_half_length, g.n_axial_thrombus, g.grading, true);
      const std::vector<double> zw =
        graded_nodes(g.thrombus_half_length, g.wall_half_length, g.n_axial_wall, g.grading, false);
      z.insert(z.end(), zw.begin() + 1, zw.end());
      return z;
    }

    /** Radial nodes 0 ... R ... R + t, fine toward r = R inside the thrombus. */
    std::vector<double>
    radial_nodes(const VesselMesh &g)
    {
      std::vector<double> r =
        graded_nodes(0., g.thrombus_radius, g.n_radial_thrombus, g.grading, true);
      const std::vector<double> rw = graded_nodes(
        g.thrombus_radius, g.thrombus_radius + g.wall_thickness, g.n_radial_wall, 1., true);
      r.insert(r.end(), rw.begin() + 1, rw.end());
      return r;
    }

    /**
     * Material ids by the cell centre (r < R: thrombus) and boundary ids by the face's
     * vertices (a face is on a surface when all its vertices are), the same code for both
     * dimensions; r is x in 2D and sqrt(x^2 + y^2) in 3D, z the last coordinate.
     */
    template <int dim>
    void
    set_ids(const VesselMesh &g, Triangulation<dim> &tria)
    {
      const double R = g.thrombus_radius, Ro = R + g.wall_thickness;
      const double Lt = g.thrombus_half_length, Lw = g.wall_half_length;
      const double tol  = 1e-10 * Lw;
      const auto   r_of = [](const Point<dim> &p) {
        return dim == 2 ? p[0] : std::sqrt(p[0] * p[0] + p[1] * p[1]);
      };
      for (const auto &cell : tria.active_cell_iterators())
        {
          cell->set_material_id(r_of(cell->center()) < R ? vessel_ids::thrombus : vessel_ids::wall);
          for (const unsigned int f : cell->face_indices())
            {
              if (!cell->face(f)->at_boundary())
                continue;
              const auto face = cell->face(f);
              const auto all  = [&](const auto &predicate) {
                for (const unsigned int v : face->vertex_indices())
                  if (!predicate(face->vertex(v)))
                    return false;
                return true;
              };
              const auto near = [&](const double a, const double b) {
                return std::abs(a - b) < tol;
              };
              unsigned int id = dealii::numbers::invalid_unsigned_int;
              if (all([&](const Point<dim> &p) { return near(p[dim - 1], 0.); }))
                id = vessel_ids::mid_plane;
              else if (dim == 2 && all([&](const Point<dim> &p) { return near(p[0], 0.); }))
                id = vessel_ids::axis;
              else if (dim == 3 && all([&](const Point<dim> &p) { return near(p[0], 0.); }))
                id = vessel_ids::symmetry_x;
              else if (dim == 3 && all([&](const Point<dim> &p) { return near(p[1], 0.); }))
                id = vessel_ids::symmetry_y;
              else if (all([&](const Point<dim> &p) { return near(r_of(p), Ro); }))
                id = vessel_ids::outer_wall;
              else if (all([&](const Point<dim> &p) { return near(p[dim - 1], Lw); }))
                id = vessel_ids::wall_end;
              else if (all([&](const Point<dim> &p) { return near(p[dim - 1], Lt); }))
                id = vessel_ids::blood_surface;
              else if (all([&](const Point<dim> &p) { return near(r_of(p), R); }))
                id = vessel_ids::inner_wall;
              Assert(id != dealii::numbers::invalid_unsigned_int,
                     dealii::ExcMessage("vessel mesh: a boundary face on no known surface"));
              face->set_boundary_id(id);
            }
        }
    }

    /**
     * The quarter cross-section (x, y >= 0) of thrombus and wall: a square core
     * [0, s]^2 on the first n_c radial nodes, a ring from the square to the circle r = R on
     * the remaining thrombus nodes (straight rays at equal angles, interpolated so that the
     * x and y axes carry exactly the radial nodes), and the wall annulus in polar form.
     */
    void
    make_cross_section(const VesselMesh &g, Triangulation<2> &section)
    {
      const std::vector<double> rn = radial_nodes(g);
      const double              R  = g.thrombus_radius;
      const unsigned int        nt = g.n_radial_thrombus, nw = g.n_radial_wall;
      // the core: the last node at or below 0.55 R (its corner at <= 0.78 R), >= 1 cell, and
      // at least one ring cell
      unsigned int n_c = 1;
      while (n_c + 1 < nt && rn[n_c + 1] <= 0.55 * R)
        ++n_c;
      const double       s  = rn[n_c];
      const unsigned int nr = nt - n_c; // ring cells along a radius
      const unsigned int nk = 2 * n_c;  // cells around the quarter
      const double       pi = dealii::numbers::PI;

      std::vector<Point<2>> vertices;
      // core vertices (i, j), i, j = 0..n_c
      const auto core = [&](const unsigned int i, const unsigned int j) {
        return i * (n_c + 1) + j;
      };
      for (unsigned int i = 0; i <= n_c; ++i)
        for (unsigned int j = 0; j <= n_c; ++j)
          vertices.emplace_back(rn[i], rn[j]);
      // the square's outer boundary, k = 0..nk: right edge up, then top edge leftward
      const auto square_vertex = [&](const unsigned int k) {
        return k <= n_c ? core(n_c, k) : core(nk - k, n_c);
      };
      // ring and wall vertices along ray k, layer l = 1..nr + nw (l = 0 is the square)
      const unsigned int first = vertices.size();
      const auto         ray   = [&](const unsigned int k, const unsigned int l) {
        return l == 0 ? square_vertex(k) : first + k * (nr + nw) + (l - 1);
      };
      for (unsigned int k = 0; k <= nk; ++k)
        {
          const double   theta = 0.5 * pi * k / nk;
          const Point<2> e(std::cos(theta), std::sin(theta));
          const Point<2> q = vertices[square_vertex(k)];
          for (unsigned int l = 1; l <= nr + nw; ++l)
            {
              const double rl = rn[n_c + l];
              if (l <= nr)
                {
                  const double t = (rl - s) / (R - s);
                  vertices.push_back(Point<2>((1. - t) * q + t * R * e));
                }
              else
                vertices.push_back(Point<2>(rl * e));
            }
        }

      std::vector<dealii::CellData<2>> cells;
      const auto                       add = [&](const unsigned int v0,
                           const unsigned int v1,
                           const unsigned int v2,
                           const unsigned int v3) {
        // deal.II's lexicographic vertex order: (0,0), (1,0), (0,1), (1,1)
        dealii::CellData<2> c;
        c.vertices = {v0, v1, v2, v3};
        cells.push_back(c);
      };
      for (unsigned int i = 0; i < n_c; ++i)
        for (unsigned int j = 0; j < n_c; ++j)
          add(core(i, j), core(i + 1, j), core(i, j + 1), core(i + 1, j + 1));
      for (unsigned int k = 0; k < nk; ++k)
        for (unsigned int l = 0; l < nr + nw; ++l)
          // radial direction first, counterclockwise second: positive orientation
          add(ray(k, l), ray(k, l + 1), ray(k + 1, l), ray(k + 1, l + 1));
      dealii::SubCellData subcell;
      section.create_triangulation(vertices, cells, subcell);
    }
  } // namespace

  template <>
  void
  make_vessel_mesh<2>(const VesselMesh &g, Triangulation<2> &coarse)
  {
    g.check();
    const std::vector<double>        r = radial_nodes(g), z = axial_nodes(g);
    std::vector<std::vector<double>> spacing(2);
    for (unsigned int i = 0; i + 1 < r.size(); ++i)
      spacing[0].push_back(r[i + 1] - r[i]);
    for (unsigned int i = 0; i + 1 < z.size(); ++i)
      spacing[1].push_back(z[i + 1] - z[i]);
    // cells of the blood (r < R, z > L_t) get the invalid id: subdivided_hyper_rectangle
    // leaves them out
    dealii::Table<2, dealii::types::material_id> ids(spacing[0].size(), spacing[1].size());
    for (unsigned int i = 0; i < spacing[0].size(); ++i)
      for (unsigned int j = 0; j < spacing[1].size(); ++j)
        ids[i][j] =
          i < g.n_radial_thrombus ?
            (j < g.n_axial_thrombus ? vessel_ids::thrombus : dealii::numbers::invalid_material_id) :
            vessel_ids::wall;
    coarse.clear();
    dealii::GridGenerator::subdivided_hyper_rectangle(coarse, spacing, Point<2>(), ids);
    set_ids(g, coarse);
  }

  template <>
  void
  make_vessel_mesh<3>(const VesselMesh &g, Triangulation<3> &coarse)
  {
    g.check();
    if (g.n_radial_thrombus < 2)
      throw InputError("Vessel mesh: the 3D quarter needs >= 2 radial cells in the thrombus "
                       "(core and ring); found " +
                       std::to_string(g.n_radial_thrombus));
    Triangulation<2> section;
    make_cross_section(g, section);
    Triangulation<3> full;
    dealii::GridGenerator::extrude_triangulation(section, axial_nodes(g), full);

    const double                                              R  = g.thrombus_radius;
    const double                                              Lt = g.thrombus_half_length;
    std::set<typename Triangulation<3>::active_cell_iterator> blood;
    for (const auto &cell : full.active_cell_iterators())
      {
        const Point<3> c = cell->center();
        if (std::hypot(c[0], c[1]) < R && c[2] > Lt)
          blood.insert(cell);
      }
    coarse.clear();
    dealii::GridGenerator::create_triangulation_with_removed_cells(full, blood, coarse);
    set_ids(g, coarse);

    // Manifolds: the wall cells and every face on r = R are cylindrical; the ring of the
    // thrombus core (cells touching the circle) interpolates between the flat core and it.
    const double tol = 1e-10 * g.wall_half_length;
    for (const auto &cell : coarse.active_cell_iterators())
      {
        if (cell->material_id() == vessel_ids::wall)
          {
            cell->set_all_manifold_ids(vessel_ids::cylindrical_manifold);
            continue;
          }
        bool touches_circle = false;
        for (const unsigned int v : cell->vertex_indices())
          touches_circle |= std::abs(std::hypot(cell->vertex(v)[0], cell->vertex(v)[1]) - R) < tol;
        if (touches_circle)
          cell->set_all_manifold_ids(vessel_ids::transfinite_manifold);
      }
    for (const auto &cell : coarse.active_cell_iterators())
      for (const unsigned int f : cell->face_indices())
        {
          bool on_circle = true;
          for (const unsigned int v : cell->face(f)->vertex_indices())
            on_circle &=
              std::abs(std::hypot(cell->face(f)->vertex(v)[0], cell->face(f)->vertex(v)[1]) - R) <
              tol;
          if (on_circle)
            cell->face(f)->set_all_manifold_ids(vessel_ids::cylindrical_manifold);
        }
    coarse.set_manifold(vessel_ids::cylindrical_manifold, dealii::CylindricalManifold<3>(2));
    dealii::TransfiniteInterpolationManifold<3> transfinite;
    transfinite.initialize(coarse);
    coarse.set_manifold(vessel_ids::transfinite_manifold, transfinite);
  }
} // namespace thrombosim::mesh
