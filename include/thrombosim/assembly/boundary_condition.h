#pragma once

/**
 * @file
 * One kind of boundary condition (assembly/boundary_condition_settings.h has its type, the
 * registry and the entries): either Dirichlet targets for each of its entries, or a face term,
 * the residual and its exact Jacobian at a face quadrature point. The framework
 * (BoundaryConditions, MixtureAssembler::assemble_faces) sums the entries of a face kind per
 * boundary and slot (a direction, a solute or 0) into the load at time t and calls the term at
 * every quadrature point of the faces that carry a load of the kind.
 */

#include <deal.II/base/tensor.h>
#include <deal.II/base/types.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/vector.h>

#include <thrombosim/assembly/boundary_condition_settings.h>

#include <map>
#include <memory>
#include <vector>

namespace thrombosim
{
  template <int dim>
  class BoundaryConditions;

  /** What a face term sees at one face quadrature point. */
  template <int dim>
  struct FacePoint
  {
    const dealii::FEFaceValues<dim>           &fv;
    const unsigned int                         q;
    const std::vector<unsigned int>           &comp; ///< the component of each cell dof
    const double                               w;    ///< JxW times the axisymmetric weight
    const double                               dt;   ///< the time step
    const bool                                 axisymmetric;
    const dealii::Vector<double>              &values;    ///< the state's components here
    const std::vector<dealii::Tensor<1, dim>> &gradients; ///< and their gradients
    std::vector<double>                       &N_val;     ///< scratch, one value per cell dof
  };

  /** The load of a face kind on one boundary at time t: slot -> summed value. */
  using FaceLoad = std::map<unsigned int, double>;

  template <int dim>
  class BoundaryCondition
  {
  public:
    virtual ~BoundaryCondition() = default;

    /** Writes the Dirichlet targets of @p entry at time @p t (a face kind writes none). */
    virtual void
    dirichlet_targets(BoundaryConditions<dim> &,
                      const BoundaryEntry &,
                      const double,
                      std::map<dealii::types::global_dof_index, double> &) const
    {}

    /** True if the kind adds a face term (then face_term is called). */
    virtual bool
    has_face_term() const
    {
      return false;
    }

    /**
     * Adds the face term of @p load at point @p p: its residual, subtracted from @p rhs (which
     * holds -R), and with @p with_matrix its exact derivative dR/dstate to @p matrix.
     */
    virtual void
    face_term(const FaceLoad &,
              const FacePoint<dim> &,
              const bool,
              dealii::FullMatrix<double> &,
              dealii::Vector<double> &) const
    {}
  };

  /** The creators of a BoundaryConditionType for kind @p Kind (a class template on dim). */
  template <template <int> class Kind>
  std::unique_ptr<BoundaryCondition<2>>
  create_2d()
  {
    return std::make_unique<Kind<2>>();
  }
  template <template <int> class Kind>
  std::unique_ptr<BoundaryCondition<3>>
  create_3d()
  {
    return std::make_unique<Kind<3>>();
  }
} // namespace thrombosim
