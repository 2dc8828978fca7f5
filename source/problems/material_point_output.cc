/**
 * @file
 * The tables and the CSV files of the material-point driver (problems/material_point.h): one
 * row per output time of the point and of each direction's densities and rates, each row
 * appended to its file as it is computed.
 */

#include <deal.II/base/mpi.h>

#include <thrombosim/io/output_files.h>
#include <thrombosim/materials/fibre_family.h>
#include <thrombosim/materials/microsphere.h>
#include <thrombosim/materials/rate_laws.h>

#include "material_point_internal.h"

#include <filesystem>
#include <iomanip>
#include <memory>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace thrombosim::point_internal
{
  void
  MaterialPointDriver::set_up_tables()
  {
    summary.point.columns = {
      "time",     "t_over_tau_f", "t_over_tau_c", "lambda_x",    "lambda_y", "lambda_z",
      "J",        "sigma_xx",     "sigma_yy",     "sigma_zz",    "sigma_xy", "sigma_xz",
      "sigma_yz", "S_xx",         "S_yy",         "S_zz",        "rho_f",    "rho_c",
      "phi_s",    "c_pl",         "c_fb",         "generations", "bytes"};
    std::vector<std::string> columns{"time"};
    for (unsigned int b = 0; b < n_dir; ++b)
      {
        std::ostringstream s;
        s << 'd' << std::setw(2) << std::setfill('0') << b + 1;
        columns.push_back(s.str());
      }
    for (Table *t :
         {&summary.fibrin, &summary.collagen, &summary.fibrin_rate, &summary.collagen_rate})
      t->columns = columns;
  }



  void
  MaterialPointDriver::record(const double t, const PointResponse &p, const Loads &l)
  {
    const auto &rule = mat::microsphere_rule();
    const auto &prm  = fibre_parameters;
    // The history is committed: its densities are those of the end of the step.
    double rho_f = 0., rho_c = 0.;
    if (matrix)
      {
        rho_f = state.old.fibrin.total_density(rule);
        rho_c = state.old.collagen.total_density(rule);
      }
    const double             phi_s  = matrix ? state.old.phi_s : par.material.phi_s0;
    const mat::HistoryMemory memory = matrix ? state.old.collagen.memory() : mat::HistoryMemory();
    summary.point.rows.push_back({t,
                                  tau_f > 0. ? t / tau_f : 0.,
                                  tau_c > 0. ? t / tau_c : 0.,
                                  p.F[0][0],
                                  p.F[1][1],
                                  p.F[2][2],
                                  p.J,
                                  p.sigma[0][0],
                                  p.sigma[1][1],
                                  p.sigma[2][2],
                                  p.sigma[0][1],
                                  p.sigma[0][2],
                                  p.sigma[1][2],
                                  p.r.S[0][0],
                                  p.r.S[1][1],
                                  p.r.S[2][2],
                                  rho_f,
                                  rho_c,
                                  phi_s,
                                  l.c_pl,
                                  l.c_fb,
                                  double(memory.n_generations),
                                  double(matrix ? state.memory().bytes : 0)});

    // Instantaneous rates at the end-of-step state (MODEL.md section 4), with the rate
    // laws' max(c, 0); zero while the reactions are off.
    const bool          on = t > par.thrombus.reactions_start;
    std::vector<double> fibrin{t}, collagen{t}, fibrin_rate{t}, collagen_rate{t};
    for (unsigned int b = 0; b < n_dir; ++b)
      {
        const double rf = matrix ? state.old.fibrin.rho[b] : 0.;
        const double rc = matrix ? state.old.collagen.rho[b] : 0.;
        const double IV = mat::internal::contract(p.C, rule.M[b]);
        fibrin.push_back(rf);
        collagen.push_back(rc);
        double df = 0., dc = 0.;
        if (matrix && on)
          {
            df = mat::fibrin_rate(prm.fibrin_kinetics, IV, l.c_pl, rf);
            dc = mat::collagen_rate(
              prm.collagen_kinetics, prm.collagen.rho0, p.J - phi_s, IV, l.c_fb, rc);
          }
        fibrin_rate.push_back(df);
        collagen_rate.push_back(dc);
      }
    summary.fibrin.rows.push_back(fibrin);
    summary.collagen.rows.push_back(collagen);
    summary.fibrin_rate.rows.push_back(fibrin_rate);
    summary.collagen_rate.rows.push_back(collagen_rate);

    if (!files.empty())
      {
        const Table *tables[5] = {&summary.point,
                                  &summary.fibrin,
                                  &summary.collagen,
                                  &summary.fibrin_rate,
                                  &summary.collagen_rate};
        for (unsigned int i = 0; i < 5; ++i)
          {
            // The row as table_csv() writes it: one number format for every file.
            Table row;
            row.rows.push_back(tables[i]->rows.back());
            const std::string text = table_csv(row);
            files[i]->append(text.substr(text.find('\n') + 1));
          }
      }
  }



  void
  MaterialPointDriver::open_files(const std::string &parameter_text)
  {
    if (par.output.directory.empty() ||
        dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) != 0)
      return;
    namespace fs = std::filesystem;
    make_directory(par.output.directory);
    if (!parameter_text.empty())
      write_atomically(par.output.directory + "/parameters.prm", parameter_text);
    // A relative Output file is in the output directory, an absolute one where it says.
    const fs::path    file      = fs::path(par.point.output_file).is_absolute() ?
                                    fs::path(par.point.output_file) :
                                    fs::path(par.output.directory) / par.point.output_file;
    const std::string parameter = "Point/Output file";
    if (file.has_parent_path())
      make_directory(file.parent_path().string(), parameter);
    files.push_back(
      std::make_unique<AppendedFile>(file.string(), table_csv(summary.point), parameter));

    // point.csv -> point_fibrin.csv, ...
    std::string stem = file.string();
    if (stem.size() > 4 && stem.substr(stem.size() - 4) == ".csv")
      stem.resize(stem.size() - 4);
    for (const auto &[table, suffix] :
         {std::make_pair(&summary.fibrin, "_fibrin.csv"),
          std::make_pair(&summary.collagen, "_collagen.csv"),
          std::make_pair(&summary.fibrin_rate, "_fibrin_rate.csv"),
          std::make_pair(&summary.collagen_rate, "_collagen_rate.csv")})
      files.push_back(
        std::make_unique<AppendedFile>(stem + suffix, direction_table_csv(*table), parameter));
  }
} // namespace thrombosim::point_internal
