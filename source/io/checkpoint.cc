/**
 * @file
 * Checkpoints of a run (io/checkpoint.h).
 */

#include <deal.II/base/mpi.h>
#include <deal.II/base/utilities.h>

#include <thrombosim/base/exceptions.h>
#include <thrombosim/base/interruption.h>
#include <thrombosim/io/checkpoint.h>
#include <thrombosim/io/checkpoint_policy.h>
#include <thrombosim/io/collective.h>
#include <thrombosim/io/parameters.h>

#include "checkpoint_internal.h"

#include <algorithm>
#include <boost/archive/binary_iarchive.hpp>
#include <boost/archive/binary_oarchive.hpp>
#include <boost/serialization/array.hpp>
#include <boost/serialization/string.hpp>
#include <boost/serialization/utility.hpp>
#include <boost/serialization/vector.hpp>
#include <cerrno>
#include <cstdint>
#include <cstring>
#include <fcntl.h>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <unistd.h>

#ifndef THROMBOSIM_VERSION
#  define THROMBOSIM_VERSION "unknown"
#endif

// Non-intrusive serialisation of the state's plain structs (boost::serialization), in the
// namespaces of the types so that argument-dependent lookup finds them.
namespace thrombosim
{
  template <class Archive>
  void
  serialize(Archive &ar, thrombosim::Table &t, const unsigned int)
  {
    ar &t.columns &t.rows;
  }

  template <class Archive>
  void
  serialize(Archive &ar, thrombosim::NewtonHistory &h, const unsigned int)
  {
    ar &h.time &h.residual &h.update;
  }

  template <class Archive>
  void
  serialize(Archive &ar, thrombosim::TimeStepper::State &s, const unsigned int)
  {
    ar &s.t &s.dt &s.landed_on_must_point &s.last_taken;
  }

  template <class Archive>
  void
  serialize(Archive &ar, thrombosim::TimeIntegrator::State &s, const unsigned int)
  {
    ar &s.steps &s.dt_1 &s.dt_2;
  }

  template <class Archive>
  void
  serialize(Archive &ar, thrombosim::NewtonSolver::Scales &s, const unsigned int)
  {
    ar &s.solution_scale &s.residual_run;
  }

  template <class Archive>
  void
  serialize(Archive &ar, thrombosim::RunState &s, const unsigned int)
  {
    ar &s.loop.step &s.loop.cuts &s.loop.next_stage &s.loop.stage_start &s.loop.stepper &s.newton;
    ar &s.summary.steps &s.summary.failed_steps &s.summary.newton_iterations;
    ar &s.summary.redone_steps &s.summary.error_estimate &s.integrator &s.trajectory;
    ar &s.summary.probes &s.summary.boundaries &s.summary.amounts &s.summary.newton;
    ar &s.summary.direction_tables &s.summary.max_generations &s.summary.history_bytes_per_point;
    ar                                                        &s.pvd_records;
  }

} // namespace thrombosim

namespace thrombosim::materials
{
  template <class Archive>
  void
  serialize(Archive &ar, thrombosim::materials::Generation &g, const unsigned int)
  {
    ar &g.mass &g.IV;
  }

  template <class Archive>
  void
  serialize(Archive &ar, thrombosim::materials::FibreFamilyHistory &h, const unsigned int)
  {
    ar &h.generations &h.rho;
  }

  template <class Archive>
  void
  serialize(Archive &ar, thrombosim::materials::ReactiveFibreHistory &h, const unsigned int)
  {
    ar &h.fibrin &h.collagen &h.phi_s &h.fibrin_rate &h.collagen_rate;
  }

  template <class Archive>
  void
  serialize(Archive &ar, thrombosim::materials::ReactiveFibreTrial &t, const unsigned int)
  {
    ar &t.IV &t.fibrin_factor &t.collagen_deposited &t.rho_f &t.rho_c &t.fibrin_rate &t
      .collagen_rate &t.phi_s &t.valid;
  }
} // namespace thrombosim::materials

namespace thrombosim
{
  using namespace dealii;

  namespace
  {
    /** Raised when the layout of the payload changes; older checkpoints are then refused. */
    constexpr unsigned int format_version = 3; // 2: the rate coefficients at t_n; 3: BDF2's history
    using checkpoint_internal::is_own_checkpoint;
    using checkpoint_internal::magic;

    std::uint64_t
    fnv1a(const std::string &s, std::uint64_t h = 1469598103934665603ull)
    {
      for (const char c : s)
        {
          h ^= static_cast<unsigned char>(c);
          h *= 1099511628211ull;
        }
      return h;
    }

    std::string
    hex(const std::uint64_t v)
    {
      std::ostringstream s;
      s << std::hex << std::setw(16) << std::setfill('0') << v;
      return s.str();
    }

    /** The parameter text without its Checkpoint section (which a restart may change). */
    std::string
    parameters_fingerprint(const std::string &prm_text)
    {
      std::istringstream in(prm_text);
      std::string        line, kept;
      int                depth = 0, skip_depth = -1;
      while (std::getline(in, line))
        {
          const auto        first = line.find_first_not_of(" \t");
          const std::string t     = first == std::string::npos ? "" : line.substr(first);
          if (t.rfind("subsection ", 0) == 0)
            {
              if (skip_depth < 0 && t == "subsection Checkpoint")
                skip_depth = depth;
              ++depth;
            }
          else if (t == "end")
            {
              --depth;
              if (skip_depth == depth)
                {
                  skip_depth = -1;
                  continue;
                }
            }
          if (skip_depth < 0)
            kept += t + '\n';
        }
      return hex(fnv1a(kept));
    }

    /** What must match between the writing and the restarted run. */
    struct Header
    {
      unsigned int  format = format_version;
      std::string   program_version;
      std::string   parameters;
      unsigned int  n_ranks = 0, rank = 0;
      std::uint64_t n_cells = 0, n_dofs = 0;
      std::uint64_t cells = 0, dofs = 0; // hashes of this rank's cell ids and owned dofs

      template <class Archive>
      void
      serialize(Archive &ar, const unsigned int)
      {
        ar &format &program_version &parameters &n_ranks &rank &n_cells &n_dofs &cells &dofs;
      }
    };

    template <int dim>
    Header
    current_header(const Discretisation<dim> &disc, const std::string &fingerprint)
    {
      Header h;
      h.program_version = THROMBOSIM_VERSION;
      h.parameters      = fingerprint;
      h.n_ranks         = Utilities::MPI::n_mpi_processes(disc.mpi);
      h.rank            = Utilities::MPI::this_mpi_process(disc.mpi);
      h.n_cells         = disc.tria.n_global_active_cells();
      h.n_dofs          = disc.dof_handler.n_dofs();
      std::string ids;
      for (const auto &cell : disc.tria.active_cell_iterators())
        if (cell->is_locally_owned())
          ids += cell->id().to_string() + ';';
      h.cells = fnv1a(ids);
      std::ostringstream owned;
      disc.owned.print(owned); // its intervals
      h.dofs = fnv1a(owned.str());
      return h;
    }

    std::string
    step_name(const unsigned int step)
    {
      std::ostringstream s;
      s << "step-" << std::setw(8) << std::setfill('0') << step;
      return s.str();
    }

    std::string
    rank_file(const std::string &folder, const unsigned int rank)
    {
      return folder + "/rank-" + Utilities::int_to_string(rank, 4) + ".ckpt";
    }

    void
    sync_path(const std::string &path)
    {
      const int fd = ::open(path.c_str(), O_RDONLY);
      if (fd >= 0)
        {
          ::fsync(fd);
          ::close(fd);
        }
    }

    /** Writes @p content to @p path, fsync'ed; the fault site "checkpoint" lies halfway. */
    void
    write_synced(const std::string &path, const std::string &content)
    {
      const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      if (fd < 0)
        throw InputError("Checkpoint: cannot write '" + path + "': " + std::strerror(errno));
      std::size_t       done        = 0;
      const std::size_t half        = content.size() / 2;
      bool              half_passed = false;
      while (done < content.size())
        {
          const std::size_t chunk = half_passed ? content.size() - done : half - done;
          const ssize_t     n     = chunk == 0 ? 0 : ::write(fd, content.data() + done, chunk);
          if (chunk != 0 && n < 0 && errno == EINTR)
            continue;
          if (chunk != 0 && n <= 0)
            {
              const std::string why = std::strerror(errno);
              ::close(fd);
              throw InputError("Checkpoint: cannot write '" + path + "': " + why);
            }
          done += chunk == 0 ? 0 : static_cast<std::size_t>(n);
          if (!half_passed && done >= half)
            {
              half_passed = true;
              fault_site("checkpoint");
            }
        }
      if (::fsync(fd) != 0 || ::close(fd) != 0)
        throw InputError("Checkpoint: cannot write '" + path + "': " + std::strerror(errno));
    }

    /** The payload of a rank file, or the reason why it is not valid. */
    bool
    read_payload(const std::string &path, std::string &payload, std::string &why)
    {
      std::ifstream in(path, std::ios::binary);
      if (!in)
        {
          why = "cannot read '" + path + "'";
          return false;
        }
      std::string first, sizes;
      std::getline(in, first);
      std::getline(in, sizes);
      if (first.rfind(magic, 0) != 0)
        {
          why = "'" + path + "' is not a thrombosim checkpoint";
          return false;
        }
      std::istringstream ss(sizes);
      std::uint64_t      size = 0;
      std::string        sum;
      ss >> size >> sum;
      std::ostringstream rest;
      rest << in.rdbuf();
      payload = rest.str();
      if (!ss || payload.size() != size)
        {
          why = "'" + path + "' is truncated (" + std::to_string(payload.size()) + " of " +
                std::to_string(size) + " bytes)";
          return false;
        }
      if (hex(fnv1a(payload)) != sum)
        {
          why = "'" + path + "' fails its checksum";
          return false;
        }
      return true;
    }
  } // namespace



  template <int dim>
  Checkpoints<dim>::Checkpoints(const Discretisation<dim> &disc,
                                MixtureAssembler<dim>     &assembler,
                                const Parameters          &par,
                                const std::string         &prm_text)
    : disc(disc)
    , assembler(assembler)
    , par(par)
    , fingerprint(parameters_fingerprint(prm_text))
  {}



  template <int dim>
  void
  Checkpoints<dim>::write(const std::string &run_dir, const RunState &state, const Vector &solution)
  {
    const std::string  base    = run_dir + "/checkpoints";
    const std::string  final   = base + "/" + step_name(state.loop.step);
    const std::string  partial = final + ".partial";
    const unsigned int rank    = Utilities::MPI::this_mpi_process(disc.mpi);
    write_collectively(disc.mpi, true, [&]() {
      std::error_code ec;
      std::filesystem::create_directories(base, ec);
      std::filesystem::remove_all(partial, ec);
      if (!std::filesystem::create_directory(partial, ec))
        throw InputError("Checkpoint: cannot create '" + partial + "': " + ec.message());
    });
    write_collectively(disc.mpi, false, [&]() {
      std::ostringstream payload(std::ios::binary);
      {
        boost::archive::binary_oarchive ar(payload);
        Header                          h = current_header(disc, fingerprint);
        ar                             &h;
        RunState                        s = state;
        ar                             &s;
        std::vector<double>             values;
        values.reserve(disc.owned.n_elements());
        for (const auto i : disc.owned)
          values.push_back(solution[i]);
        ar                &values;
        const unsigned int nq = disc.quadrature[0].size();
        for (const auto &cell : disc.tria.active_cell_iterators())
          if (cell->is_locally_owned())
            for (unsigned int q = 0; q < nq; ++q)
              {
                physics::PointHistory &p = assembler.point_history(cell, q);
                ar &p.J_n &p.phi_s_n &p.phi_s &p.storage_n &p.storage_nm1;
                bool                                        fibres = p.fibres != nullptr;
                ar                                         &fibres;
                if (fibres)
                  ar &p.fibres->old &p.fibres->trial;
              }
      }
      const std::string  body = payload.str();
      std::ostringstream file;
      file << magic << " format " << format_version << " thrombosim " << THROMBOSIM_VERSION << '\n'
           << body.size() << ' ' << hex(fnv1a(body)) << '\n'
           << body;
      write_synced(rank_file(partial, rank), file.str());
    });
    write_collectively(disc.mpi, true, [&]() {
      sync_path(partial);
      // The same step again (a signal right after a regular checkpoint, or a restart past a
      // damaged one): the new one replaces it.
      std::error_code ec;
      std::filesystem::remove_all(final, ec);
      std::filesystem::rename(partial, final, ec);
      if (ec)
        throw InputError("Checkpoint: cannot rename '" + partial + "': " + ec.message());
      sync_path(base);
      // Keep the newest Checkpoint/Keep; leftovers of interrupted writes go too.
      const std::vector<std::string> all = list(run_dir);
      const CheckpointPolicy         policy(par.checkpoint);
      for (std::size_t i = 0; i < all.size(); ++i)
        if (!policy.keeps(i))
          std::filesystem::remove_all(all[i], ec);
      for (const auto &e : std::filesystem::directory_iterator(base, ec))
        if (e.path().extension() == ".partial" && is_own_checkpoint(e.path()))
          std::filesystem::remove_all(e.path(), ec);
    });
  }



  template <int dim>
  bool
  Checkpoints<dim>::read(const std::string        &run_dir,
                         const bool                force,
                         RunState                 &state,
                         Vector                   &solution,
                         std::vector<std::string> &messages)
  {
    const unsigned int       rank = Utilities::MPI::this_mpi_process(disc.mpi);
    std::vector<std::string> candidates;
    if (rank == 0)
      candidates = list(run_dir);
    candidates = Utilities::MPI::broadcast(disc.mpi, candidates, 0);
    if (candidates.empty())
      return false;
    const Header now = current_header(disc, fingerprint);
    try
      {
        for (const std::string &folder : candidates)
          {
            std::string payload, why;
            const bool  intact = read_payload(rank_file(folder, rank), payload, why);
            // Rank 0's file says how many ranks wrote the checkpoint: with another number the
            // other files are missing or extra, which is not damage.
            unsigned int written_by = 0;
            if (rank == 0 && intact)
              {
                std::istringstream              in(payload, std::ios::binary);
                boost::archive::binary_iarchive ar(in);
                Header                          h;
                ar                             &h;
                written_by = h.n_ranks;
              }
            written_by = Utilities::MPI::broadcast(disc.mpi, written_by, 0);
            if (written_by != 0 && written_by != now.n_ranks)
              throw InputError("--restart: the checkpoint " + folder + " was written by " +
                               std::to_string(written_by) + " rank(s); restart with mpirun -np " +
                               std::to_string(written_by));
            // The first damage on any rank decides for all of them.
            for (const std::string &w : Utilities::MPI::all_gather(disc.mpi, why))
              if (!w.empty())
                {
                  why = w;
                  break;
                }
            if (!why.empty())
              {
                messages.push_back("checkpoint " + folder + " is damaged: " + why +
                                   "; trying the one before it");
                continue;
              }
            std::istringstream              in(payload, std::ios::binary);
            boost::archive::binary_iarchive ar(in);
            Header                          h;
            ar                             &h;
            std::string                     problem;
            if (h.format != format_version)
              problem = "it has format " + std::to_string(h.format) + ", this program reads " +
                        std::to_string(format_version);
            else if (h.n_ranks != now.n_ranks)
              problem = "it was written by " + std::to_string(h.n_ranks) +
                        " rank(s); restart with mpirun -np " + std::to_string(h.n_ranks);
            else if (h.n_cells != now.n_cells || h.n_dofs != now.n_dofs || h.cells != now.cells ||
                     h.dofs != now.dofs)
              problem = "its mesh (" + std::to_string(h.n_cells) + " cells, " +
                        std::to_string(h.n_dofs) + " dofs) is not this run's (" +
                        std::to_string(now.n_cells) + " cells, " + std::to_string(now.n_dofs) +
                        " dofs) or is partitioned otherwise";
            for (const std::string &p : Utilities::MPI::all_gather(disc.mpi, problem))
              if (!p.empty())
                {
                  problem = p;
                  break;
                }
            if (!problem.empty())
              throw InputError("--restart: the checkpoint " + folder +
                               " cannot be used: " + problem);
            if (!force &&
                (h.parameters != now.parameters || h.program_version != now.program_version))
              throw InputError(
                "--restart: the checkpoint " + folder + " was written " +
                (h.parameters != now.parameters ?
                   std::string("with other parameters (the parameter file or a --set differs; "
                               "only the Checkpoint section may change)") :
                   "by thrombosim " + h.program_version + ", this is " + now.program_version) +
                "; add --force to continue from it anyway");
            ar                 &state;
            std::vector<double> values;
            ar                 &values;
            std::size_t         k = 0;
            for (const auto i : disc.owned)
              solution[i] = values.at(k++);
            solution.compress(VectorOperation::insert);
            const unsigned int nq = disc.quadrature[0].size();
            for (const auto &cell : disc.tria.active_cell_iterators())
              if (cell->is_locally_owned())
                for (unsigned int q = 0; q < nq; ++q)
                  {
                    physics::PointHistory &p = assembler.point_history(cell, q);
                    ar &p.J_n &p.phi_s_n &p.phi_s &p.storage_n &p.storage_nm1;
                    bool                                        fibres = false;
                    ar                                         &fibres;
                    if (fibres != (p.fibres != nullptr))
                      throw InputError("--restart: the checkpoint " + folder +
                                       " has other thrombus cells than this mesh");
                    if (fibres)
                      {
                        ar &p.fibres->old &p.fibres->trial;
                        // The cache is a pure function of its key and the history: start empty.
                        if (p.fibre_cache)
                          *p.fibre_cache = physics::FibreCache();
                      }
                  }
            messages.push_back("restarting from checkpoint " + folder + " (step " +
                               std::to_string(state.loop.step) +
                               ", t = " + std::to_string(state.loop.stepper.t) + " s)");
            return true;
          }
      }
    catch (const boost::archive::archive_exception &e)
      {
        // Only a checkpoint of another boost or format passes the checksum and fails here.
        throw InputError("--restart: a checkpoint in " + run_dir +
                         "/checkpoints cannot be read: " + e.what());
      }
    throw InputError("--restart: no valid checkpoint in " + run_dir +
                     "/checkpoints (every one is damaged, see above)");
  }



  template class Checkpoints<2>;
  template class Checkpoints<3>;
} // namespace thrombosim
