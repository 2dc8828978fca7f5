#pragma once

/**
 * @file
 * The time loop of a run, apart from what it steps: the adaptive stepper (base/time_stepper.h),
 * the load stages before t = 0 (each started when the time reaches its start), the retries of
 * a failed step (cut back by the stepper until it reaches its minimum step) and the guard on
 * the number of steps (Time/Maximum steps). It drives a SteppedSystem, so that the loop is
 * tested with a scripted one (tests/unit/test_time_loop.cc) and the FE problem only answers
 * its hooks (problems/mixture_problem.h).
 */

#include <thrombosim/base/exceptions.h>
#include <thrombosim/base/time_stepper.h>

#include <cstddef>
#include <string>
#include <vector>

namespace thrombosim
{
  class TimeLoop;

  /** What the time loop steps: the hooks it calls, in the order of one step. */
  class SteppedSystem
  {
  public:
    virtual ~SteppedSystem() = default;

    /** The actions of stage @p k at its start (the stages start in order). */
    virtual void
    enter_stage(const std::size_t k) = 0;

    /**
     * Solves step @p step (counted from 1) from @p t_old to @p t_old + @p dt; returns the
     * Newton iterations it took. A PhysicsError means the step failed: the loop then calls
     * reject() and tries again with a smaller step.
     */
    virtual unsigned int
    advance(const unsigned int step, const double t_old, const double dt) = 0;

    /**
     * The step of size @p dt converged in @p iterations and the stepper has taken it (the
     * loop's time and step count are the new ones): its outputs. A PhysicsError thrown here
     * is not a step to cut; it ends the run.
     */
    virtual void
    accept(const TimeLoop &loop, const unsigned int iterations, const double dt) = 0;

    /**
     * The local error estimate of the step advance() has just solved, relative as
     * Time/Tolerance is (base/time_stepper.h); negative when there is none (too few past
     * steps, or no integrator that estimates it). Called after every converged advance().
     */
    virtual double
    step_error(const double dt)
    {
      (void)dt;
      return -1.;
    }
    /**
     * The step t_old -> t_old + dt converged but its error estimate @p error is above the
     * tolerance: back to the state at @p t_old; the loop then tries loop.stepper().next_step().
     */
    virtual void
    redo(const TimeLoop &loop, const double t_old, const double dt, const double error) = 0;
    /** Step t_old -> t_old + dt failed with @p error: back to the state at @p t_old. */
    virtual void
    reject(const TimeLoop     &loop,
           const double        t_old,
           const double        dt,
           const PhysicsError &error) = 0;

    /**
     * The step cannot be cut any further: what the system keeps of the last converged state
     * (its checkpoint, its outputs), said in a few words for the message the loop throws.
     */
    virtual std::string
    give_up(const TimeLoop &loop) = 0;

    /** After every attempted step, converged or not (checkpoints, signals). */
    virtual void
    after_attempt(const TimeLoop &loop, const bool converged) = 0;
  };

  class TimeLoop
  {
  public:
    struct Settings
    {
      TimeStepper::Settings stepper;
      /** The stages' durations, in order, from the stepper's start time. */
      std::vector<double> stage_durations;
      /** The most steps a run may take (Time/Maximum steps). */
      unsigned int max_steps = 1000000;
    };

    /** Where the loop is: what a checkpoint stores of it. */
    struct State
    {
      unsigned int       step        = 0; // converged steps
      unsigned int       cuts        = 0; // failed attempts in a row
      std::size_t        next_stage  = 0;
      double             stage_start = 0.;
      TimeStepper::State stepper;
    };

    explicit TimeLoop(const Settings &settings);

    /**
     * Refuses (InputError) a run that needs more than Settings::max_steps steps: every
     * segment at its largest step, every must-point one step.
     */
    void
    check_step_count() const;

    /** Starts the stages whose start the time has reached (the ones not started yet). */
    void
    start_stages(SteppedSystem &system);

    /**
     * Steps @p system to the end time: stages, step, retries with a cut step, the step
     * guard. Throws PhysicsError when a step cannot be cut any further, InputError when the
     * steps run out.
     */
    void
    run(SteppedSystem &system);

    /** The estimated number of steps left (cuts ignored; 0 once finished). */
    double
    remaining_steps() const;

    const TimeStepper &
    stepper() const
    {
      return time_stepper;
    }
    double
    time() const
    {
      return time_stepper.time();
    }
    unsigned int
    step() const
    {
      return position.step;
    }
    unsigned int
    cuts() const
    {
      return position.cuts;
    }
    const Settings &
    settings() const
    {
      return s;
    }

    State
    state() const;
    /** Continues from @p state, as written by state() under the same settings. */
    void
    restore(const State &state);

  private:
    const Settings s;
    TimeStepper    time_stepper;
    State          position;
  };
} // namespace thrombosim
