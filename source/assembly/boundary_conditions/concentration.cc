/**
 * @file
 * Boundary conditions/Concentration: a prescribed solute concentration (Dirichlet), also on
 * the mixture/solid interface (the mixture side's face dofs there). A load curve at 0
 * switches it off: no flux then. The baths of Fluid pressure read these entries
 * (BoundaryConditions::bath_concentration).
 */

#include <thrombosim/assembly/boundary_conditions.h>

namespace thrombosim
{
  namespace
  {
    template <int dim>
    class Concentration final : public BoundaryCondition<dim>
    {
    public:
      void
      dirichlet_targets(BoundaryConditions<dim>                           &bcs,
                        const BoundaryEntry                               &e,
                        const double                                       t,
                        std::map<dealii::types::global_dof_index, double> &targets) const override
      {
        const Discretisation<dim> &disc = bcs.disc;
        const double               f    = bcs.curve_value(e, t);
        if (f == 0.)
          return;
        const unsigned int c = dim + 1 + bcs.solute_index(e.component);
        if (!disc.solid_ids.empty() && e.boundary_id == bcs.context.interface_id)
          {
            // On the mixture/solid interface: the mixture side's face dofs of the solute.
            std::vector<dealii::types::global_dof_index> fdofs;
            for (const auto &cell : disc.dof_handler.active_cell_iterators())
              if (!cell->is_artificial() && !disc.is_solid(cell))
                for (const auto face : cell->face_indices())
                  if (!cell->at_boundary(face) &&
                      disc.solid_ids.count(cell->neighbor(face)->material_id()))
                    {
                      const auto &cfe = cell->get_fe();
                      fdofs.resize(cfe.n_dofs_per_face());
                      cell->face(face)->get_dof_indices(fdofs, cell->active_fe_index());
                      for (unsigned int i = 0; i < fdofs.size(); ++i)
                        if (cfe.face_system_to_component_index(i).first == c)
                          targets[fdofs[i]] = e.value * f;
                    }
            return;
          }
        dealii::ComponentMask mask(disc.n_components, false);
        mask.set(c, true);
        for (const auto dof : bcs.boundary_dofs(e.boundary_id, mask))
          targets[dof] = e.value * f;
      }
    };
  } // namespace

  namespace boundary_conditions
  {
    BoundaryConditionType
    concentration()
    {
      return {"Concentration",
              "Prescribed concentration 'id solute value [curve]; ...' [nmol/mm^3]; a curve "
              "that is 0 switches it off (no flux then). Unlisted boundaries: no solute flux.",
              BoundaryComponent::solute,
              true,
              &create_2d<Concentration>,
              &create_3d<Concentration>};
    }
  } // namespace boundary_conditions
} // namespace thrombosim
