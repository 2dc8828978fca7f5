#pragma once

/**
 * @file
 * The public entry points of the thrombosim library. This header is light on purpose: the
 * application and the tests include it, the deal.II machinery stays in the library.
 */

#include <cstddef>
#include <string>
#include <utility>
#include <vector>

namespace thrombosim
{
  /** A table of numbers with named columns, as written to a CSV file. */
  struct Table
  {
    std::vector<std::string>         columns;
    std::vector<std::vector<double>> rows;

    /** Index of column @p name; throws std::out_of_range if absent. */
    std::size_t
    column(const std::string &name) const;

    /** Value of column @p name in row @p row. */
    double
    at(const std::size_t row, const std::string &name) const
    {
      return rows.at(row).at(column(name));
    }
  };

  /** Per-iteration norms of one Newton solve, each field normalised as in the log. */
  struct NewtonHistory
  {
    double                           time = 0.;
    std::vector<std::vector<double>> residual; // [iteration][field]
    std::vector<std::vector<double>> update;   // [iteration][field]
  };

  /** What a run did, for tests and benchmarks. Rank 0 holds the tables. */
  struct RunSummary
  {
    unsigned long n_dofs            = 0;
    unsigned long n_cells           = 0;
    double        reference_volume  = 0.; // mm^3 (axisymmetric: whole body)
    unsigned int  steps             = 0;
    unsigned int  failed_steps      = 0;
    unsigned int  newton_iterations = 0;
    /** Converged steps redone smaller because their error estimate was above Time/Tolerance. */
    unsigned int redone_steps = 0;
    /**
     * The sum of the steps' local error estimates (relative, as Time/Tolerance): an estimate
     * of the global error where errors do not grow; negative when none was estimated.
     */
    double error_estimate = -1.;
    /**
     * Of this process (a restart counts from 0): the Jacobians assembled, and the numeric
     * factorisations of the direct solver (klu, mumps; amg counts its set-ups in the log).
     */
    unsigned long jacobian_assemblies = 0, factorisations = 0;
    double        wall_seconds = 0.;
    /**
     * Where the wall time went (rank 0's clock, seconds): the assembly of residuals and
     * Jacobians (the constitutive updates at the points included), the linear solves, the
     * fibre-history commits, and the outputs (tables, VTU, checkpoints).
     */
    double assembly_seconds = 0., solve_seconds = 0., history_seconds = 0., output_seconds = 0.;
    Table  probes;     // time, <probe>_u<c>, _p, _J, _<solute>, _<solute>_dzz
    Table  boundaries; // time, b<id>_F<c>, b<id>_Q, b<id>_<solute>_Q
    Table  amounts;    // time, fluid_volume, <solute> (total amounts)
    std::vector<NewtonHistory> newton;
    /** With fibres: (file name, per-direction densities at a probe: time, d01..d45). */
    std::vector<std::pair<std::string, Table>> direction_tables;
    /** With fibres: the largest number of collagen generations a point stores, at the end. */
    std::size_t max_generations = 0;
    /** With fibres: the mean bytes of fibre history per quadrature point, at the end. */
    double history_bytes_per_point = 0.;
  };

  struct RunOptions
  {
    /** A file name, or the parameter text itself when @p is_text. */
    std::string              input;
    bool                     is_text = false;
    std::vector<std::string> overrides;
    /** Non-empty: overrides Output/Directory. */
    std::string output_directory;
    /** Silence console output (tests). */
    bool quiet = false;
    /** Only read the input and build the mesh (thrombosim check). */
    bool check_only = false;
    /**
     * Non-empty: continue from the newest valid checkpoint in this run directory (its
     * checkpoints/ folder); the outputs go there too unless output_directory says otherwise.
     */
    std::string restart_directory;
    /**
     * --resume: restart from restart_directory, or if that is empty from the output
     * directory, when it holds a checkpoint; start from the beginning otherwise.
     */
    bool restart_if_any = false;
    /** Accept a checkpoint of other parameters or another program version (--force). */
    bool force_restart = false;
  };

  /**
   * Exit statuses of the command line (doc/running.md): 0 done, 1 bad input, 2 bad usage,
   * 3 the run cannot go on (checkpoint and outputs written), 4 internal error, 5 stopped by a
   * signal after writing a checkpoint (restart with --resume).
   */
  enum ExitStatus : int
  {
    exit_done        = 0,
    exit_input       = 1,
    exit_usage       = 2,
    exit_physics     = 3,
    exit_internal    = 4,
    exit_interrupted = 5
  };

  /** @p table as CSV text (15 significant digits) after the lines of @p preamble. */
  std::string
  table_csv(const Table &table, const std::string &preamble = "");

  /**
   * A per-direction table as CSV: three comment lines '# nx,...', '# ny,...', '# nz,...' with
   * the microsphere direction of each column, then the header and the rows.
   */
  std::string
  direction_table_csv(const Table &table);

  /** Runs a case. Throws InputError on bad input, PhysicsError if the run cannot go on. */
  RunSummary
  run(const RunOptions &options);

  /**
   * The assembled global Jacobian at the state reached after @p steps time steps of the case,
   * perturbed by a random state of relative size @p perturbation, against central finite
   * differences of the residual: returns the largest over the field blocks (u, p, each
   * solute: rows by columns) of max_ij |K_ij - K^FD_ij| / max(max_ij |K_ij|, max_ij
   * |K^FD_ij|, 1e-3 of the row field's largest entry), so that a block assembled as zero but
   * not zero by differences gives 1 (the 1e-3: the differences' round-off, ~1e-10 of the row,
   * stays 1e-7 of the norm). @p report, if given, gets a line per block (both norms and the
   * error).
   */
  double
  jacobian_error(const RunOptions  &options,
                 const unsigned int steps,
                 const double       perturbation,
                 std::string       *report = nullptr);

  /** Every parameter with its default, pattern and help text. */
  std::string
  parameter_reference(const bool markdown);

  /**
   * One line per parameter, "Section/Name<tab>owner" if its owner's parameters() declares it
   * (the default written once, as the member's initial value) or "<tab>literal" if it is
   * declared with a literal default (thrombosim parameters --owners; the check of
   * tests/scripts/check_default_literals.py).
   */
  std::string
  parameter_owners();
} // namespace thrombosim
