// Formats other than OFF/OBJ/PLY/STL: assimp's importers, through its C API
// opened on first use (io_assimp.h), run in a forked child process.

#include "mesh/io_assimp.h"

#include <cerrno>
#include <cstring>
#include <exception>
#include <limits>
#include <map>
#include <mutex>

#include <sys/wait.h>
#include <unistd.h>

#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <fmt/format.h>

#include "common/dynamic_library.h"
#include "mesh/io_detail.h"

namespace topomatch {

const char* const assimp_library = TOPOMATCH_ASSIMP_LIBRARY;

AssimpApi load_assimp(const std::string& library, const std::string& context) {
  // Never closed: scenes and the last error string live in the library.
  void* handle = open_library(
      library, context, "; formats other than OFF, OBJ, PLY and STL are read with assimp (Debian package libassimp5)");
  const std::string hint = ", so it is not a usable assimp (Debian package libassimp5)";
  AssimpApi api;
  TOPOMATCH_ASSIMP_FUNCTIONS(TOPOMATCH_RESOLVE_ENTRY_POINT)
  return api;
}

const AssimpApi& assimp(const std::string& context) {
  static const AssimpApi api = load_assimp(assimp_library, context);
  return api;
}

namespace detail {

bool assimp_supports(std::string_view extension, std::string_view context) {
  const AssimpApi& api = assimp(std::string(context));
  // aiIsExtensionSupported builds a whole Importer per call (~70 us), and
  // index asks about every file of a folder: answers are kept (a bounded few).
  static std::mutex mutex;
  static std::map<std::string, bool, std::less<>> known;
  const std::lock_guard lock(mutex);
  if (const auto it = known.find(extension); it != known.end()) return it->second;
  const bool supported = api.aiIsExtensionSupported(fmt::format(".{}", extension).c_str()) != AI_FALSE;
  if (known.size() < 256) known.emplace(extension, supported);
  return supported;
}

std::string assimp_extensions() {
  try {
    aiString list;
    assimp("mesh input").aiGetExtensionList(&list);
    return std::string(list.data, list.length);
  } catch (const InputError&) {
    return "";
  }
}

namespace {

void append_mesh(const aiScene& scene, unsigned index, const aiMatrix4x4& transform, TriMesh& mesh,
                 std::string_view name) {
  if (index >= scene.mNumMeshes || !scene.mMeshes[index]) throw_input_error(name, "scene refers to a missing mesh");
  const aiMesh& in = *scene.mMeshes[index];
  const std::size_t base = mesh.positions.size();
  if (base + in.mNumVertices > std::numeric_limits<std::uint32_t>::max())
    throw_input_error(name, "too many vertices for 32-bit indices");
  for (unsigned v = 0; v < in.mNumVertices; ++v) {
    const aiVector3D p = transform * in.mVertices[v];
    mesh.positions.push_back({static_cast<double>(p.x), static_cast<double>(p.y), static_cast<double>(p.z)});
  }
  for (unsigned f = 0; f < in.mNumFaces; ++f) {
    const aiFace& face = in.mFaces[f];
    if (face.mNumIndices != 3) continue;  // points and lines: no surface
    Triangle t{};
    for (int k = 0; k < 3; ++k) {
      if (face.mIndices[k] >= in.mNumVertices)
        throw_input_error(name, fmt::format("mesh {}: face {} vertex index {} out of range ({} vertices)", index, f,
                                            face.mIndices[k], in.mNumVertices));
      t[k] = static_cast<std::uint32_t>(base + face.mIndices[k]);
    }
    mesh.triangles.push_back(t);
  }
}

// Depth-first over the node tree; a mesh instanced by several nodes is added once per node.
void append_node(const aiScene& scene, const aiNode& node, const aiMatrix4x4& parent, TriMesh& mesh,
                 std::string_view name, int depth) {
  if (depth > 1000) throw_input_error(name, "scene graph is too deep");
  const aiMatrix4x4 transform = parent * node.mTransformation;
  for (unsigned m = 0; m < node.mNumMeshes; ++m) append_mesh(scene, node.mMeshes[m], transform, mesh, name);
  for (unsigned c = 0; c < node.mNumChildren; ++c)
    if (node.mChildren[c]) append_node(scene, *node.mChildren[c], transform, mesh, name, depth + 1);
}

std::string first_line(std::string s) {
  if (auto eol = s.find_first_of("\r\n"); eol != std::string::npos) s.resize(eol);
  return s.empty() ? std::string("unknown assimp error") : s;
}

// Not thread-safe: the C API keeps the last error in one global string.
TriMesh parse_in_process(const AssimpApi& api, std::span<const std::byte> bytes, std::string_view extension,
                         std::string_view name) {
  if (bytes.size() > std::numeric_limits<unsigned>::max())
    throw_input_error(name, fmt::format("too large for the assimp importer ({} bytes, at most 4 GiB)", bytes.size()));
  // Triangulate only: no welding, no degenerate removal, no validation that
  // silently drops data; clean_mesh does the cleaning, with counts.
  const std::string hint(extension);
  const aiScene* scene = nullptr;
  try {
    scene = api.aiImportFileFromMemory(reinterpret_cast<const char*>(bytes.data()), static_cast<unsigned>(bytes.size()),
                                       aiProcess_Triangulate, hint.c_str());
  } catch (const std::exception& e) {
    throw_input_error(name, fmt::format("assimp failed: {}", first_line(e.what())));
  }
  if (!scene) {
    const char* error = api.aiGetErrorString();
    throw_input_error(name, fmt::format("cannot read as .{}: {}", extension, first_line(error ? error : "")));
  }
  struct Release {
    const AssimpApi& api;
    const aiScene* scene;
    ~Release() { api.aiReleaseImport(scene); }
  } release{api, scene};
  TriMesh mesh;
  if (scene->mRootNode) {
    append_node(*scene, *scene->mRootNode, aiMatrix4x4(), mesh, name, 0);
  } else {
    // A scene without nodes: every mesh once, untransformed.
    for (unsigned m = 0; m < scene->mNumMeshes; ++m) append_mesh(*scene, m, aiMatrix4x4(), mesh, name);
  }
  return mesh;
}

// Without a child process (no pipe or fork), imports run one at a time.
TriMesh parse_in_this_process(const AssimpApi& api, std::span<const std::byte> bytes, std::string_view extension,
                              std::string_view name) {
  static std::mutex mutex;
  const std::lock_guard lock(mutex);
  return parse_in_process(api, bytes, extension, name);
}

bool write_all(int fd, const void* data, std::size_t size) {
  const char* p = static_cast<const char*>(data);
  while (size > 0) {
    ssize_t n = ::write(fd, p, size);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    p += n;
    size -= static_cast<std::size_t>(n);
  }
  return true;
}

template <class T>
bool take(std::span<const char>& in, T* out, std::size_t count) {
  const std::size_t bytes = sizeof(T) * count;
  if (in.size() < bytes) return false;
  if (bytes == 0) return true;  // out may be an empty vector's null data(): memcpy wants valid pointers
  std::memcpy(out, in.data(), bytes);
  in = in.subspan(bytes);
  return true;
}

}  // namespace

// assimp's importers are only as robust as assimp: fuzzing found garbage that
// makes some of them abort or corrupt memory. They run in a forked child, so
// that a crash there becomes an InputError here; the child sends the mesh back
// through a pipe: u8 status, then u64 counts and the arrays, or a message.
TriMesh parse_with_assimp(std::span<const std::byte> bytes, std::string_view extension, std::string_view name) {
  // Loaded here, before the fork: the child inherits the mapping.
  const AssimpApi& api = assimp(std::string(name));
  int fds[2];
  if (::pipe(fds) != 0) return parse_in_this_process(api, bytes, extension, name);
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(fds[0]);
    ::close(fds[1]);
    return parse_in_this_process(api, bytes, extension, name);
  }
  if (pid == 0) {
    // The only thread here: no lock (another thread may have held it at the fork).
    ::close(fds[0]);
    bool ok = true;
    try {
      const TriMesh mesh = parse_in_process(api, bytes, extension, name);
      const std::uint8_t status = 0;
      const std::uint64_t counts[2] = {mesh.positions.size(), mesh.triangles.size()};
      ok = write_all(fds[1], &status, 1) && write_all(fds[1], counts, sizeof counts) &&
           write_all(fds[1], mesh.positions.data(), sizeof(Vec3) * mesh.positions.size()) &&
           write_all(fds[1], mesh.triangles.data(), sizeof(Triangle) * mesh.triangles.size());
    } catch (const std::exception& e) {
      const std::uint8_t status = 1;
      const std::string message = e.what();
      const std::uint64_t size = message.size();
      ok = write_all(fds[1], &status, 1) && write_all(fds[1], &size, sizeof size) &&
           write_all(fds[1], message.data(), message.size());
    }
    ::close(fds[1]);
    ::_exit(ok ? 0 : 1);
  }
  ::close(fds[1]);
  std::vector<char> reply;
  char buffer[1 << 16];
  for (;;) {
    ssize_t n = ::read(fds[0], buffer, sizeof buffer);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    reply.insert(reply.end(), buffer, buffer + n);
  }
  ::close(fds[0]);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {}
  if (WIFSIGNALED(status))
    throw_input_error(
        name, fmt::format("the assimp importer for .{} crashed on this file (signal {})", extension, WTERMSIG(status)));
  std::span<const char> in(reply);
  std::uint8_t kind = 2;
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0 || !take(in, &kind, 1) || kind > 1)
    throw_input_error(name, fmt::format("the assimp importer for .{} failed on this file", extension));
  if (kind == 1) {
    std::uint64_t size = 0;
    if (!take(in, &size, 1) || size != in.size()) throw_input_error(name, "the assimp importer failed");
    throw InputError(std::string(in.data(), in.size()));
  }
  std::uint64_t counts[2] = {0, 0};
  if (!take(in, counts, 2)) throw_input_error(name, "the assimp importer returned a truncated mesh");
  TriMesh mesh;
  if (counts[0] > in.size() / sizeof(Vec3) || counts[1] > in.size() / sizeof(Triangle))
    throw_input_error(name, "the assimp importer returned a truncated mesh");
  mesh.positions.resize(counts[0]);
  mesh.triangles.resize(counts[1]);
  if (!take(in, mesh.positions.data(), counts[0]) || !take(in, mesh.triangles.data(), counts[1]) || !in.empty())
    throw_input_error(name, "the assimp importer returned a truncated mesh");
  return mesh;
}

}  // namespace detail

}  // namespace topomatch
