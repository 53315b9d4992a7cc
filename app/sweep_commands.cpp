#include "app/sweep_commands.hpp"

#include <memory>

#include "app/collect_command.hpp"
#include "app/sweep_runner.hpp"
#include "app/sweep_task.hpp"

namespace densa::app {

void register_sweep_commands(CLI::App& app, int& exit_code) {
  auto s = std::make_shared<SweepArgs>();
  auto* sweep = app.add_subcommand("sweep", "run a sweep of runs (docs/sweeps.md)");
  sweep->add_option("sweep", s->file, "sweep file (TOML)")->required();
  sweep->add_option("--out", s->out, "sweep directory (default: next to the sweep file, its name)");
  sweep->add_option("--jobs", s->jobs, "runs at a time (default: the CPUs / the threads)")
      ->check(CLI::Range(1, 4096));
  sweep->add_option("--threads", s->threads, "threads per run (default 1)")
      ->check(CLI::Range(1, 4096));
  sweep->add_flag("--slurm", s->slurm, "submit a SLURM job array instead of running here");
  sweep->add_flag("--dry-run", s->dry_run,
                  "print the plan (with --slurm: the job script); write nothing");
  sweep->add_flag("--retry-failed", s->retry_failed, "rerun the runs that failed");
  sweep->add_flag("--force", s->force, "take over a directory that holds another sweep");
  sweep->add_option("--partition", s->partition, "SLURM partition");
  sweep->add_option("--time", s->time, "SLURM time limit per task, e.g. 04:00:00");
  sweep->add_option("--account", s->account, "SLURM account");
  sweep->add_option("--sbatch", s->sbatch_extra,
                    "an extra #SBATCH option, e.g. --sbatch=--mem=2G (repeatable)");
  sweep
      ->add_option("--signal-seconds", s->signal_seconds,
                   "SIGTERM this many seconds before the time limit (default 120)")
      ->check(CLI::Range(1, 86400));
  sweep->callback([s, &exit_code]() { exit_code = sweep_command(*s); });

  auto t = std::make_shared<SweepTaskArgs>();
  auto* task =
      app.add_subcommand("sweep-task", "run or resume one run of a sweep directory (a SLURM task)");
  task->add_option("dir", t->dir, "sweep directory")->required();
  task->add_option("run", t->run, "run (its directory name)")->required();
  task->add_option("--threads", t->threads, "threads")->check(CLI::Range(1, 4096));
  task->add_flag("--requeue", t->requeue, "requeue the SLURM task when the run is stopped");
  task->add_flag("--retry-failed", t->retry_failed, "rerun the run if it failed");
  task->callback([t, &exit_code]() { exit_code = sweep_task_command(*t); });

  auto c = std::make_shared<CollectArgs>();
  auto* collect = app.add_subcommand("collect", "the table of a sweep: one row per run (CSV)");
  collect->add_option("dir", c->dir, "sweep directory")->required();
  collect->add_option("--out", c->out, "CSV file (default: stdout)");
  collect->add_flag("--by-state", c->by_state,
                    "one row per state point: mean and error over seeds");
  collect->callback([c, &exit_code]() { exit_code = collect_command(*c); });
}

}  // namespace densa::app
