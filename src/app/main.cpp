// biped: predictive simulation of human walking (van der Kooij et al., Biol. Cybern. 2003).
// The driver: parse the subcommand and its flags, dispatch to app/cmd_<name>.cpp.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>

#include "app/commands.hpp"
#include "biped/version.hpp"

int main(int argc, char** argv) {
  using namespace biped::app;
  CLI::App app{"biped: predictive simulation of human walking by model-predictive end-point control"};
  app.set_version_flag("--version", std::string(biped::kVersion) + " (" + biped::kGitCommit + ")");
  app.require_subcommand(1);

  ModelArgs model_args;
  auto* model = app.add_subcommand("model", "Print the body: segments, foot geometry, mass and height");
  model->add_option("config", model_args.config, "Config YAML (default: the built-in defaults)");
  model->add_option("--set", model_args.overrides, "Override a config key: --set body.mass=70");
  model->add_flag("--json", model_args.json, "One JSON object on stdout");

  SimulateArgs sim_args;
  auto* sim = app.add_subcommand("simulate", "Simulate one run from a config and write HDF5");
  sim->add_option("config", sim_args.config, "Config YAML")->required();
  sim->add_option("-o,--output", sim_args.output, "Output HDF5 file (default output/<config>.h5)");
  sim->add_option("--set", sim_args.overrides, "Override a config key: --set gait.step_length=0.7");
  sim->add_flag("--json", sim_args.json, "One JSON summary object on stdout");

  SweepArgs sweep_args;
  auto* sweep = app.add_subcommand("sweep", "Run a grid of walks from a sweep YAML into one HDF5 file");
  sweep->add_option("sweep", sweep_args.sweep, "Sweep YAML")->required();
  sweep->add_option("-o,--output", sweep_args.output, "Output HDF5 file (default output/<sweep>.h5)");
  sweep->add_option("--threads", sweep_args.threads, "OpenMP threads (default: OMP_NUM_THREADS or all cores)")
      ->check(CLI::Range(1, 4096));
  sweep->add_flag("--resume", sweep_args.resume, "Continue an interrupted sweep: compute only the missing points");

  AnalyzeArgs analyze_args;
  auto* analyze = app.add_subcommand("analyze", "Feasible region, optimal step length S*(V) and its fit; into /analysis");
  analyze->add_option("file", analyze_args.file, "A sweep's HDF5 file")->required();
  analyze->add_flag("--json", analyze_args.json, "One JSON object on stdout");
  analyze->add_option("--max-flight", analyze_args.max_flight_s,
                      "Leave out walked points with a flight phase this long or longer (s; > 0): walking keeps a foot "
                      "on the ground")
      ->check(CLI::PositiveNumber);
  analyze->add_option("--replicates", analyze_args.replicates,
                      "A grid axis whose values repeat each S x V_TO point (e.g. initial_state.walking.speed: other "
                      "starts); each point of the analysis is then the mean of its walking replicates");
  analyze->add_option("--min-walked-fraction", analyze_args.min_walked_fraction,
                      "With --replicates: a point walks when at least this share of its replicates does (default 0.5)")
      ->check(CLI::Range(1e-9, 1.0));

  BenchArgs bench_args;
  auto* bench = app.add_subcommand("bench", "Time a walk: CPU per simulated second, per step and per stage, memory");
  bench->add_option("config", bench_args.config, "Config YAML (default configs/basic_gait.yaml)");
  bench->add_option("--set", bench_args.overrides, "Override a config key: --set controller.move_blocks=4");
  bench->add_flag("--json", bench_args.json, "One JSON object on stdout");
  bench->add_option("--against", bench_args.against,
                    "A baseline: the same config with this override on top, its walks alternating with "
                    "the main ones; prints both and the ratios: --against integrator.linear_solver=eigen_lu");
  bench->add_option("--repeat", bench_args.repeat, "Walks to run; the fastest is reported (default 1)")
      ->check(CLI::Range(1, 1000));

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return (rc == 0) ? kExitOk : kExitBadInput;
  }
  try {
    if (*model) return run_model(model_args);
    if (*sim) return run_simulate(sim_args);
    if (*sweep) return run_sweep(sweep_args);
    if (*analyze) return run_analyze(analyze_args);
    if (*bench) return run_bench(bench_args);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "biped: internal error: %s\n", e.what());
    return kExitRunFailed;
  }
  return kExitBadInput;
}
