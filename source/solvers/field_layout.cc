/**
 * @file
 * The field layout of a discretisation (solvers/field_layout.h).
 */

#include <deal.II/fe/fe_q.h>

#include <thrombosim/solvers/field_layout.h>

#include <array>
#include <cmath>
#include <map>
#include <set>
#include <vector>

namespace thrombosim
{
  using namespace dealii;

  template <int dim>
  FieldLayout
  field_layout(const Discretisation<dim> &disc, const unsigned int degree_u)
  {
    FieldLayout layout;
    layout.owned          = disc.owned;
    layout.n_fields       = disc.n_fields;
    layout.field_of_owned = disc.field_of_owned;
    layout.dim            = dim;
    layout.higher_order_u = degree_u > 1;
    std::vector<types::global_dof_index> dofs;
    std::set<types::global_dof_index>    seen;  // nodes listed, by their first component
    const FE_Q<dim>                      q1(1); // the p-multigrid's coarse space
    for (const auto &cell : disc.dof_handler.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          dofs.resize(cell->get_fe().n_dofs_per_cell());
          cell->get_dof_indices(dofs);
          // The u unknowns of one node: the same shape function of the scalar element in
          // each component.
          std::map<unsigned int, std::array<types::global_dof_index, dim>> node;
          for (unsigned int i = 0; i < dofs.size(); ++i)
            {
              const auto [c, shape] = cell->get_fe().system_to_component_index(i);
              if (c < dim && disc.owned.is_element(dofs[i]))
                node[shape][c] = dofs[i];
            }
          const auto &fe       = cell->get_fe();
          const auto &unit_pts = fe.base_element(0).get_unit_support_points();
          for (const auto &[shape, d] : node)
            if (seen.insert(d[0]).second)
              {
                for (unsigned int c = 0; c < dim; ++c)
                  layout.u_by_node.push_back(disc.owned.index_within_set(d[c]));
                const Point<dim> x =
                  disc.mapping[0].transform_unit_to_real_cell(cell, unit_pts[shape]);
                for (unsigned int c = 0; c < dim; ++c)
                  layout.u_node_points.push_back(x[c]);
                if (degree_u < 2)
                  continue;
                // The node's Q1 interpolation weights (FE_Q numbers the vertices first, so
                // Q1's shape v is the one of vertex v; at a vertex they are exactly 1 and 0).
                layout.u_coarse_start.push_back(layout.u_coarse_weight.size());
                for (unsigned int v = 0; v < GeometryInfo<dim>::vertices_per_cell; ++v)
                  {
                    const double w = q1.shape_value(v, unit_pts[shape]);
                    if (std::abs(w) < 1e-12)
                      continue;
                    layout.u_coarse_weight.push_back(w);
                    for (unsigned int c = 0; c < dim; ++c)
                      layout.u_coarse_dofs.push_back(dofs[fe.component_to_system_index(c, v)]);
                  }
              }
        }
    if (degree_u >= 2)
      layout.u_coarse_start.push_back(layout.u_coarse_weight.size());
    return layout;
  }

  template FieldLayout
  field_layout(const Discretisation<2> &, const unsigned int);
  template FieldLayout
  field_layout(const Discretisation<3> &, const unsigned int);
} // namespace thrombosim
