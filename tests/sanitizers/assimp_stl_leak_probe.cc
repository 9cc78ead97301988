// Loads one mesh file with assimp alone, as core/mesh_loader.cc does (a local
// Importer, the same post-processing), with no coverwalk code in the process:
// a leak LeakSanitizer reports here is assimp's. Prints assimp's verdict and
// exits 0. Run by sanitizer_suppressions_test.
#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <cstdio>
#include <exception>

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s MESH_FILE\n", argv[0]);
    return 2;
  }
  try {
    Assimp::Importer importer;
    const aiScene* scene = importer.ReadFile(
        argv[1], aiProcess_Triangulate | aiProcess_ValidateDataStructure);
    std::printf("%s\n", scene != nullptr ? "loaded" : importer.GetErrorString());
  } catch (const std::exception& e) {
    std::printf("exception: %s\n", e.what());
  }
  // LeakSanitizer ends a leaking process with _exit: flush what it printed.
  std::fflush(stdout);
  return 0;
}
