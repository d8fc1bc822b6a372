// perigran export-lammps SCENE.toml --out DIR [--set section.key=value ...]: the scene for an
// independent run with LAMMPS (sim/io/lammps_export.h says what is written and how).
#include <filesystem>
#include <iostream>

#include "cli/commands.h"
#include "cli/run_options.h"
#include "sim/io/lammps_export.h"
#include "sim/scene/scene.h"
#include "sim/session/output_folder.h"

namespace perigran::cli {

namespace {

namespace fs = std::filesystem;

struct ExportArgs {
  std::string scene_path, out_dir;
  std::vector<std::string> overrides;
  bool force = false;
};

int export_lammps(const ExportArgs& args) {
  Scene scene;
  if (!load_scene_or_report(args.scene_path, args.overrides, scene)) return 2;
  if (const std::string unsupported = lammps_unsupported(scene); !unsupported.empty()) {
    std::cerr << "perigran: export-lammps writes the paper's model only (lattice wall, linear "
                 "law, frictionless, no gravity, monodisperse unit spheres); this scene has:"
              << unsupported << "\n";
    return 2;
  }
  std::cerr << "perigran export-lammps: note: " << lammps_differences(scene) << "\n";
  const fs::path dir = args.out_dir;
  // The export and what LAMMPS writes when run in the folder (compare.sh runs it there).
  const OwnOutputs own{"export-lammps",
                       {"in.lammps", "data.lammps", "flux.txt", "log.lammps", "log.cite"}};
  const FolderCheck folder = prepare_output_folder(args.out_dir, own, args.force);
  if (!folder.ok) return 2;
  if (!folder.own.empty()) {
    if (!args.force) {
      std::cerr << "perigran export-lammps: --out " << dir.string()
                << ": holds an export already; pass --force to replace it\n";
      return 2;
    }
    if (!remove_entries(args.out_dir, folder.own)) return 2;
  }
  try {
    write_lammps_export(scene, dir);
  } catch (const std::exception& e) {
    std::cerr << "perigran: export-lammps: " << e.what() << "\n";
    return 1;
  }
  std::cerr << "perigran: wrote " << (dir / "data.lammps").string() << " and "
            << (dir / "in.lammps").string() << "\n  run it with: cd " << dir.string()
            << " && lmp -in in.lammps\n";
  return 0;
}

} // namespace
void add_export_lammps_command(CLI::App& app, int& exit_status) {
  auto args = std::make_shared<ExportArgs>();
  auto* cmd =
      app.add_subcommand("export-lammps", "Write DIR/data.lammps and DIR/in.lammps: the scene, "
                                          "from perigran's initial state, for LAMMPS");
  cmd->add_option("scene", args->scene_path, "Scene file (TOML)")->required();
  cmd->add_option("--out", args->out_dir, "Output directory")->required();
  cmd->add_option("--set", args->overrides, "Override a scene key: section.key=value (repeatable)");
  cmd->add_flag("--force", args->force, "Replace an earlier export in --out");
  cmd->callback([args, &exit_status] { exit_status = export_lammps(*args); });
}

} // namespace perigran::cli
