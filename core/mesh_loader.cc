#include "core/mesh_loader.h"

#include <assimp/config.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <algorithm>
#include <assimp/Importer.hpp>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <map>
#include <optional>
#include <string_view>
#include <utility>
#include <vector>

#include "core/errors.h"

namespace coverwalk {
namespace {

std::string Quoted(const std::string& s) { return "'" + s + "'"; }

std::string FormatVec(const Vec3& v) {
  char buffer[96];
  std::snprintf(buffer, sizeof(buffer), "[%.6g, %.6g, %.6g]", v.x(), v.y(),
                v.z());
  return buffer;
}

std::string FormatBox(const Aabb& box) {
  if (box.IsEmpty()) return "(empty box)";
  return FormatVec(box.min) + " .. " + FormatVec(box.max);
}

std::string FormatNumber(double x) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.6g", x);
  return buffer;
}

std::string NameList(const std::vector<std::string>& names) {
  std::string list;
  for (size_t i = 0; i < names.size(); ++i) {
    if (i > 0) list += ", ";
    list += names[i].empty() ? "'' (unnamed)" : Quoted(names[i]);
  }
  return list.empty() ? "(none)" : list;
}

// Throws for a path that is not a regular, non-empty, readable file, with a
// message that says which of these it is.
void CheckFile(const std::string& path, const std::string& prefix) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (status.type() == fs::file_type::not_found) {
    throw InputError(prefix + "does not exist");
  }
  if (ec) {
    throw InputError(prefix + "cannot be examined: " + ec.message());
  }
  if (status.type() == fs::file_type::directory) {
    throw InputError(prefix + "is a directory, not a mesh file");
  }
  if (status.type() != fs::file_type::regular) {
    throw InputError(prefix + "is not a regular file");
  }
  const std::uintmax_t size = fs::file_size(path, ec);
  if (ec) throw InputError(prefix + "cannot be examined: " + ec.message());
  if (size == 0) throw InputError(prefix + "is empty (0 bytes)");
  errno = 0;
  std::FILE* file = std::fopen(path.c_str(), "rb");
  if (file == nullptr) {
    const int error = errno;
    throw InputError(prefix + "cannot be opened for reading: " +
                     (error != 0 ? std::strerror(error) : "unknown error"));
  }
  std::fclose(file);
}

// --- structural checks before assimp -----------------------------------------
//
// assimp 5.2.5 (Debian 12) trusts what a file declares. A PLY header without
// an end_header line runs its header parser off the end of its buffer (a
// segfault) or round in an endless loop; PLY element counts and OFF vertex
// and face counts far beyond what the file holds make it allocate and
// initialise that many records (gigabytes, for minutes, from a 150-byte
// file); a header that declares an element or its format twice makes it
// abort or segfault. The fuzz harnesses found these (tests/fuzz/, inputs in
// tests/data/regressions/mesh_{ply,off}_fuzzer/). The checks below refuse
// such files before assimp opens them. Each is a necessary condition of its
// format, so no well-formed file is refused: a PLY header ends with
// end_header, declares each element and its format once, and every element
// instance takes at least one byte of the body; assimp reads an OFF file's
// vertices and faces one line each. Formats are told apart as assimp does, by
// the lower-case extension.

std::string LowerExtension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) {
    c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  }
  return ext;
}

bool IsBlank(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v';
}

// Calls fn(begin, end) for each line text[begin, end) of `text`, split at
// '\n' and at '\r' (so "\r\n" gives an empty line, which the checks skip)
// as assimp's line readers do, until fn returns false.
template <typename Fn>
void ForEachLine(const std::string& text, Fn&& fn) {
  size_t begin = 0;
  while (begin < text.size()) {
    size_t end = text.find_first_of("\r\n", begin);
    if (end == std::string::npos) end = text.size();
    if (!fn(begin, end)) return;
    begin = end + 1;
  }
}

// Whitespace-separated tokens of text[begin, end).
std::vector<std::string_view> Tokens(const std::string& text, size_t begin,
                                     size_t end) {
  std::vector<std::string_view> tokens;
  size_t i = begin;
  while (i < end) {
    while (i < end && IsBlank(text[i])) ++i;
    const size_t start = i;
    while (i < end && !IsBlank(text[i])) ++i;
    if (i > start) tokens.emplace_back(text.data() + start, i - start);
  }
  return tokens;
}

// The leading decimal digits of `token` as assimp's strtoul10 reads a count
// (saturating instead of wrapping); nullopt when it starts with no digit.
std::optional<uint64_t> LeadingCount(std::string_view token) {
  if (token.empty() || token[0] < '0' || token[0] > '9') return std::nullopt;
  uint64_t value = 0;
  for (const char c : token) {
    if (c < '0' || c > '9') break;
    const uint64_t digit = static_cast<uint64_t>(c - '0');
    value = value > (std::numeric_limits<uint64_t>::max() - digit) / 10
                ? std::numeric_limits<uint64_t>::max()
                : value * 10 + digit;
  }
  return value;
}

void CheckPlyStructure(const std::string& text, const std::string& prefix) {
  std::vector<std::pair<std::string, uint64_t>> elements;
  // Header keywords that a PLY file has once, with the line that has them:
  // assimp 5.2.5 reads a second `element vertex` (or a second `format`
  // line) into inconsistent meshes and aborts in its triangulation
  // (ai_assert) or segfaults in ~Importer (fuzz regressions
  // mesh_ply_fuzzer/abort_vertex_element_twice.ply and
  // segv_format_line_twice.ply).
  std::map<std::string, size_t, std::less<>> first_line;
  size_t body_begin = std::string::npos;
  size_t line = 1, counted_to = 0;  // line number of text[counted_to]
  ForEachLine(text, [&](size_t begin, size_t end) {
    line += static_cast<size_t>(
        std::count(text.begin() + static_cast<std::ptrdiff_t>(counted_to),
                   text.begin() + static_cast<std::ptrdiff_t>(begin), '\n'));
    counted_to = begin;
    const auto tokens = Tokens(text, begin, end);
    if (tokens.empty()) return true;
    if (tokens[0] == "end_header") {
      body_begin = end + 1;
      return false;
    }
    std::string once;
    if (tokens[0] == "format") once = "a 'format' line";
    if (tokens[0] == "element" && tokens.size() >= 2) {
      once = "element '" + std::string(tokens[1]) + "'";
    }
    if (!once.empty()) {
      const auto [it, inserted] = first_line.emplace(once, line);
      if (!inserted) {
        throw InputError(prefix + "corrupt PLY file: its header has " + once +
                         " twice (lines " + std::to_string(it->second) +
                         " and " + std::to_string(line) + ")");
      }
    }
    if (tokens[0] == "element" && tokens.size() >= 3) {
      if (const std::optional<uint64_t> count = LeadingCount(tokens[2])) {
        elements.emplace_back(std::string(tokens[1]), *count);
      }
    }
    return true;
  });
  if (body_begin == std::string::npos) {
    throw InputError(prefix +
                     "corrupt PLY file: its header has no end_header line "
                     "(the line that ends a PLY header)");
  }
  const uint64_t body_bytes =
      body_begin < text.size() ? text.size() - body_begin : 0;
  for (const auto& [name, count] : elements) {
    if (count > body_bytes) {
      throw InputError(prefix + "corrupt PLY file: element '" + name +
                       "' declares " + std::to_string(count) +
                       " instances, but only " + std::to_string(body_bytes) +
                       " bytes follow the header (truncated?)");
    }
  }
}

void CheckOffStructure(const std::string& text, const std::string& prefix) {
  // The first five tokens ('#' starts a comment), then the non-blank lines
  // after the one that holds the face count.
  std::vector<std::pair<std::string_view, size_t>> tokens;  // token, line
  std::vector<size_t> line_ends;  // of the lines holding those tokens
  uint64_t blank_free_lines = 0;  // non-blank lines after them
  ForEachLine(text, [&](size_t begin, size_t end) {
    if (tokens.size() >= 5) {
      blank_free_lines += !Tokens(text, begin, end).empty();
      return true;
    }
    const size_t hash =
        std::string_view(text).substr(begin, end - begin).find('#');
    const auto line = Tokens(
        text, begin, hash == std::string_view::npos ? end : begin + hash);
    if (line.empty()) return true;
    line_ends.push_back(end);
    for (const std::string_view token : line) {
      tokens.emplace_back(token, line_ends.size() - 1);
    }
    return true;
  });
  if (tokens.empty()) return;  // assimp says what is wrong
  // The keyword [ST][C][N][4][n]OFF. assimp strips those flag letters from
  // the first token whether or not "OFF" follows ("OFF" is optional), then
  // reads on from there: text glued to the keyword ("COFF7777 1 0") or left
  // of a token without it ("C4444 ...") is read as a number (fuzz
  // regressions mesh_off_fuzzer/coff_glued_counts.off: a 27 GB allocation;
  // oom_flags_without_off.off: 5.7 GB). With 'n' a dimension comes first.
  const std::string_view first = tokens[0].first;
  size_t i = first.starts_with("ST") ? 2 : 0;
  for (const char flag : {'C', 'N', '4'}) {
    if (i < first.size() && first[i] == flag) ++i;
  }
  const bool has_dimension = i < first.size() && first[i] == 'n';
  if (has_dimension) ++i;
  if (first.substr(i).starts_with("OFF")) i += 3;
  std::vector<std::pair<std::string_view, size_t>> counts;
  if (i < first.size()) counts.emplace_back(first.substr(i), tokens[0].second);
  counts.insert(counts.end(), tokens.begin() + 1, tokens.end());
  if (has_dimension && !counts.empty()) counts.erase(counts.begin());
  if (counts.size() < 2) return;
  const std::optional<uint64_t> vertices = LeadingCount(counts[0].first);
  const std::optional<uint64_t> faces = LeadingCount(counts[1].first);
  if (!vertices || !faces) return;
  // Lines that held tokens after the face count's line are data lines too.
  uint64_t following =
      blank_free_lines + (line_ends.size() - 1 - counts[1].second);
  if (*vertices > following || *faces > following - *vertices) {
    throw InputError(prefix + "corrupt OFF file: its header declares " +
                     std::to_string(*vertices) + " vertices and " +
                     std::to_string(*faces) + " faces, but only " +
                     std::to_string(following) +
                     (following == 1 ? " line follows" : " lines follow") +
                     " (one per vertex and per face; truncated?)");
  }
}

// The checks above for the file's format, if it has any.
void CheckFileStructure(const std::string& path, const std::string& prefix) {
  const std::string ext = LowerExtension(path);
  if (ext != ".ply" && ext != ".off") return;
  std::ifstream in(path, std::ios::binary);
  const std::string text((std::istreambuf_iterator<char>(in)),
                         std::istreambuf_iterator<char>());
  if (!in.good() && !in.eof()) {
    throw InputError(prefix + "cannot be read: " + std::strerror(errno));
  }
  if (ext == ".ply") CheckPlyStructure(text, prefix);
  if (ext == ".off") CheckOffStructure(text, prefix);
}

// Sets mesh->mPrimitiveTypes to the types its faces have, no more. A face
// without corners (which assimp's validation lets pass) is an InputError.
void ExactPrimitiveTypes(aiMesh* mesh, unsigned index,
                         const std::string& prefix) {
  unsigned types = 0;
  for (unsigned f = 0; mesh->mFaces != nullptr && f < mesh->mNumFaces; ++f) {
    const unsigned corners = mesh->mFaces[f].mNumIndices;
    if (corners == 0) {
      throw InputError(prefix + "corrupt: face " + std::to_string(f) + " of " +
                       std::to_string(mesh->mNumFaces) + " in sub-mesh " +
                       std::to_string(index) + " has no corners (truncated?)");
    }
    types |= corners == 1   ? aiPrimitiveType_POINT
             : corners == 2 ? aiPrimitiveType_LINE
             : corners == 3 ? aiPrimitiveType_TRIANGLE
                            : aiPrimitiveType_POLYGON;
  }
  mesh->mPrimitiveTypes = types;
}

// Row-major aiMatrix4x4 (column vectors, translation in a4, b4, c4).
Eigen::Matrix4d ToEigen(const aiMatrix4x4& m) {
  Eigen::Matrix4d out;
  for (unsigned r = 0; r < 4; ++r) {
    for (unsigned c = 0; c < 4; ++c) out(r, c) = m[r][c];
  }
  return out;
}

struct RawMesh {
  TriangleMesh mesh;  // file coordinates after node transforms
  int64_t skipped_primitives = 0;
  int64_t unplaced_submeshes = 0;  // selected, but referenced by no node
};

// Gathers the selected sub-meshes, each placed by every node that references
// it (pre-order over the node tree, children in order: deterministic).
RawMesh GatherTriangles(const aiScene& scene,
                        const std::vector<uint8_t>& selected,
                        const std::string& prefix) {
  RawMesh raw;
  std::vector<uint8_t> placed(scene.mNumMeshes, 0);
  std::vector<std::pair<const aiNode*, Eigen::Matrix4d>> stack;
  stack.emplace_back(scene.mRootNode,
                     ToEigen(scene.mRootNode->mTransformation));
  while (!stack.empty()) {
    const aiNode* node = stack.back().first;
    const Eigen::Matrix4d to_file = stack.back().second;
    stack.pop_back();
    const std::string node_name = Quoted(node->mName.C_Str());
    if (!to_file.allFinite() ||
        (to_file.row(3) - Eigen::RowVector4d(0, 0, 0, 1))
                .cwiseAbs()
                .maxCoeff() > 1e-9) {
      throw InputError(prefix + "corrupt: node " + node_name +
                       " has a non-finite or projective transform");
    }
    const Eigen::Matrix3d linear = to_file.topLeftCorner<3, 3>();
    const Eigen::Vector3d offset = to_file.topRightCorner<3, 1>();
    // A mirroring node transform turns the winding inside out: swap two
    // corners to keep CCW = outward.
    const bool mirrored = linear.determinant() < 0.0;
    for (unsigned i = 0; i < node->mNumMeshes; ++i) {
      const unsigned mesh_index = node->mMeshes[i];
      if (mesh_index >= scene.mNumMeshes) {
        throw InputError(prefix + "corrupt: node " + node_name +
                         " references sub-mesh " + std::to_string(mesh_index) +
                         " of " + std::to_string(scene.mNumMeshes));
      }
      placed[mesh_index] = 1;
      if (!selected[mesh_index]) continue;
      const aiMesh& mesh = *scene.mMeshes[mesh_index];
      const std::string mesh_name = Quoted(mesh.mName.C_Str());
      if (mesh.mNumVertices > 0 && mesh.mVertices == nullptr) {
        throw InputError(prefix + "corrupt: sub-mesh " + mesh_name +
                         " has no vertex array");
      }
      const int64_t base = raw.mesh.num_vertices();
      if (base + static_cast<int64_t>(mesh.mNumVertices) >
          std::numeric_limits<int32_t>::max()) {
        throw InputError(prefix + "holds more than 2^31 - 1 vertices");
      }
      for (unsigned v = 0; v < mesh.mNumVertices; ++v) {
        const aiVector3D& p = mesh.mVertices[v];
        const Vec3 q = linear * Vec3(p.x, p.y, p.z) + offset;
        if (!q.allFinite()) {
          throw InputError(prefix + "corrupt: sub-mesh " + mesh_name +
                           " vertex " + std::to_string(v) +
                           " has a non-finite coordinate");
        }
        raw.mesh.vertices.push_back(q);
      }
      for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
        const aiFace& face = mesh.mFaces[f];
        if (face.mNumIndices != 3) {
          // Triangulation leaves only points and lines here.
          ++raw.skipped_primitives;
          continue;
        }
        if (face.mIndices == nullptr) {
          throw InputError(prefix + "corrupt: sub-mesh " + mesh_name +
                           " face " + std::to_string(f) + " has no indices");
        }
        Triangle tri;
        for (int corner = 0; corner < 3; ++corner) {
          const unsigned index = face.mIndices[corner];
          if (index >= mesh.mNumVertices) {
            throw InputError(prefix + "corrupt: sub-mesh " + mesh_name +
                             " face " + std::to_string(f) +
                             " refers to vertex " + std::to_string(index) +
                             " of " + std::to_string(mesh.mNumVertices));
          }
          tri[corner] = static_cast<int32_t>(base + index);
        }
        if (mirrored) std::swap(tri[1], tri[2]);
        raw.mesh.triangles.push_back(tri);
      }
    }
    for (unsigned c = node->mNumChildren; c-- > 0;) {
      const aiNode* child = node->mChildren[c];
      if (child == nullptr) {
        throw InputError(prefix + "corrupt: node " + node_name +
                         " has a null child");
      }
      stack.emplace_back(child, to_file * ToEigen(child->mTransformation));
    }
  }
  for (unsigned i = 0; i < scene.mNumMeshes; ++i) {
    if (selected[i] && !placed[i]) ++raw.unplaced_submeshes;
  }
  return raw;
}

}  // namespace

bool MeshLoadOptions::IsValid(std::string* error) const {
  const auto fail = [&](const std::string& message) {
    if (error != nullptr) *error = message;
    return false;
  };
  if (!std::isfinite(scale) || scale <= 0.0) {
    return fail("scale = " + FormatNumber(scale) +
                ": must be finite and > 0 (file units to metres, e.g. 0.001 "
                "for millimetres)");
  }
  const Eigen::Matrix4d& m = transform.matrix();
  if (!m.allFinite()) {
    return fail("transform: must be finite");
  }
  const Eigen::Matrix3d r = transform.linear();
  const double orthonormality =
      (r.transpose() * r - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (orthonormality > 1e-6 || r.determinant() <= 0.0 ||
      (m.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff() >
          1e-12) {
    return fail(
        "transform: must be rigid (a rotation, determinant +1, and a "
        "translation); put unit changes in `scale`");
  }
  if (crop_box.has_value()) {
    const Aabb& box = *crop_box;
    if (box.min.hasNaN() || box.max.hasNaN()) {
      return fail("crop_box: must not hold NaN (infinite bounds are fine)");
    }
    if (box.IsEmpty()) {
      return fail("crop_box " + FormatBox(box) +
                  ": is empty (needs min <= max on every axis)");
    }
  }
  std::string cleaning_error;
  if (!cleaning.IsValid(&cleaning_error)) {
    return fail("cleaning: " + cleaning_error);
  }
  return true;
}

LoadedMesh LoadMesh(const std::string& path, const MeshLoadOptions& options) {
  const std::string prefix = "mesh file " + Quoted(path) + ": ";
  std::string error;
  if (!options.IsValid(&error)) {
    throw InputError(prefix + "invalid load options: " + error);
  }
  CheckFile(path, prefix);
  CheckFileStructure(path, prefix);

  Assimp::Importer importer;
  // Keep the file's own axes (see mesh_loader.h) and its human-given names.
  // SetProperty* returns whether the key existed before; nothing to check.
  importer.SetPropertyBool(AI_CONFIG_IMPORT_COLLADA_IGNORE_UP_DIRECTION, true);
  importer.SetPropertyBool(AI_CONFIG_IMPORT_COLLADA_USE_COLLADA_NAMES, true);
  const aiScene* scene = nullptr;
  const auto refused = [&] {
    const char* reason = importer.GetErrorString();
    return InputError(
        prefix + "cannot be read as a mesh (corrupt, or a format " +
        "assimp does not know): " +
        (reason != nullptr && reason[0] != '\0' ? reason : "no reason given"));
  };
  try {
    // No JoinIdenticalVertices: our own weld is exact, deterministic and
    // counted. ValidateDataStructure rejects inconsistent scenes.
    scene = importer.ReadFile(path, aiProcess_ValidateDataStructure);
    if (scene == nullptr) throw refused();
    // Triangulation after the readers' primitive-type flags are made exact
    // and faces without corners refused: on corrupt PLY files assimp's
    // reader flags a mesh as holding polygons when no face has more than
    // three corners (or faces have none), and its triangulation then aborts
    // the process on an ai_assert (fuzz regressions
    // mesh_ply_fuzzer/abort_*.ply). Its validation checks only that each
    // face's type is among the flags.
    for (unsigned i = 0; scene->mMeshes != nullptr && i < scene->mNumMeshes;
         ++i) {
      if (scene->mMeshes[i] != nullptr) {
        ExactPrimitiveTypes(scene->mMeshes[i], i, prefix);
      }
    }
    scene = importer.ApplyPostProcessing(aiProcess_Triangulate);
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {
    throw InputError(prefix + "cannot be read as a mesh: " + e.what());
  }
  if (scene == nullptr) throw refused();
  if ((scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE) != 0) {
    throw InputError(prefix + "is incomplete (assimp flagged the scene)");
  }
  if (scene->mRootNode == nullptr || scene->mNumMeshes == 0 ||
      scene->mMeshes == nullptr) {
    throw InputError(prefix + "holds no meshes");
  }

  LoadedMesh loaded;
  loaded.path = path;
  for (unsigned i = 0; i < scene->mNumMeshes; ++i) {
    if (scene->mMeshes[i] == nullptr) {
      throw InputError(prefix + "corrupt: sub-mesh " + std::to_string(i) +
                       " is null");
    }
    loaded.submesh_names.emplace_back(scene->mMeshes[i]->mName.C_Str());
  }
  std::vector<uint8_t> selected(scene->mNumMeshes, options.submeshes.empty());
  for (const std::string& wanted : options.submeshes) {
    bool found = false;
    for (unsigned i = 0; i < scene->mNumMeshes; ++i) {
      if (loaded.submesh_names[i] == wanted) {
        selected[i] = 1;
        found = true;
      }
    }
    if (!found) {
      throw InputError(
          prefix + "has no sub-mesh named " + Quoted(wanted) +
          "; its sub-meshes are: " + NameList(loaded.submesh_names));
    }
  }

  RawMesh raw = GatherTriangles(*scene, selected, prefix);
  if (raw.skipped_primitives > 0) {
    loaded.warnings.push_back("skipped " +
                              std::to_string(raw.skipped_primitives) +
                              " point and line primitives (only triangles are "
                              "kept)");
  }
  if (raw.unplaced_submeshes > 0) {
    loaded.warnings.push_back("ignored " +
                              std::to_string(raw.unplaced_submeshes) +
                              " sub-meshes that no scene node places");
  }
  if (raw.mesh.empty()) {
    throw InputError(
        prefix + "holds no triangles" +
        (options.submeshes.empty()
             ? std::string()
             : " in the sub-meshes " + NameList(options.submeshes)) +
        (raw.skipped_primitives > 0
             ? " (only " + std::to_string(raw.skipped_primitives) +
                   " points and lines)"
             : std::string()));
  }
  TriangleMesh& mesh = raw.mesh;
  mesh.Transform(options.transform, options.scale);

  if (options.crop_box.has_value()) {
    const Aabb& box = *options.crop_box;
    std::vector<Triangle> kept;
    kept.reserve(mesh.triangles.size());
    for (const Triangle& tri : mesh.triangles) {
      if (box.Contains(mesh.vertices[tri[0]]) &&
          box.Contains(mesh.vertices[tri[1]]) &&
          box.Contains(mesh.vertices[tri[2]])) {
        kept.push_back(tri);
      }
    }
    loaded.cropped_triangles =
        static_cast<int64_t>(mesh.triangles.size() - kept.size());
    if (kept.empty()) {
      throw InputError(
          prefix + "the crop box " + FormatBox(box) + " keeps none of its " +
          std::to_string(mesh.triangles.size()) + " triangles, which span " +
          FormatBox(mesh.Bounds()) + " after scale and transform");
    }
    mesh.triangles = std::move(kept);
  }

  loaded.welded_topology = ComputeTopology(
      WeldVertices(mesh, options.cleaning.weld_tolerance, nullptr));
  loaded.mesh = CleanMesh(mesh, options.cleaning, &loaded.cleaning);
  if (loaded.mesh.empty()) {
    throw InputError(prefix + "all of its " +
                     std::to_string(loaded.cleaning.input_triangles) +
                     " triangles are degenerate (a repeated vertex, or an "
                     "area at most min_triangle_area = " +
                     FormatNumber(options.cleaning.min_triangle_area) +
                     " m^2)");
  }
  loaded.topology = ComputeTopology(loaded.mesh);
  loaded.warnings = TopologyWarnings(loaded.topology);
  return loaded;
}

std::string LoadedMesh::Report() const {
  std::string text = "mesh file " + Quoted(path) + ": " +
                     std::to_string(submesh_names.size()) + " sub-mesh" +
                     (submesh_names.size() == 1 ? "" : "es") + " (" +
                     NameList(submesh_names) + ")\n";
  if (cropped_triangles > 0) {
    text += "  crop: dropped " + std::to_string(cropped_triangles) +
            " triangles outside the crop box\n";
  }
  text += "  cleaning: " + cleaning.OneLine() + "\n";
  text += "  as read (welded): " + welded_topology.OneLine() + "\n";
  text += "  cleaned: " + topology.OneLine() + "\n";
  for (const std::string& warning : warnings) {
    text += "  warning: " + warning + "\n";
  }
  return text;
}

}  // namespace coverwalk
