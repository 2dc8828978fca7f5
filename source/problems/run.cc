/**
 * @file
 * The library's entry points (thrombosim.h): run() and jacobian_error() read a parameter file
 * and hand it to a MixtureProblem of its dimension (problems/mixture_problem.h); the Jacobian
 * check needs only the mixture (problems/mixture_system.h).
 */

#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/timer.h>

#include <thrombosim/base/exceptions.h>
#include <thrombosim/problems/mixture_problem.h>
#include <thrombosim/problems/mixture_system.h>

#include <iostream>
#include <sstream>
#include <string>

namespace thrombosim
{
  using namespace dealii;

  namespace
  {
    /** The Jacobian check on the mixture alone: no run, no output. */
    template <int dim>
    double
    jacobian_error_of(const Parameters  &par,
                      const unsigned int steps,
                      const double       perturbation,
                      std::string       *report)
    {
      RunLog             log(false);
      RunSummary         summary;
      TimerOutput        phases(std::cout, TimerOutput::never, TimerOutput::wall_times);
      MixtureSystem<dim> system(par, log, summary, phases);
      system.setup();
      return system.jacobian_error(steps, perturbation, report);
    }

    std::string
    used_parameters(ParameterHandler &prm)
    {
      std::ostringstream s;
      prm.print_parameters(s, ParameterHandler::ShortPRM);
      return s.str();
    }
  } // namespace

  namespace
  {
    template <int dim>
    RunSummary
    run_problem(const Parameters &par, const RunOptions &options, const std::string &text)
    {
      MixtureProblem<dim> problem(par, options.quiet, text);
      problem.setup();
      if (options.check_only)
        return problem.setup_summary();
      if (!options.restart_directory.empty())
        problem.set_restart(options.restart_directory,
                            options.restart_if_any,
                            options.force_restart);
      return problem.run();
    }
  } // namespace

  RunSummary
  run(const RunOptions &options)
  {
    ParameterHandler prm;
    Parameters       par = read_parameters(prm, options.input, options.is_text, options.overrides);
    if (!options.output_directory.empty())
      par.output.directory = options.output_directory;
    else if (!options.restart_directory.empty())
      par.output.directory = options.restart_directory; // a restart continues its folder
    const std::string text = used_parameters(prm);
    // The checks against the mesh (boundary ids, regions, sizes) name the parameter; the
    // file they come from is named here.
    const std::string where = options.is_text ? std::string("parameter text") : options.input;
    // --resume: the run's own folder, if it holds a checkpoint.
    RunOptions o = options;
    if (o.restart_if_any && o.restart_directory.empty())
      o.restart_directory = par.output.directory;
    try
      {
        return par.axisymmetric ? run_problem<2>(par, o, text) : run_problem<3>(par, o, text);
      }
    catch (const InputError &e)
      {
        const std::string what = e.what();
        if (what.rfind(where, 0) == 0 || what.rfind("--restart", 0) == 0)
          throw;
        throw InputError(where + ": " + what);
      }
  }

  double
  jacobian_error(const RunOptions  &options,
                 const unsigned int steps,
                 const double       perturbation,
                 std::string       *report)
  {
    ParameterHandler prm;
    Parameters       par = read_parameters(prm, options.input, options.is_text, options.overrides);
    par.output.directory = "";
    return par.axisymmetric ? jacobian_error_of<2>(par, steps, perturbation, report) :
                              jacobian_error_of<3>(par, steps, perturbation, report);
  }
} // namespace thrombosim
