// The output-field registry (issue 26): a field registered from outside the library (a dummy,
// here in the test only) appears in the VTU's cell arrays and in the probes' columns with the
// values its evaluate computes, after the built-in ones and without a line anywhere else; a
// second field of a taken name, two fields writing a component alike and a field that writes
// another number of values than it names are refused with a message naming the field.

#include <thrombosim/io/output_field.h>

#include "../test_support.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

using namespace thrombosim;
using namespace thrombosim::testing;

namespace
{
  /** Registers the dummy fields once per process. */
  void
  register_dummies()
  {
    static const bool done = [] {
      // 2 J + 1 at every point: its own number, not a copy of the built-in J column.
      OutputField twice_j;
      twice_j.name    = "test dummy";
      twice_j.targets = output_targets::both;
      twice_j.names   = [](const OutputContext &) {
        return std::vector<std::string>{"dummy_2J_plus_1"};
      };
      twice_j.evaluate = [](const FieldPoint &p, std::vector<double> &values) {
        values.push_back(2. * p.evaluation.J + 1.);
      };
      register_output_field(twice_j);
      // Only in a run with a solute named 'miscount': names one component, writes two.
      OutputField miscount;
      miscount.name    = "test miscount";
      miscount.targets = output_targets::probes;
      miscount.names   = [](const OutputContext &c) {
        return c.solutes == std::vector<std::string>{"miscount"} ?
                   std::vector<std::string>{"miscounted"} :
                   std::vector<std::string>{};
      };
      miscount.evaluate = [](const FieldPoint &, std::vector<double> &values) {
        values.assign(2, 0.);
      };
      register_output_field(miscount);
      // Only in a context with a solute named 'clash': a component the J field writes too.
      OutputField clash;
      clash.name    = "test clash";
      clash.targets = output_targets::cells;
      clash.names   = [](const OutputContext &c) {
        return c.solutes == std::vector<std::string>{"clash"} ? std::vector<std::string>{"J"} :
                                                                  std::vector<std::string>{};
      };
      clash.evaluate = [](const FieldPoint &, std::vector<double> &values) {
        values.push_back(0.);
      };
      register_output_field(clash);
      return true;
    }();
    (void)done;
  }

  /**
   * A drained unit cube (one cell) stretched by 1.25 along x, every face held in its normal
   * direction: at equilibrium F = diag(1.25, 1, 1) exactly, J = 1.25.
   */
  const char *stretched_cube = R"(
subsection Mesh
  set Type = box
  set Box size = 1, 1, 1
  set Box subdivisions = 1, 1, 1
end
subsection Time
  set End time = 1e6
  set Initial step = 1e5
  set Maximum step = 1e5
end
subsection Load curves
  set Curves = ramp: 0 0, 1e5 1
end
subsection Boundary conditions
  set Displacement = 0 x 0; 1 x 0.25 ramp; 2 y 0; 3 y 0; 4 z 0; 5 z 0
  set Fluid pressure = 1 0
end
subsection Output
  set Probes = c: 0.5 0.5 0.5
  set VTU every = 1
end
)";

  /** The names of the point arrays of @p pvtu and the range of @p array, by VTK's reader. */
  std::string
  read_vtu(const std::string &pvtu, const std::string &array)
  {
    const std::string out    = pvtu + ".txt";
    const std::string script = "import sys, vtk\n"
                               "r = vtk.vtkXMLPUnstructuredGridReader()\n"
                               "r.SetFileName(sys.argv[1]); r.Update()\n"
                               "pd = r.GetOutput().GetPointData()\n"
                               "print(' '.join(pd.GetArrayName(i) for i in "
                               "range(pd.GetNumberOfArrays())))\n"
                               "lo, hi = pd.GetArray(sys.argv[2]).GetRange()\n"
                               "print(repr(lo), repr(hi))\n";
    const std::string py     = pvtu + ".py";
    std::ofstream(py) << script;
    // Debian's python3-vtk9 is the system interpreter's, as tests/scripts/test_vtu.py uses.
    const std::string cmd =
      "/usr/bin/python3 " + py + " " + pvtu + " " + array + " > " + out + " 2>&1";
    EXPECT_EQ(std::system(cmd.c_str()), 0) << read_text(out);
    return read_text(out);
  }
} // namespace

// Requirement: a registered field's components are written after the built-in ones, in the
// VTU's cell arrays (read back by VTK's reader, as a user's ParaView does) and in each probe's
// columns, with the values its evaluate computes: here 2 J + 1 = 3.5 on a homogeneous stretch
// of 1.25 (the consolidation is over after ten steps of 100 times its time, so the stretch
// is homogeneous to the Newton tolerance: 1e-9; the VTU holds floats: 1e-6).
TEST(OutputFields, RegisteredFieldAppearsInVtuAndProbes)
{
  register_dummies();
  const std::filesystem::path d = scratch_directory("output-fields");
  RunOptions                  o = quiet_options(stretched_cube, true);
  o.output_directory            = d.string();
  const RunSummary s            = run(o);

  const std::vector<std::string> columns = {
    "time", "c_ux", "c_uy", "c_uz", "c_p", "c_J", "c_dummy_2J_plus_1"};
  EXPECT_EQ(s.probes.columns, columns);
  const std::size_t last = s.probes.rows.size() - 1;
  EXPECT_NEAR(s.probes.at(last, "time"), 1e6, 1e-6);
  EXPECT_NEAR(s.probes.at(last, "c_J"), 1.25, 1e-9);
  EXPECT_NEAR(s.probes.at(last, "c_dummy_2J_plus_1"), 3.5, 1e-9);

  // The last output step's record, as a user opens it.
  std::string last_pvtu;
  for (const auto &f : std::filesystem::directory_iterator(d))
    if (f.path().extension() == ".pvtu" && f.path().string() > last_pvtu)
      last_pvtu = f.path().string();
  ASSERT_FALSE(last_pvtu.empty());
  const std::string vtu = read_vtu(last_pvtu, "dummy_2J_plus_1");
  std::cout << vtu;
  std::istringstream in(vtu);
  std::string        names;
  std::getline(in, names);
  EXPECT_NE(names.find("J p sigma_xx"), std::string::npos) << names;
  EXPECT_NE(names.find("w_z dummy_2J_plus_1 region rank"), std::string::npos) << names;
  double lo = 0., hi = 0.;
  in >> lo >> hi;
  EXPECT_NEAR(lo, 3.5, 1e-6);
  EXPECT_NEAR(hi, 3.5, 1e-6);
}

// Requirement: a second field of a taken name is refused, naming it.
TEST(OutputFields, TakenNameIsRefused)
{
  register_dummies();
  OutputField again = output_fields().front();
  try
    {
      register_output_field(again);
      FAIL() << "a second '" << again.name << "' was accepted";
    }
  catch (const std::logic_error &e)
    {
      EXPECT_EQ(std::string(e.what()), "output field '" + again.name + "' is registered twice");
    }
}

// Requirement: two fields that name a component alike are refused when a run sets them up,
// naming the field and the component, rather than writing two arrays of one name.
TEST(OutputFields, ClashingComponentIsRefused)
{
  register_dummies();
  OutputContext c;
  c.solutes = {"clash"};
  try
    {
      OutputFieldSet set(c, output_targets::cells);
      FAIL() << "two components 'J' were accepted";
    }
  catch (const std::logic_error &e)
    {
      EXPECT_EQ(std::string(e.what()),
                "output field 'test clash': component 'J' is already written by another "
                "field");
    }
}

// Requirement: a field that writes another number of values than it has components stops the
// run with a message naming the field and both numbers, rather than shifting the columns.
TEST(OutputFields, WrongNumberOfValuesIsRefused)
{
  register_dummies();
  const std::string text = std::string(stretched_cube) + R"(
subsection Solutes
  set Names = miscount
  subsection miscount
    set d0 = 1e-3
  end
end
)";
  try
    {
      run_text(text, {"Time/End time=1e5"});
      FAIL() << "a field writing 2 values for 1 component was accepted";
    }
  catch (const std::logic_error &e)
    {
      EXPECT_EQ(std::string(e.what()),
                "output field 'test miscount' wrote 2 values for its 1 components");
    }
}
