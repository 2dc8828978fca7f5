// Requirement (issue 26): a new mesh type is one file plus its registration line, and every
// check applies to it without another list. A dummy type registered here only (a cube of
// Cells^3 cells of edge 2, every boundary face id 7) is selectable by Mesh/Type, declares its
// own parameters, is built, its coarse-cell estimate feeds the size check, a boundary
// condition on an id it does not set is refused, and a type that declares ids its mesh lacks
// is refused. The built-in types are checked for the ids they declare.

#include <deal.II/grid/grid_generator.h>

#include <thrombosim/base/exceptions.h>
#include <thrombosim/base/parameter_visitor.h>
#include <thrombosim/mesh/mesh_type.h>
#include <thrombosim/thrombosim.h>

#include "../test_support.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>

using namespace thrombosim;
using namespace thrombosim::testing;

namespace
{
  /** How often a dummy mesh was built (the size check must refuse before building). */
  unsigned int dummy_builds = 0;

  class DummyCube final : public mesh::GeneratorFor<DummyCube>
  {
  public:
    explicit DummyCube(const std::set<unsigned int> &declared)
      : declared(declared)
    {}

    void
    parameters(ParameterVisitor &v) override
    {
      v.enter("Dummy cube");
      v.integer("Cells", cells, 1, 100, "Cells per edge.");
      v.real("Estimate", estimate, 0., 1e300, "Coarse cells claimed before building (0: own).");
      v.leave();
    }

    double
    coarse_cells(const unsigned int dim) const override
    {
      return estimate > 0. ? estimate : std::pow(double(cells), double(dim));
    }

    std::set<unsigned int>
    boundary_ids(const unsigned int) const override
    {
      return declared;
    }

    template <int dim>
    void
    make(dealii::Triangulation<dim> &coarse) const
    {
      ++dummy_builds;
      dealii::GridGenerator::subdivided_hyper_cube(coarse, cells, 0., 2.);
      for (const auto &cell : coarse.active_cell_iterators())
        for (const auto f : cell->face_indices())
          if (cell->face(f)->at_boundary())
            cell->face(f)->set_boundary_id(7);
    }

  private:
    std::set<unsigned int> declared;
    unsigned int           cells    = 2;
    double                 estimate = 0.;
  };

  /** Registers "dummy cube" (honest ids) and "dummy liar" (declares 8 too), once. */
  void
  register_dummies()
  {
    static const bool done = [] {
      mesh::add_mesh_type({"dummy cube", "dummy cube (a test's): 7 every face.", [] {
                             return std::make_unique<DummyCube>(std::set<unsigned int>{7});
                           }});
      mesh::add_mesh_type({"dummy liar", "", [] {
                             return std::make_unique<DummyCube>(std::set<unsigned int>{7, 8});
                           }});
      return true;
    }();
    (void)done;
  }

  RunSummary
  check_text(const std::string &text)
  {
    RunOptions o = quiet_options(text, true);
    o.check_only = true;
    return run(o);
  }

  std::string
  input_error(const std::string &text)
  {
    try
      {
        check_text(text);
      }
    catch (const InputError &e)
      {
        return e.what();
      }
    return "";
  }

  const std::string dummy = "subsection Mesh\n  set Type = dummy cube\nend\n";
} // namespace

TEST(MeshRegistry, DummyTypeIsSelectableAndBuilt)
{
  register_dummies();
  const std::string reference = parameter_reference(false);
  EXPECT_NE(reference.find("dummy cube"), std::string::npos);
  EXPECT_NE(reference.find("dummy cube (a test's): 7 every face."), std::string::npos);
  EXPECT_NE(reference.find("subsection Mesh/Dummy cube"), std::string::npos) << reference;
  dummy_builds             = 0;
  const RunSummary summary = check_text(
    "subsection Mesh\n  set Type = dummy cube\n  subsection Dummy cube\n    set Cells = 3\n  "
    "end\nend\n");
  EXPECT_EQ(dummy_builds, 1u);
  EXPECT_EQ(summary.n_cells, 27u);
  EXPECT_NEAR(summary.reference_volume, 8., 1e-12); // the cube [0, 2]^3
}

TEST(MeshRegistry, DummyEstimateFeedsTheSizeCheck)
{
  register_dummies();
  dummy_builds = 0;
  // 1e12 claimed coarse cells (the built mesh would be 8): refused before building.
  const std::string e = input_error(
    "subsection Mesh\n  set Type = dummy cube\n  subsection Dummy cube\n    set Estimate = "
    "1e12\n  end\nend\n");
  EXPECT_NE(e.find("Mesh: about 1e+12 cells"), std::string::npos) << e;
  EXPECT_EQ(dummy_builds, 0u);
  // The same claim with Check size = false is built.
  check_text("subsection Mesh\n  set Type = dummy cube\n  set Check size = false\n  subsection "
             "Dummy cube\n    set Estimate = 1e12\n  end\nend\n");
  EXPECT_EQ(dummy_builds, 1u);
}

TEST(MeshRegistry, BoundaryIdTheDummyDoesNotSetIsRefused)
{
  register_dummies();
  const std::string e =
    input_error(dummy + "subsection Boundary conditions\n  set Displacement = 0 x 0\nend\n");
  EXPECT_NE(e.find("Boundary conditions/Displacement: entry '0 x 0': the mesh has no boundary "
                   "id 0 (ids present: 7)"),
            std::string::npos)
    << e;
  EXPECT_EQ(input_error(dummy + "subsection Boundary conditions\n  set Displacement = 7 x 0; 7 y "
                                "0; 7 z 0\nend\n"),
            "");
}

TEST(MeshRegistry, TypeDeclaringIdsItsMeshLacksIsRefused)
{
  register_dummies();
  try
    {
      check_text("subsection Mesh\n  set Type = dummy liar\nend\n");
      FAIL() << "a type whose mesh lacks a declared boundary id was accepted";
    }
  catch (const std::logic_error &e)
    {
      EXPECT_NE(std::string(e.what()).find("Mesh/Type = dummy liar: the mesh has the boundary "
                                           "ids 7, not those its type declares"),
                std::string::npos)
        << e.what();
    }
}

// Every built-in type (but gmsh, whose ids are the file's) builds exactly the ids it declares,
// in each geometry it supports: make_mesh refuses it otherwise (std::logic_error).
TEST(MeshRegistry, BuiltInTypesSetTheIdsTheyDeclare)
{
  const std::string axisymmetric = "subsection Problem\n  set Geometry = axisymmetric\nend\n";
  const std::string radial       = "  set Inner radius = 0.5\n";
  for (const std::string &c :
       {std::string("subsection Mesh\n  set Type = box\nend\n"),
        axisymmetric + "subsection Mesh\n  set Type = box\n  set Box size = 1, 1\n  set Box "
                       "subdivisions = 1, 2\nend\n",
        axisymmetric + "subsection Mesh\n  set Type = annulus\n" + radial + "end\n",
        "subsection Mesh\n  set Type = quarter annulus\n" + radial + "end\n",
        std::string("subsection Mesh\n  set Type = quarter cylinder\nend\n"),
        axisymmetric + "subsection Mesh\n  set Type = vessel\nend\n",
        std::string("subsection Mesh\n  set Type = vessel\nend\n")})
    EXPECT_GT(check_text(c).n_cells, 0u) << c;
}
