#pragma once
/** @file
 * Shaders are files (docs/ARCHITECTURE.md, convention 9): loaded from shaders/, with a small `#include "x"`
 * preprocessor, variants by `#define`, and compiler logs mapped back to the real file and line.
 */
#include <filesystem>
#include <string>
#include <vector>

#include "atmoglobe/core/result.hpp"
#include "atmoglobe/gl/objects.hpp"

namespace atmo::gl {

/** @brief One stage's source after #include expansion. */
struct PreprocessedSource {
  std::string text;                ///< GLSL with `#line L F` markers, F indexing files
  std::vector<std::string> files;  ///< source-string number → path relative to the root
};

/**
 * @brief Expands `#include "name"` (relative to the including file, then to @p root; each file at
 * most once, cycles are errors) and inserts `#define`s (NAME or NAME=VALUE) after `#version`.
 */
Result<PreprocessedSource> preprocessShader(const std::filesystem::path& root,
                                            const std::string& file,
                                            const std::vector<std::string>& defines = {});

/**
 * @brief Rewrites a compiler log's "F:L(C)" (Mesa) and "F(L)" (NVIDIA) locations, where F is a
 * source-string number, as "path:L".
 */
std::string mapShaderLog(const std::string& log, const std::vector<std::string>& files);

/** @brief Builds programs from the files of one shader folder. */
class ShaderLibrary {
 public:
  explicit ShaderLibrary(std::filesystem::path root) : root_(std::move(root)) {}
  /**
   * @brief The shader folder to use: $ATMOGLOBE_SHADER_DIR, else ../share/atmoglobe/shaders next
   * to the executable (an install), else the source tree's shaders/.
   */
  static std::filesystem::path defaultRoot();

  /** @brief Compiles and links a vertex + fragment program. */
  Result<Program> graphics(const std::string& vertexFile, const std::string& fragmentFile,
                           const std::vector<std::string>& defines = {}) const;
  /** @brief Compiles and links a vertex + geometry + fragment program. */
  Result<Program> graphicsWithGeometry(const std::string& vertexFile,
                                       const std::string& geometryFile,
                           const std::string& fragmentFile,
                           const std::vector<std::string>& defines = {}) const;
  /** @brief Compiles and links a compute program. */
  Result<Program> compute(const std::string& file,
                          const std::vector<std::string>& defines = {}) const;

  const std::filesystem::path& root() const { return root_; }

 private:
  std::filesystem::path root_;
};

}  // namespace atmo::gl
