#pragma once

/**
 * @file
 * Checkpoints of a run (doc/running.md): the complete state after a converged step, written
 * so that a restart continues bit for bit as the uninterrupted run would have.
 *
 * A checkpoint is a folder RUN/checkpoints/step-NNNNNNNN with one file per rank,
 * rank-RRRR.ckpt: a text line (format and program version), then the size and the FNV-1a
 * checksum of the payload, then the payload, a boost::serialization binary archive of
 * - the fingerprint: the parameters (without the Checkpoint section), the number of ranks,
 *   the mesh (global cell count, this rank's cell ids) and the dof partition;
 * - the time loop: step and cut counters, the stepper's state, the next stage, Newton's
 *   run-wide scales, the result tables so far and the solution.pvd records;
 * - this rank's owned entries of the solution vector;
 * - every quadrature point's history of this rank's cells: J_n, phi_s, the storage terms and,
 *   in thrombus cells, both fibre families with every generation list, and the trial block.
 * The files are written under step-NNNNNNNN.partial, each fsync'ed, and the folder is renamed
 * once every rank has written; the oldest beyond Checkpoint/Keep are removed. The mesh is not
 * stored: thrombosim has no adaptivity, the mesh is a function of the parameters (which the
 * fingerprint fixes) and of the number of ranks, and the cell ids are compared on reading.
 */

#include <deal.II/lac/trilinos_vector.h>

#include <thrombosim/assembly/discretisation.h>
#include <thrombosim/assembly/mixture_assembler.h>
#include <thrombosim/base/time_integrator.h>
#include <thrombosim/base/time_loop.h>
#include <thrombosim/base/time_stepper.h>
#include <thrombosim/solvers/newton.h>
#include <thrombosim/thrombosim.h>

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace thrombosim
{
  struct Parameters;

  /** The time loop's state beside the fields and the point history. */
  struct RunState
  {
    /** The time loop where it stands (step, cuts, stages, the stepper). */
    TimeLoop::State      loop;
    NewtonSolver::Scales newton;
    /** The integrator's step sizes and this rank's owned entries of the trajectory's solutions. */
    TimeIntegrator::State            integrator;
    std::vector<std::vector<double>> trajectory;
    /** The tables, the counters and the Newton histories of the summary. */
    RunSummary                                  summary;
    std::vector<std::pair<double, std::string>> pvd_records;

    /**
     * Puts what the checkpoint holds of the summary (the tables, counters and Newton
     * histories so far) into @p to; its mesh counts stay the present run's own.
     */
    void
    restore_summary(RunSummary &to) const;
  };

  template <int dim>
  class Checkpoints
  {
  public:
    using Vector = dealii::TrilinosWrappers::MPI::Vector;

    /** @p prm_text: the parameters used (the fingerprint leaves out the Checkpoint section). */
    Checkpoints(const Discretisation<dim> &disc,
                MixtureAssembler<dim>     &assembler,
                const Parameters          &par,
                const std::string         &prm_text);

    /** Writes the checkpoint of step @p state.loop.step into @p run_dir (collective). */
    void
    write(const std::string &run_dir, const RunState &state, const Vector &solution);

    /**
     * Reads the newest valid checkpoint of @p run_dir into @p state, @p solution and the
     * point history (collective). A damaged one (checksum, truncation) is reported in
     * @p messages and the next older one is tried. Returns false if the folder holds no
     * checkpoint at all; throws InputError if none is valid or if the newest valid one is of
     * other parameters, another number of ranks or another program version (unless @p force).
     */
    bool
    read(const std::string        &run_dir,
         const bool                force,
         RunState                 &state,
         Vector                   &solution,
         std::vector<std::string> &messages);

    /** The complete checkpoints of @p run_dir, newest first. */
    static std::vector<std::string>
    list(const std::string &run_dir);

    /** The size on disk of the newest checkpoint of @p run_dir (every rank's file), 0 if none. */
    static std::uintmax_t
    newest_bytes(const std::string &run_dir);

    /**
     * Removes this program's checkpoints (complete and interrupted) from @p run_dir/checkpoints,
     * and the folder itself if nothing else is in it: what a new run in the folder does with
     * an earlier run's. Returns the names of the entries that are not checkpoints of this
     * program (a user's files), which are left as they are.
     */
    static std::vector<std::string>
    remove_all_own(const std::string &run_dir);

  private:
    const Discretisation<dim> &disc;
    MixtureAssembler<dim>     &assembler;
    const Parameters          &par;
    const std::string          fingerprint; // hash of the parameters, as hex
  };
} // namespace thrombosim
