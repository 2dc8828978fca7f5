/**
 * @file
 * The thrombosim command line:
 *   thrombosim run FILE.prm [-o DIR] [--set "Section/Name=value" ...]
 *                  [--restart DIR | --resume] [--force]
 *   thrombosim check FILE.prm [--set ...]
 *   thrombosim point FILE.prm [-o DIR] [--set ...]
 *   thrombosim fit FILE.prm [-o DIR] [--set "Fit/Name=value" ...] [--synthesise [--noise X]
 *                  [--seed N]] | thrombosim fit --parameters [--markdown]
 *   thrombosim parameters [--markdown | --owners]
 *   thrombosim --help | -h | --version
 * run, check and point also take --threads N: the threads of each MPI rank's assembly
 * (default: the node's cores shared among its ranks; DEAL_II_NUM_THREADS caps it).
 */

#include <deal.II/base/config.h>
#include <deal.II/base/mpi.h>

#include <thrombosim/base/exceptions.h>
#include <thrombosim/base/text.h>
#include <thrombosim/io/fit_parameters.h>
#include <thrombosim/problems/fit.h>
#include <thrombosim/problems/material_point.h>
#include <thrombosim/thrombosim.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <signal.h>
#include <string>
#include <unistd.h>

namespace
{
  const char *usage = "usage:\n"
                      "  thrombosim run FILE.prm [-o DIR] [--set \"Section/Name=value\" ...]\n"
                      "                 [--restart DIR | --resume] [--force]\n"
                      "  thrombosim check FILE.prm [--set \"Section/Name=value\" ...]\n"
                      "  thrombosim point FILE.prm [-o DIR] [--set \"Section/Name=value\" ...]\n"
                      "  thrombosim fit FILE.prm [-o DIR] [--set \"Fit/Name=value\" ...]\n"
                      "                 [--synthesise [--noise X] [--seed N]]\n"
                      "  thrombosim fit --parameters [--markdown]\n"
                      "  thrombosim parameters [--markdown | --owners]\n"
                      "  thrombosim --help | -h | --version\n"
                      "run, check and point also take --threads N (threads per MPI rank; default:\n"
                      "the node's cores shared among its ranks).\n";

#ifndef THROMBOSIM_VERSION
#  define THROMBOSIM_VERSION "unknown"
#endif

  int
  fail(const std::string &what, const int code = 1)
  {
    // One line, whatever the message's origin (deal.II wraps its texts), and safe on a terminal:
    // a binary input's bytes are quoted, a long quoted value is cut (base/text.h).
    std::cerr << "thrombosim: error: " << thrombosim::printable_line(what) << std::endl;
    return code;
  }
  /**
   * The value of --threads in @p argv, before MPI starts (it fixes the threads per rank):
   * invalid_unsigned_int without the option (deal.II then shares the node's cores among the
   * ranks); @p error says what is wrong with a malformed one.
   */
  unsigned int
  requested_threads(const int argc, char **argv, std::string &error)
  {
    for (int i = 2; i < argc; ++i)
      if (std::strcmp(argv[i], "--threads") == 0)
        {
          const char *v   = i + 1 < argc ? argv[i + 1] : "";
          char       *end = nullptr;
          const long  n   = std::strtol(v, &end, 10);
          if (*v == '\0' || *end != '\0' || n < 1 || n > 1024)
            {
              error =
                std::string("--threads needs a number of threads from 1 to 1024, not '") + v + "'";
              return 1;
            }
          return static_cast<unsigned int>(n);
        }
    return dealii::numbers::invalid_unsigned_int;
  }
  /**
   * This process's rank as the MPI launcher tells it (before MPI starts), 0 without one: the
   * commands that need no MPI print on rank 0 only.
   */
  int
  launcher_rank()
  {
    for (const char *v : {"OMPI_COMM_WORLD_RANK", "PMIX_RANK", "PMI_RANK"})
      if (const char *r = std::getenv(v))
        return std::atoi(r);
    return 0;
  }

  /**
   * Removes @p folder if it holds folders only (rmdir: a file anywhere inside keeps it and
   * its parents); true if it is gone.
   */
  bool
  remove_empty_folders(const std::filesystem::path &folder)
  {
    std::error_code ec;
    for (std::filesystem::directory_iterator d(folder, ec), end; !ec && d != end; d.increment(ec))
      if (d->symlink_status(ec).type() == std::filesystem::file_type::directory)
        remove_empty_folders(d->path());
    return ::rmdir(folder.c_str()) == 0;
  }

  /**
   * The session folders @p base/@p prefix PID of processes that no longer exist (killed
   * before MPI_Finalize could remove them) are removed when they hold only folders, as
   * OpenMPI leaves them.
   */
  void
  remove_stale_session_folders(const std::string &base, const std::string &prefix)
  {
    std::error_code ec;
    for (std::filesystem::directory_iterator d(base, ec), end; !ec && d != end; d.increment(ec))
      {
        const std::string name = d->path().filename().string();
        if (name.size() <= prefix.size() || name.compare(0, prefix.size(), prefix) != 0 ||
            name.find_first_not_of("0123456789", prefix.size()) != std::string::npos ||
            d->symlink_status(ec).type() != std::filesystem::file_type::directory)
          continue;
        const long pid = std::strtol(name.c_str() + prefix.size(), nullptr, 10);
        if (pid > 0 && pid < 1L << 30 && ::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH)
          remove_empty_folders(d->path());
      }
  }

  /**
   * Started without a launcher (mpirun, srun), the program is an MPI singleton, and
   * OpenMPI 4.1 forks a daemon (orted) for it at every start, a large part of a `check`. An
   * isolated singleton (MCA ess_singleton_isolated) needs none. But isolated singletons all
   * take the same job name, so the ones running at once would share one session folder,
   * TMPDIR/ompi.HOST.UID/jf.0/1/0, and remove it under each other (MPI_Init failed in 1
   * of 48 checks run 8 at a time): each gets its own, TMPDIR/ompi.HOST.UID.PID (MCA
   * orte_top_session_dir), which MPI_Finalize removes. The user's own settings of either win; under
   * a launcher nothing is set (doc/performance.md, Start-up).
   */
  void
  isolate_singleton()
  {
    for (const char *v : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE"})
      if (std::getenv(v) != nullptr)
        return;
    if (const char *isolated = std::getenv("OMPI_MCA_ess_singleton_isolated"))
      {
        // The user's choice; a daemon's session folders are unique already.
        if (std::strcmp(isolated, "1") != 0 && std::strcmp(isolated, "true") != 0)
          return;
      }
    else
      ::setenv("OMPI_MCA_ess_singleton_isolated", "1", 0);
    if (std::getenv("OMPI_MCA_orte_top_session_dir") != nullptr)
      return;
    // Where OpenMPI puts its own: orte_tmpdir_base, else TMPDIR, TEMP, TMP, /tmp.
    std::string base = "/tmp";
    for (const char *v : {"OMPI_MCA_orte_tmpdir_base", "TMPDIR", "TEMP", "TMP"})
      if (const char *b = std::getenv(v); b != nullptr && b[0] != '\0')
        {
          base = b;
          break;
        }
    char host[256] = {};
    if (::gethostname(host, sizeof(host) - 1) != 0 || host[0] == '\0')
      std::strcpy(host, "localhost");
    const std::string prefix = "ompi." + std::string(host) + "." + std::to_string(::getuid()) + ".";
    remove_stale_session_folders(base, prefix);
    ::setenv("OMPI_MCA_orte_top_session_dir",
             (base + "/" + prefix + std::to_string(::getpid())).c_str(),
             0);
  }

  /** The commands that need neither MPI nor the library: usage, version, the reference. */
  int
  without_mpi(const int argc, char **argv, bool &handled)
  {
    handled         = true;
    const bool root = launcher_rank() == 0;
    if (argc < 2)
      {
        if (root)
          std::cerr << usage;
        return 2;
      }
    const std::string command = argv[1];
    if (command == "--help" || command == "-h" || command == "help")
      {
        if (root)
          std::cout << usage;
        return 0;
      }
    if (command == "--version")
      {
        if (root)
          std::cout << "thrombosim " << THROMBOSIM_VERSION << " (deal.II "
                    << DEAL_II_PACKAGE_VERSION << ")" << std::endl;
        return 0;
      }
    if (command == "parameters")
      {
        try
          {
            bool md = false, owners = false;
            for (int i = 2; i < argc; ++i)
              if (std::strcmp(argv[i], "--markdown") == 0)
                md = true;
              else if (std::strcmp(argv[i], "--owners") == 0)
                owners = true;
              else
                throw thrombosim::InputError(std::string("parameters: unknown argument '") +
                                             argv[i] + "' (allowed: --markdown, --owners)");
            if (root)
              std::cout << (owners ? thrombosim::parameter_owners() :
                                     thrombosim::parameter_reference(md));
            return 0;
          }
        catch (const thrombosim::InputError &e)
          {
            return root ? fail(e.what(), 1) : 1;
          }
      }
    handled = false;
    return 0;
  }

  /**
   * thrombosim fit (problems/fit.h): the fit of FILE.prm's Fit section, or with --synthesise
   * the samples' Data files written from the true values (Fit/<parameter>/Value).
   */
  int
  fit_command(const int argc, char **argv, const bool root)
  {
    std::string              input, output;
    std::vector<std::string> overrides;
    bool                     synthesise = false, reference = false, markdown = false;
    double                   noise = 0.;
    unsigned int             seed  = 1;
    for (int i = 2; i < argc; ++i)
      {
        const std::string a    = argv[i];
        const auto        next = [&](const std::string &what) {
          if (i + 1 >= argc)
            throw thrombosim::InputError(a + " needs " + what);
          return std::string(argv[++i]);
        };
        if (a == "-o" || a == "--output")
          output = next("a directory (-o DIR)");
        else if (a == "--set")
          overrides.push_back(next("\"Fit/Name=value\""));
        else if (a == "--synthesise")
          synthesise = true;
        else if (a == "--noise" || a == "--seed")
          {
            const std::string         v = next("a number");
            const std::vector<double> x = thrombosim::parse_numbers(v, a);
            if (x.size() != 1 || !(x[0] >= 0.) ||
                (a == "--seed" && (x[0] != std::floor(x[0]) || x[0] > 4e9)))
              throw thrombosim::InputError(a + " '" + v + "': allowed is " +
                                           (a == "--seed" ? "an integer >= 0" : "a number >= 0"));
            if (a == "--noise")
              noise = x[0];
            else
              seed = static_cast<unsigned int>(x[0]);
          }
        else if (a == "--parameters")
          reference = true;
        else if (a == "--markdown")
          markdown = true;
        else if (!a.empty() && a[0] == '-')
          throw thrombosim::InputError("fit: unknown option '" + a + "'");
        else if (input.empty())
          input = a;
        else
          throw thrombosim::InputError("fit: more than one parameter file given");
      }
    if (reference)
      {
        if (root)
          std::cout << thrombosim::fit::reference(markdown);
        return 0;
      }
    if (input.empty())
      throw thrombosim::InputError("fit: no parameter file given");
    if (!output.empty())
      overrides.push_back("Fit/Output directory=" + output);
    const thrombosim::fit::Settings settings =
      thrombosim::fit::read_settings(input, false, overrides, synthesise);
    if (synthesise)
      {
        thrombosim::fit::write_curves(settings, thrombosim::fit::synthesise(settings, noise, seed));
        if (root)
          for (const auto &s : settings.samples)
            std::cout << "thrombosim fit: wrote " << s.data_file << std::endl;
        return 0;
      }
    const thrombosim::fit::Result r = thrombosim::fit::estimate(settings, !root);
    if (root)
      {
        thrombosim::fit::write_results(settings, r, settings.output_directory);
        std::cout << "thrombosim fit: " << r.termination << "\n  objective " << r.initial_objective
                  << " -> " << r.final_objective << " in " << r.iterations.size() << " iterations, "
                  << r.fe_runs << " FE runs (" << r.failed_runs << " failed), " << r.wall_seconds
                  << " s wall\n";
        for (std::size_t j = 0; j < r.estimated.size(); ++j)
          std::cout << "  " << thrombosim::fit::parameter_names()[r.estimated[j]] << " = "
                    << r.values[r.estimated[j]] << " +- " << r.sigma[j] << "\n";
        std::cout << "  results in " << settings.output_directory
                  << "/ (figure: scripts/fit-figure " << settings.output_directory << ")"
                  << std::endl;
        if (!r.converged)
          std::cout << "thrombosim fit: warning: the optimiser stopped before convergence"
                    << std::endl;
      }
    if (!r.covariance_ok)
      throw thrombosim::InputError(settings.file + ": " + r.covariance_message);
    if (!r.at_bound.empty())
      {
        std::string m = settings.file + ": ";
        for (const std::string &b : r.at_bound)
          m += b + "; ";
        throw thrombosim::InputError(m.substr(0, m.size() - 2));
      }
    return 0;
  }
} // namespace

int
main(int argc, char **argv)
{
  // Usage, version and the parameter reference start no MPI (a fraction of the start-up).
  bool      handled = false;
  const int code    = without_mpi(argc, argv, handled);
  if (handled)
    return code;
  isolate_singleton();
  std::string                              threads_error;
  const unsigned int                       threads = requested_threads(argc, argv, threads_error);
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, threads);
  const bool        root    = dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0;
  const std::string command = argv[1];
  try
    {
      if (command == "fit")
        return fit_command(argc, argv, root);
      if (command != "run" && command != "check" && command != "point")
        {
          if (root)
            std::cerr << "thrombosim: unknown command '" << thrombosim::printable_line(command)
                      << "'\n"
                      << usage;
          return 2;
        }
      thrombosim::RunOptions options;
      for (int i = 2; i < argc; ++i)
        {
          const std::string a = argv[i];
          if (a == "-o" || a == "--output")
            {
              if (i + 1 >= argc || argv[i + 1][0] == '\0' || argv[i + 1][0] == '-')
                throw thrombosim::InputError(a + " needs a directory (-o DIR)");
              options.output_directory = argv[++i];
            }
          else if (a == "--restart")
            {
              if (i + 1 >= argc || argv[i + 1][0] == '\0' || argv[i + 1][0] == '-')
                throw thrombosim::InputError("--restart needs the run's directory (--restart DIR)");
              options.restart_directory = argv[++i];
            }
          else if (a == "--resume")
            options.restart_if_any = true;
          else if (a == "--force")
            options.force_restart = true;
          else if (a == "--set")
            {
              if (i + 1 >= argc)
                throw thrombosim::InputError("--set needs \"Section/Name=value\"");
              const std::string o = argv[++i];
              // The library takes an empty Output/Directory as "write no files" (tests); on
              // the command line it would run and leave nothing behind.
              const auto eq = o.find('=');
              if (eq != std::string::npos &&
                  thrombosim::trim(o.substr(0, eq)) == "Output/Directory" &&
                  thrombosim::trim(o.substr(eq + 1)).empty())
                throw thrombosim::InputError(
                  "--set 'Output/Directory=': the output directory must not be empty");
              options.overrides.push_back(o);
            }
          else if (a == "--threads")
            {
              if (!threads_error.empty())
                throw thrombosim::InputError(threads_error);
              ++i; // read before MPI started
            }
          else if (!a.empty() && a[0] == '-')
            throw thrombosim::InputError("unknown option '" + a +
                                         "' (thrombosim without arguments prints the usage)");
          else if (options.input.empty())
            options.input = a;
          else
            throw thrombosim::InputError("more than one parameter file given ('" + options.input +
                                         "', '" + a + "')");
        }
      if (options.input.empty())
        throw thrombosim::InputError("no parameter file given (thrombosim without arguments "
                                     "prints the usage)");
      if (command == "point")
        {
          const thrombosim::PointSummary s = thrombosim::run_material_point(options);
          if (root)
            {
              const auto &t = s.point;
              const auto  n = t.rows.size() - 1;
              std::cout << "thrombosim point: " << s.steps << " steps to t = " << t.at(n, "time")
                        << " s, rho_f = " << t.at(n, "rho_f") << ", rho_c = " << t.at(n, "rho_c")
                        << " ug/mm^3, " << s.wall_seconds << " s wall" << std::endl;
            }
          return 0;
        }
      if ((!options.restart_directory.empty() || options.restart_if_any || options.force_restart) &&
          command != "run")
        throw thrombosim::InputError("--restart, --resume and --force belong to 'thrombosim run'");
      if (!options.restart_directory.empty() && options.restart_if_any)
        throw thrombosim::InputError("give either --restart DIR or --resume, not both");
      options.check_only             = command == "check";
      const thrombosim::RunSummary s = thrombosim::run(options);
      if (root && command == "check")
        std::cout << "thrombosim: " << options.input << " is valid" << std::endl;
      (void)s;
      return 0;
    }
  catch (const thrombosim::InputError &e)
    {
      return root ? fail(e.what(), 1) : 1;
    }
  catch (const thrombosim::Interrupted &e)
    {
      return root ? fail(e.what(), thrombosim::exit_interrupted) : thrombosim::exit_interrupted;
    }
  catch (const thrombosim::PhysicsError &e)
    {
      return root ? fail(std::string("the run stopped: ") + e.what(), 3) : 3;
    }
  catch (const std::exception &e)
    {
      return root ? fail(std::string("internal error: ") + e.what(), 4) : 4;
    }
}
