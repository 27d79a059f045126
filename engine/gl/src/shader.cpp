#include "atmoglobe/gl/shader.hpp"

#include <fmt/format.h>
#include <unistd.h>
#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <regex>
#include <unordered_set>
#include <sstream>

#include "atmoglobe/core/parse.hpp"
#include "gl_internal.hpp"

namespace atmo::gl {

namespace fs = std::filesystem;

namespace {

Result<std::string> readText(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return makeError(fmt::format("shader {}: cannot open file", path.string()));
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

struct Expander {
  const fs::path& root;
  PreprocessedSource out;
  std::vector<fs::path> stack;
  std::vector<fs::path> done;

  static std::vector<std::string> lines(const std::string& text) {
    std::vector<std::string> v;
    std::string line;
    std::istringstream in(text);
    while (std::getline(in, line)) v.push_back(line);
    return v;
  }

  Status expand(const fs::path& path, const std::vector<std::string>* defines) {
    const fs::path canonical = fs::weakly_canonical(path);
    if (std::find(stack.begin(), stack.end(), canonical) != stack.end())
      return makeError(fmt::format("shader {}: #include cycle", path.string()));
    if (std::find(done.begin(), done.end(), canonical) != done.end()) return Ok{};
    auto text = readText(path);
    if (!text) return text.error();
    stack.push_back(canonical);
    const int index = int(out.files.size());
    out.files.push_back(fs::relative(path, root).generic_string());
    // GLSL ≥ 3.30 gives the line after `#line L F` the number L (C semantics).
    if (defines == nullptr) out.text += fmt::format("#line 1 {}\n", index);

    static const std::regex includeRe(R"re(^\s*#\s*include\s+"([^"]+)"\s*$)re");
    static const std::regex versionRe(R"(^\s*#\s*version\b.*)");
    const auto src = lines(*text);
    bool versionSeen = false;
    for (std::size_t i = 0; i < src.size(); ++i) {
      const std::string& line = src[i];
      const int lineNo = int(i) + 1;
      std::smatch m;
      if (std::regex_match(line, versionRe)) {
        if (defines == nullptr)
          return makeError(fmt::format("shader {}:{}: #version in an included file",
                                       out.files[std::size_t(index)], lineNo));
        out.text += line + "\n";
        for (const auto& d : *defines) {
          const auto eq = d.find('=');
          out.text += eq == std::string::npos
                          ? "#define " + d + "\n"
                          : "#define " + d.substr(0, eq) + " " + d.substr(eq + 1) + "\n";
        }
        out.text += fmt::format("#line {} {}\n", lineNo + 1, index);
        versionSeen = true;
      } else if (std::regex_match(line, m, includeRe)) {
        fs::path target = path.parent_path() / m[1].str();
        if (!fs::exists(target)) target = root / m[1].str();
        if (!fs::exists(target))
          return makeError(fmt::format("shader {}:{}: #include \"{}\" not found",
                                       out.files[std::size_t(index)], lineNo, m[1].str()));
        if (auto s = expand(target, nullptr); !s) return s;
        out.text += fmt::format("#line {} {}\n", lineNo + 1, index);
      } else {
        out.text += line + "\n";
      }
    }
    if (defines != nullptr && !versionSeen)
      return makeError(
          fmt::format("shader {}: missing #version line", out.files[std::size_t(index)]));
    stack.pop_back();
    done.push_back(canonical);
    return Ok{};
  }
};

// A compiled stage and the names of the loose uniforms its source declares (block members are
// not set by name, so they are not listed).
struct Stage {
  Object<ShaderTraits> shader;
  std::unordered_set<std::string> uniforms;
};

std::unordered_set<std::string> declaredUniforms(const std::string& source) {
  static const std::regex declaration(R"(\buniform\s+\w+\s+(\w+)\s*[;\[])");
  std::unordered_set<std::string> names;
  for (auto it = std::sregex_iterator(source.begin(), source.end(), declaration);
       it != std::sregex_iterator(); ++it)
    names.insert((*it)[1].str());
  return names;
}

Result<Stage> compileStage(GLenum stage, const fs::path& root, const std::string& file,
                           const std::vector<std::string>& defines) {
  auto source = preprocessShader(root, file, defines);
  if (!source) return source.error();
  Object<ShaderTraits> shader(glCreateShader(stage));
  const char* text = source->text.c_str();
  glShaderSource(shader.name(), 1, &text, nullptr);
  glCompileShader(shader.name());
  GLint ok = GL_FALSE;
  glGetShaderiv(shader.name(), GL_COMPILE_STATUS, &ok);
  if (ok != GL_TRUE) {
    GLint length = 0;
    glGetShaderiv(shader.name(), GL_INFO_LOG_LENGTH, &length);
    std::string log(std::size_t(std::max(length, 1)), '\0');
    glGetShaderInfoLog(shader.name(), length, nullptr, log.data());
    log.resize(std::strlen(log.c_str()));
    std::string mapped = mapShaderLog(log, source->files);
    while (!mapped.empty() && (mapped.back() == '\n' || mapped.back() == ' ')) mapped.pop_back();
    std::replace(mapped.begin(), mapped.end(), '\n', ';');
    return makeError(fmt::format("shader {}: compile failed: {}", file, mapped));
  }
  return Stage{std::move(shader), declaredUniforms(source->text)};
}

Result<Program> link(const std::vector<const Stage*>& stages, const std::string& label) {
  std::unordered_set<std::string> declared;
  for (const Stage* stage : stages) declared.insert(stage->uniforms.begin(), stage->uniforms.end());
  Program program(glCreateProgram(), std::move(declared));
  for (const Stage* stage : stages) glAttachShader(program.name(), stage->shader.name());
  glLinkProgram(program.name());
  for (const Stage* stage : stages) glDetachShader(program.name(), stage->shader.name());
  GLint ok = GL_FALSE;
  glGetProgramiv(program.name(), GL_LINK_STATUS, &ok);
  if (ok != GL_TRUE) {
    GLint length = 0;
    glGetProgramiv(program.name(), GL_INFO_LOG_LENGTH, &length);
    std::string log(std::size_t(std::max(length, 1)), '\0');
    glGetProgramInfoLog(program.name(), length, nullptr, log.data());
    log.resize(std::strlen(log.c_str()));
    std::replace(log.begin(), log.end(), '\n', ';');
    return makeError(fmt::format("shader program {}: link failed: {}", label, log));
  }
  return program;
}

}  // namespace

Result<PreprocessedSource> preprocessShader(const fs::path& root, const std::string& file,
                                            const std::vector<std::string>& defines) {
  Expander e{root, {}, {}, {}};
  if (auto s = e.expand(root / file, &defines); !s) return s.error();
  return std::move(e.out);
}

std::string mapShaderLog(const std::string& log, const std::vector<std::string>& files) {
  static const std::regex mesa(R"(^(\d+):(\d+)\((\d+)\))");
  static const std::regex nvidia(R"(^(\d+)\((\d+)\))");
  std::istringstream in(log);
  std::string line, out;
  auto fileName = [&](const std::string& number) {
    const auto i = parseInteger(number);  // a driver's log: never trusted to fit
    return i && *i >= 0 && std::size_t(*i) < files.size() ? files[std::size_t(*i)] : number;
  };
  while (std::getline(in, line)) {
    std::smatch m;
    if (std::regex_search(line, m, mesa))
      line = fileName(m[1].str()) + ":" + m[2].str() + ":" + m[3].str() + m.suffix().str();
    else if (std::regex_search(line, m, nvidia))
      line = fileName(m[1].str()) + ":" + m[2].str() + m.suffix().str();
    out += line + "\n";
  }
  return out;
}

Result<Program> ShaderLibrary::graphics(const std::string& vertexFile,
                                        const std::string& fragmentFile,
                                        const std::vector<std::string>& defines) const {
  auto vs = compileStage(GL_VERTEX_SHADER, root_, vertexFile, defines);
  if (!vs) return vs.error();
  auto fsh = compileStage(GL_FRAGMENT_SHADER, root_, fragmentFile, defines);
  if (!fsh) return fsh.error();
  return link({&vs.value(), &fsh.value()}, vertexFile + " + " + fragmentFile);
}

Result<Program> ShaderLibrary::graphicsWithGeometry(const std::string& vertexFile,
                                        const std::string& geometryFile,
                                        const std::string& fragmentFile,
                                        const std::vector<std::string>& defines) const {
  auto vs = compileStage(GL_VERTEX_SHADER, root_, vertexFile, defines);
  if (!vs) return vs.error();
  auto gs = compileStage(GL_GEOMETRY_SHADER, root_, geometryFile, defines);
  if (!gs) return gs.error();
  auto fsh = compileStage(GL_FRAGMENT_SHADER, root_, fragmentFile, defines);
  if (!fsh) return fsh.error();
  return link({&vs.value(), &gs.value(), &fsh.value()},
              vertexFile + " + " + geometryFile + " + " + fragmentFile);
}

Result<Program> ShaderLibrary::compute(const std::string& file,
                                       const std::vector<std::string>& defines) const {
  auto cs = compileStage(GL_COMPUTE_SHADER, root_, file, defines);
  if (!cs) return cs.error();
  return link({&cs.value()}, file);
}

fs::path ShaderLibrary::defaultRoot() {
  if (const char* env = std::getenv("ATMOGLOBE_SHADER_DIR"); env != nullptr && *env != '\0')
    return env;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path installed = exe.parent_path().parent_path() / "share" / "atmoglobe" / "shaders";
    if (fs::is_directory(installed, ec)) return installed;
  }
  return ATMO_SOURCE_SHADER_DIR;
}

}  // namespace atmo::gl
