#pragma once

/**
 * @file
 * The mesh types a parameter file can name (Mesh/Type): each type is one file under
 * source/mesh/types/ that writes its parameters once (parameters(), the visitor of
 * base/parameter_visitor.h: the member initialiser is the default), its coarse mesh (build),
 * the cells it will make before making them (coarse_cells, for the size check), the boundary
 * ids it sets and its help text; the registry (mesh_types(), source/mesh/mesh_types.cc) has
 * one line per type. problems/meshes.h builds the selected type and applies what every type
 * shares (distortion, region boxes, refinement, the size check).
 */

#include <deal.II/grid/tria.h>

#include <functional>
#include <memory>
#include <set>
#include <string>
#include <vector>

namespace thrombosim
{
  class ParameterVisitor;
}

namespace thrombosim::mesh
{
  /** One mesh of a type, with that type's parameters. */
  class Generator
  {
  public:
    virtual ~Generator() = default;

    /**
     * Declares (or reads) the parameters only this type uses, in the Mesh section: each
     * default the member's initial value. Parameters several types use (Outer radius) are
     * visited by each and declared once.
     */
    virtual void
    parameters(ParameterVisitor &visitor) = 0;

    /** After reading: turns the text parameters into values (InputError naming them). */
    virtual void
    read_done()
    {}

    /** Refuses (InputError) what does not fit the geometry (@p axisymmetric: r-z, dim 2). */
    virtual void
    check(const bool /*axisymmetric*/) const
    {}

    /**
     * The coarse cells build() will make in @p dim dimensions, for the size check before
     * building; 0 if not known before building (a file): the check then counts the built
     * mesh.
     */
    virtual double
    coarse_cells(const unsigned int dim) const = 0;

    /**
     * The boundary ids of the built mesh in @p dim dimensions, exactly (make_mesh refuses a
     * generator whose mesh has others); empty if they come from the input (a file).
     */
    virtual std::set<unsigned int>
    boundary_ids(const unsigned int dim) const = 0;

    /**
     * The coarse mesh, with material ids (0 where the type has no regions) and boundary ids.
     * Throws InputError on a bad parameter or input file.
     */
    virtual void
    build(dealii::Triangulation<2> &coarse) const = 0;
    virtual void
    build(dealii::Triangulation<3> &coarse) const = 0;

    /**
     * True if the mesh has a thrombus section at the mid-plane z = 0 whose axial tangent
     * modulus amounts.csv reports (axial_modulus_midplane, io/reports.h).
     */
    virtual bool
    midplane_section() const
    {
      return false;
    }

    /** The manifolds of the mesh @p tria to be refined (a copy of the coarse one). */
    virtual void
    attach_manifolds(dealii::Triangulation<2> &tria) const = 0;
    virtual void
    attach_manifolds(dealii::Triangulation<3> &tria) const = 0;
  };

  /**
   * The two overloads of build() and attach_manifolds() from one template each,
   * Type::make<dim> and Type::manifolds<dim> (none unless the type defines it).
   */
  template <typename Type>
  class GeneratorFor : public Generator
  {
  public:
    template <int dim>
    void
    manifolds(dealii::Triangulation<dim> &) const
    {}

    void
    attach_manifolds(dealii::Triangulation<2> &tria) const final
    {
      static_cast<const Type &>(*this).template manifolds<2>(tria);
    }
    void
    attach_manifolds(dealii::Triangulation<3> &tria) const final
    {
      static_cast<const Type &>(*this).template manifolds<3>(tria);
    }

    void
    build(dealii::Triangulation<2> &coarse) const final
    {
      static_cast<const Type &>(*this).template make<2>(coarse);
    }
    void
    build(dealii::Triangulation<3> &coarse) const final
    {
      static_cast<const Type &>(*this).template make<3>(coarse);
    }
  };

  /** A mesh type a parameter file can name. */
  struct MeshType
  {
    /** Its value of Mesh/Type. */
    std::string name;
    /** What it is and its boundary (and material) ids, for Mesh/Type's help. */
    std::string help;
    /** A generator holding the type's parameters at their defaults. */
    std::function<std::unique_ptr<Generator>()> create;
  };

  /** The mesh types (Mesh/Type), the default first. */
  const std::vector<MeshType> &
  mesh_types();

  /**
   * Adds @p type to mesh_types() (a test's dummy type; declare the parameters afterwards).
   * Throws std::logic_error if its name is taken.
   */
  void
  add_mesh_type(const MeshType &type);

  /** The type named @p name; InputError naming Mesh/Type if there is none. */
  const MeshType &
  mesh_type(const std::string &name);
} // namespace thrombosim::mesh
