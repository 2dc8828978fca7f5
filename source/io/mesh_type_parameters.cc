/**
 * @file
 * The Mesh/Type selection and each mesh type's parameters, from the registry
 * (mesh/mesh_type.h) through the visitors (parameters_internal.h).
 */

#include <deal.II/base/parameter_handler.h>

#include "parameters_internal.h"

#include <memory>
#include <string>

namespace thrombosim::parameters_internal
{
  void
  declare_mesh_type(dealii::ParameterHandler &prm)
  {
    std::string names, help = "Built-in generator or a Gmsh file.";
    for (const mesh::MeshType &type : mesh::mesh_types())
      {
        names += (names.empty() ? "" : "|") + type.name;
        if (!type.help.empty())
          help += " " + type.help;
      }
    // The default is the registry's first type: written there, once (by_owner).
    declare(
      prm, "Type", mesh::mesh_types().front().name, dealii::Patterns::Selection(names), help, true);
  }

  void
  declare_mesh_type_parameters(dealii::ParameterHandler &prm)
  {
    Declarer declarer(prm);
    for (const mesh::MeshType &type : mesh::mesh_types())
      type.create()->parameters(declarer);
  }

  std::shared_ptr<const mesh::Generator>
  read_mesh_type(dealii::ParameterHandler &prm)
  {
    const std::string                selected = prm.get("Type");
    std::unique_ptr<mesh::Generator> kept;
    Reader                           reader(prm);
    for (const mesh::MeshType &type : mesh::mesh_types())
      {
        std::unique_ptr<mesh::Generator> generator = type.create();
        generator->parameters(reader);
        generator->read_done();
        if (type.name == selected)
          kept = std::move(generator);
      }
    if (!kept)
      mesh::mesh_type(selected); // throws InputError naming Mesh/Type
    return kept;
  }
} // namespace thrombosim::parameters_internal
