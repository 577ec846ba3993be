#pragma once
// `umbra srp-table SCENARIO --step-deg 5 --out DIR [--format spad]`: the SRP attitude table
// (umbra/scenario/srp_table.hpp) into srp_table.csv and, with --format spad, srp_table.spad.

#include <CLI/CLI.hpp>

#include <atomic>
#include <ostream>
#include <string>

namespace umbra {

struct SrpTableArgs {
  std::string scenario_file;  // empty: the embedded default
  std::string method;         // empty: the scenario's solver.method
  std::string spacecraft;     // empty: the first
  double step_deg = 5.0;
  std::string out = "umbra-srp-table";
  std::string format = "csv";
  bool quiet = false;
  const std::atomic<bool>* cancel = nullptr;  // Ctrl-C, checked between batches of directions
};

/// Adds the subcommand and its options to `app`.
CLI::App* add_srp_table_command(CLI::App& app, SrpTableArgs& args);

/// Runs it: the exit codes of cli.hpp (0, 2 bad input, 3 interrupted).
int srp_table_command(const SrpTableArgs& args, std::ostream& out, std::ostream& err);

}  // namespace umbra
