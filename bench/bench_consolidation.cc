// Benchmark: 3D Terzaghi consolidation at three mesh sizes. Prints dofs, steps, Newton
// iterations and seconds per step, and the ratios to the smallest mesh. Not a test.

#include <deal.II/base/mpi.h>

#include <thrombosim/thrombosim.h>

#include <cstdio>
#include <fstream>
#include <sstream>

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  const bool        root   = dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0;
  const std::string source = THROMBOSIM_SOURCE_DIR;
  std::ifstream     in(source + "/examples/terzaghi/terzaghi.prm");
  std::stringstream text;
  text << in.rdbuf();

  struct Size
  {
    const char *subdivisions;
  };
  const Size sizes[]       = {{"1, 1, 8"}, {"2, 2, 16"}, {"3, 3, 32"}};
  double     base_per_step = 0., base_dofs = 0.;
  if (root)
    std::printf("%-12s %8s %6s %8s %12s %10s %10s\n",
                "mesh",
                "dofs",
                "steps",
                "Newton",
                "s/step",
                "x dofs",
                "x s/step");
  for (const Size &s : sizes)
    {
      thrombosim::RunOptions o;
      o.input                        = text.str();
      o.is_text                      = true;
      o.quiet                        = true;
      o.overrides                    = {std::string("Mesh/Box subdivisions=") + s.subdivisions,
                                        "Time/End time=100",
                                        "Time/Initial step=10",
                                        "Time/Maximum step=10",
                                        "Time/Must points=",
                                        "Output/Directory=",
                                        "Output/Probes="};
      const thrombosim::RunSummary r = thrombosim::run(o);
      const double                 per_step = r.wall_seconds / r.steps;
      if (base_per_step == 0.)
        {
          base_per_step = per_step;
          base_dofs     = r.n_dofs;
        }
      if (root)
        std::printf("%-12s %8lu %6u %8u %12.4f %10.2f %10.2f\n",
                    s.subdivisions,
                    r.n_dofs,
                    r.steps,
                    r.newton_iterations,
                    per_step,
                    r.n_dofs / base_dofs,
                    per_step / base_per_step);
    }
  return 0;
}
