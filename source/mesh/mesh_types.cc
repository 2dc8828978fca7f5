/**
 * @file
 * The registry of mesh types (mesh/mesh_type.h). A type is one file under types/ that defines
 * its MeshType function, and one line below.
 */

#include <thrombosim/base/exceptions.h>
#include <thrombosim/mesh/mesh_type.h>

#include <stdexcept>

namespace thrombosim::mesh
{
  namespace generators
  {
// The registration lines: the type's function (types/<file>.cc). The first is the default;
// a type with a subsection of its own (vessel) comes after those without, so that the Mesh
// section's parameters stay together in the reference listing.
#define THROMBOSIM_MESH_TYPES(TYPE) \
  TYPE(box)                         \
  TYPE(annulus)                     \
  TYPE(quarter_annulus)             \
  TYPE(quarter_cylinder)            \
  TYPE(gmsh)                        \
  TYPE(vessel)

#define THROMBOSIM_DECLARE_TYPE(function) MeshType function();
    THROMBOSIM_MESH_TYPES(THROMBOSIM_DECLARE_TYPE)
#undef THROMBOSIM_DECLARE_TYPE

    std::vector<MeshType> &
    registry()
    {
      static std::vector<MeshType> list{
#define THROMBOSIM_ADD_TYPE(function) function(),
        THROMBOSIM_MESH_TYPES(THROMBOSIM_ADD_TYPE)
#undef THROMBOSIM_ADD_TYPE
      };
      return list;
    }
  } // namespace generators

  const std::vector<MeshType> &
  mesh_types()
  {
    return generators::registry();
  }

  void
  add_mesh_type(const MeshType &type)
  {
    for (const MeshType &t : generators::registry())
      if (t.name == type.name)
        throw std::logic_error("mesh type '" + type.name + "' is registered twice");
    generators::registry().push_back(type);
  }

  const MeshType &
  mesh_type(const std::string &name)
  {
    for (const MeshType &t : generators::registry())
      if (t.name == name)
        return t;
    // The Selection pattern of Mesh/Type lets only the registered names through.
    throw InputError("Mesh/Type: '" + name + "' is not a mesh type");
  }
} // namespace thrombosim::mesh
