#include <cstdio>
#include <filesystem>

#include "cdpr/io/caspr_import.hpp"
#include "cdpr/io/results.hpp"
#include "cdpr/io/robot_file.hpp"
#include "cdpr/io/robot_file_writer.hpp"
#include "commands.hpp"

namespace cdpr::cli {

int run_import_caspr(const ImportCasprArgs& args) {
  io::CasprModel model = io::load_caspr(args.bodies, args.cables, args.cable_set);
  if (args.tension_min)
    io::set_tension_min(model, *args.tension_min);
  else
    for (const std::string& warning : io::caspr_import_warnings(model, args.cables))
      std::fprintf(stderr, "cdpr: warning: %s\n", warning.c_str());
  const std::string comment =
      "Imported by `cdpr import caspr` from a CASPR model (CASPR's model library:\n"
      "github.com/darwinlau/CASPR, data/model_config/models/SCDM/spatial_manipulators):\n"
      "  bodies " +
      std::filesystem::path(args.bodies).filename().string() + ", cables " +
      std::filesystem::path(args.cables).filename().string() + ", cable set \"" + model.cable_set +
      "\".\n"
      "World frame = CASPR's base frame, platform frame = link 1's joint frame. CASPR's pose\n"
      "q = [x y z a b g] has R = Rx(a) Ry(b) Rz(g); cdpr's R = Rz(yaw) Ry(pitch) Rx(roll).";
  const std::string text = io::robot_file_yaml(model.robot, comment);
  (void)io::parse_robot_description(text, args.out);  // what is written must load as it is
  io::write_file_atomic(args.out, text);
  std::fprintf(stderr, "cdpr: wrote %s: \"%s\", %zu cables (cable set \"%s\")\n", args.out.c_str(),
               model.robot.name.c_str(), model.robot.cables.size(), model.cable_set.c_str());
  return kExitOk;
}

}  // namespace cdpr::cli
