// Mesh files as a config's mesh part (and `mesh-info`) loads them: LoadMesh
// (core/mesh_loader.h: assimp, node transforms, scale and transform, crop,
// CleanMesh, topology) on a file whose extension picks assimp's reader.
// Built once per format: COVERWALK_FUZZ_MESH_EXTENSION is ".stl" (ASCII
// and binary), ".obj", ".ply" or ".off" (tests/fuzz/CMakeLists.txt). assimp
// also sniffs contents, so any of its readers may end up parsing an input.
//
// The load options come from the input's length (so that mutations reach
// every variant): the defaults (a bare mesh file), a tolerance weld with a
// minimum triangle area, opposite-pair cancelling with a scale and a
// rotation, and a crop box.
#include <string>

#include "core/errors.h"
#include "core/mesh_loader.h"
#include "experiments/experiment_config.h"
#include "tests/fuzz/fuzz_support.h"

#ifndef COVERWALK_FUZZ_MESH_EXTENSION
#error "COVERWALK_FUZZ_MESH_EXTENSION must be the file extension, e.g. \".stl\""
#endif

namespace {

coverwalk::MeshLoadOptions OptionsFor(size_t size) {
  using namespace coverwalk;
  MeshLoadOptions options;
  switch (size % 4) {
    case 0:
      break;
    case 1:
      options.cleaning.weld_tolerance = 1e-3;
      options.cleaning.min_triangle_area = 1e-9;
      break;
    case 2:
      options.cleaning.cancel_opposite_pairs = true;
      options.scale = 0.001;
      options.transform = PartTransform(Vec3(1, 2, 3), Vec3(10, 20, 30));
      break;
    case 3:
      options.crop_box = Aabb(Vec3(-1, -1, -1), Vec3(1, 1, 1));
      options.cleaning.weld_tolerance = 0.01;
      break;
  }
  return options;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace coverwalk;
  static const fuzz::InputFile file(std::string("mesh") +
                                    COVERWALK_FUZZ_MESH_EXTENSION);
  file.Write(data, size);
  try {
    const LoadedMesh loaded = LoadMesh(file.path(), OptionsFor(size));
    (void)loaded.Report();
  } catch (const InputError&) {
  }
  return 0;
}
