#include "shaderlamps/pipeline/demo_projects.h"

#include <filesystem>

#include "shaderlamps/calibration/correspondence.h"
#include "shaderlamps/calibration/synthetic.h"
#include "shaderlamps/core/error.h"
#include "shaderlamps/core/json.h"
#include "shaderlamps/pipeline/physical_scene.h"

namespace shaderlamps {

std::vector<Project> MakeDemoProjects(const DemoProjectOptions& options) {
  std::vector<Project> projects;
  for (const char* name : {"vase_2proj.json", "palace_3proj.json", "wall_occluder_2proj.json"}) {
    const EmbeddedFile* file = nullptr;
    for (const EmbeddedFile& f : EmbeddedExampleProjects()) {
      if (std::string(f.name) == name) file = &f;
    }
    if (file == nullptr) throw FileError(name, "is not embedded in this build");
    Project project = ProjectFromJson(ParseJson(file->text, name), name, "");
    const std::filesystem::path dir = std::filesystem::path(options.work_dir) / project.name;
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    if (ec) throw FileError(dir.string(), "cannot create directory: " + ec.message());
    // Fiducial clicks on the object for each (true) projector.
    const PhysicalScene scene = BuildPhysicalScene(project);
    for (size_t p = 0; p < project.projectors.size(); ++p) {
      Projector& projector = project.projectors[p];
      ClickOptions clicks;
      clicks.num_fiducials = 20;
      clicks.pixel_noise_px = 0.5;
      clicks.num_misclicks = 1;
      clicks.seed = static_cast<unsigned>(17 + 31 * p);
      const std::string path = (dir / ("fiducials_" + projector.name + ".csv")).string();
      WriteFiducialsCsv(path, MakeFiducialClicks(*scene.caster, *projector.intrinsics, *projector.proj_from_world, clicks));
      projector.fiducials_file = path;
    }
    // Reality: a 10 % gain mismatch on the second projector, one bounce of interreflection.
    TrueProjectorSettings mismatch;
    mismatch.name = project.projectors[1].name;
    mismatch.gain = Vec3d(1.1, 1.1, 1.1);
    project.reality.projectors.push_back(mismatch);
    project.reality.bounces = 1;
    project.reality.samples = options.interreflection_samples;
    projects.push_back(std::move(project));
  }
  return projects;
}

}  // namespace shaderlamps
