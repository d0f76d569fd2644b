#include <glad/gl.h> // before any other GL header

#include "renderer.h"

#include "isubd/tools/names.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <stdexcept>
#include <string>

namespace isubd {
namespace viewer {

namespace {

const char* const kSurfaceVertexShader = R"(#version 330 core
layout(location = 0) in vec3 position;
layout(location = 1) in vec3 normal;
layout(location = 2) in vec3 du;
layout(location = 3) in vec3 dv;
uniform mat4 view;
uniform mat4 projection;
// Where the normal comes from: 0 the normal attribute (computed on the CPU); on the GPU
// path, with nothing read back, 1 du x dv of a limit table, 2 the area-weighted normals of
// the quads around the vertex, as the CPU computes them (Newell's normal per face).
uniform int normalSource;
uniform samplerBuffer positionTexels; // the positions, one float per texel
uniform isamplerBuffer firstFaces;    // per vertex: where its faces start in incidentFaces
uniform isamplerBuffer incidentFaces; // the quads around each vertex, in face order
uniform isamplerBuffer quadVertices;  // 4 vertices per quad
out vec3 viewPosition;
out vec3 viewNormal;
out vec3 worldNormal;
vec3 Position(int v) {
    return vec3(texelFetch(positionTexels, 3 * v).r, texelFetch(positionTexels, 3 * v + 1).r,
                texelFetch(positionTexels, 3 * v + 2).r);
}
vec3 FaceNormals(int vertex) {
    vec3 n = vec3(0.0);
    int end = texelFetch(firstFaces, vertex + 1).r;
    for (int k = texelFetch(firstFaces, vertex).r; k < end; ++k) {
        int f = texelFetch(incidentFaces, k).r;
        for (int j = 0; j < 4; ++j) {
            vec3 a = Position(texelFetch(quadVertices, 4 * f + j).r);
            vec3 b = Position(texelFetch(quadVertices, 4 * f + (j + 1) % 4).r);
            n += vec3((a.y - b.y) * (a.z + b.z), (a.z - b.z) * (a.x + b.x),
                      (a.x - b.x) * (a.y + b.y));
        }
    }
    return n;
}
void main() {
    vec3 nrm = normal;
    if (normalSource != 0) {
        // Unit, as the CPU's: the rasteriser interpolates what it is given.
        nrm = normalSource == 1 ? cross(du, dv) : FaceNormals(gl_VertexID);
        float len = length(nrm);
        nrm = len > 0.0 ? nrm / len : vec3(0.0);
    }
    vec4 p = view * vec4(position, 1.0);
    viewPosition = p.xyz;
    viewNormal = mat3(view) * nrm;
    worldNormal = nrm;
    gl_Position = projection * p;
}
)";

// Two-sided: the back faces of open meshes get a different tint, so that an inside-out
// patch is visible at a glance.
const char* const kSurfaceFragmentShader = R"(#version 330 core
in vec3 viewPosition;
in vec3 viewNormal;
in vec3 worldNormal;
uniform int isophotes;
uniform float stripes;
uniform mat3 toZUp; // world to the frame where z is up: the isophotes follow --up
out vec4 color;
void main() {
    vec3 n = normalize(viewNormal);
    vec3 w = normalize(toZUp * worldNormal);
    if (!gl_FrontFacing) { n = -n; w = -w; }
    vec3 v = normalize(-viewPosition);
    if (isophotes == 1) {
        // Isophotes: stripes of constant angle between the normal and a fixed direction.
        // A C^1 surface gives continuous stripes; a C^0 kink breaks them.
        float angle = acos(clamp(dot(w, normalize(vec3(0.3, -0.5, 0.8))), -1.0, 1.0));
        float t = stripes * angle / 3.14159265;
        float f = abs(fract(t) - 0.5) * 2.0;
        float width = max(fwidth(t) * 2.0, 1e-4);
        float band = smoothstep(0.5 - width, 0.5 + width, f);
        float diffuse = 0.55 + 0.45 * max(dot(n, v), 0.0);
        color = vec4(mix(vec3(0.08), vec3(0.97), band) * diffuse, 1.0);
        return;
    }
    vec3 base = gl_FrontFacing ? vec3(0.62, 0.68, 0.78) : vec3(0.78, 0.55, 0.45);
    vec3 key = normalize(vec3(0.4, 0.6, 0.7));
    vec3 fill = normalize(vec3(-0.6, -0.2, 0.4));
    float d = max(dot(n, key), 0.0) * 0.75 + max(dot(n, fill), 0.0) * 0.25;
    vec3 h = normalize(key + v);
    float s = pow(max(dot(n, h), 0.0), 48.0) * 0.35;
    color = vec4(base * (0.18 + 0.82 * d) + vec3(s), 1.0);
}
)";

const char* const kLineVertexShader = R"(#version 330 core
layout(location = 0) in vec3 position;
uniform mat4 view;
uniform mat4 projection;
uniform float pointSize;
void main() {
    gl_Position = projection * view * vec4(position, 1.0);
    gl_PointSize = pointSize;
}
)";

const char* const kLineFragmentShader = R"(#version 330 core
uniform vec4 lineColor;
out vec4 color;
void main() { color = lineColor; }
)";

// Throws with the info log when a shader or program did not compile or link.
template <typename GetStatus, typename GetLog>
void Check(GLuint object, GLenum status, GetStatus getStatus, GetLog getLog, const char* what) {
    GLint ok = 0;
    getStatus(object, status, &ok);
    if (!ok) {
        char log[2048] = {};
        getLog(object, GLsizei(sizeof log), nullptr, log);
        throw std::runtime_error(std::string(what) + " failed: " + log);
    }
}

GLuint CompileShader(GLenum type, const char* source) {
    const GLuint shader = glCreateShader(type);
    glShaderSource(shader, 1, &source, nullptr);
    glCompileShader(shader);
    try {
        Check(shader, GL_COMPILE_STATUS, glGetShaderiv, glGetShaderInfoLog, "shader compilation");
    } catch (...) {
        glDeleteShader(shader);
        throw;
    }
    return shader;
}

GLuint LinkProgram(const char* vertex, const char* fragment) {
    const GLuint vs = CompileShader(GL_VERTEX_SHADER, vertex);
    GLuint fs = 0;
    try {
        fs = CompileShader(GL_FRAGMENT_SHADER, fragment);
    } catch (...) {
        glDeleteShader(vs);
        throw;
    }
    const GLuint program = glCreateProgram();
    glAttachShader(program, vs);
    glAttachShader(program, fs);
    glLinkProgram(program);
    glDeleteShader(vs);
    glDeleteShader(fs);
    try {
        Check(program, GL_LINK_STATUS, glGetProgramiv, glGetProgramInfoLog, "shader link");
    } catch (...) {
        glDeleteProgram(program);
        throw;
    }
    return program;
}

// One vertex array: positions (and optionally normals) and an index buffer.
struct Geometry {
    GLuint vao = 0, positions = 0, normals = 0, indices = 0;
    GLsizei numIndices = 0;

    void Create(bool withNormals) {
        glGenVertexArrays(1, &vao);
        glGenBuffers(1, &positions);
        glGenBuffers(1, &indices);
        glBindVertexArray(vao);
        glBindBuffer(GL_ARRAY_BUFFER, positions);
        glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 0, nullptr);
        glEnableVertexAttribArray(0);
        if (withNormals) {
            glGenBuffers(1, &normals);
            glBindBuffer(GL_ARRAY_BUFFER, normals);
            glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 0, nullptr);
            glEnableVertexAttribArray(1);
        }
        glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, indices);
        glBindVertexArray(0);
    }
    void Destroy() {
        glDeleteBuffers(1, &positions);
        glDeleteBuffers(1, &indices);
        if (normals) {
            glDeleteBuffers(1, &normals);
        }
        glDeleteVertexArrays(1, &vao);
    }
    void SetIndices(const std::vector<unsigned>& values) {
        glBindVertexArray(vao);
        glBufferData(GL_ELEMENT_ARRAY_BUFFER, GLsizeiptr(values.size() * sizeof(unsigned)),
                     values.data(), GL_STATIC_DRAW);
        glBindVertexArray(0);
        numIndices = GLsizei(values.size());
    }
    static void SetData(GLuint buffer, const std::vector<float>& values) {
        glBindBuffer(GL_ARRAY_BUFFER, buffer);
        glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(values.size() * sizeof(float)), values.data(),
                     GL_DYNAMIC_DRAW);
    }
};

} // namespace

struct RenderTarget::Framebuffer {
    GLuint fbo = 0, color = 0, depth = 0;

    Framebuffer(int width, int height, int samples) {
        glGenFramebuffers(1, &fbo);
        glBindFramebuffer(GL_FRAMEBUFFER, fbo);
        glGenRenderbuffers(1, &color);
        glBindRenderbuffer(GL_RENDERBUFFER, color);
        glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_RGBA8, width, height);
        glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, color);
        glGenRenderbuffers(1, &depth);
        glBindRenderbuffer(GL_RENDERBUFFER, depth);
        glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_DEPTH_COMPONENT24, width,
                                         height);
        glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth);
        const bool complete = glCheckFramebufferStatus(GL_FRAMEBUFFER) == GL_FRAMEBUFFER_COMPLETE;
        glBindFramebuffer(GL_FRAMEBUFFER, 0);
        if (!complete) {
            Delete();
            throw std::runtime_error("incomplete " + std::to_string(width) + "x" +
                                     std::to_string(height) + " framebuffer with " +
                                     std::to_string(samples) + " samples");
        }
    }
    ~Framebuffer() { Delete(); }
    void Delete() {
        glDeleteRenderbuffers(1, &color);
        glDeleteRenderbuffers(1, &depth);
        glDeleteFramebuffers(1, &fbo);
        fbo = color = depth = 0;
    }
};

namespace {
// 4 samples where the driver has them (llvmpipe does; softpipe does not).
int GetNumSamples() {
    GLint maxSamples = 0;
    glGetIntegerv(GL_MAX_SAMPLES, &maxSamples);
    return maxSamples >= 4 ? 4 : 0;
}
} // namespace

RenderTarget::RenderTarget(int width, int height)
    : _width(width)
    , _height(height)
    , _multisampled(new Framebuffer(width, height, GetNumSamples()))
    , _resolved(new Framebuffer(width, height, 0)) {}

RenderTarget::~RenderTarget() = default;

void RenderTarget::Bind() {
    glBindFramebuffer(GL_FRAMEBUFFER, _multisampled->fbo);
}

void RenderTarget::Resolve() {
    glBindFramebuffer(GL_READ_FRAMEBUFFER, _multisampled->fbo);
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, _resolved->fbo);
    glBlitFramebuffer(0, 0, _width, _height, 0, 0, _width, _height, GL_COLOR_BUFFER_BIT,
                      GL_NEAREST);
}

Image RenderTarget::ReadImage() {
    Resolve();
    glBindFramebuffer(GL_FRAMEBUFFER, _resolved->fbo);
    return Renderer::ReadPixels(_width, _height);
}

void RenderTarget::BlitToScreen() {
    Resolve();
    glBindFramebuffer(GL_READ_FRAMEBUFFER, _resolved->fbo);
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, 0);
    glBlitFramebuffer(0, 0, _width, _height, 0, 0, _width, _height, GL_COLOR_BUFFER_BIT,
                      GL_NEAREST);
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
}

namespace {

const tools::NameTable<Shading> kShadingNames({{"smooth", Shading::Smooth},
                                               {"isophote", Shading::Isophote},
                                               {"none", Shading::None}});

} // namespace

Shading ParseShading(const std::string& name) {
    return kShadingNames.Parse("--shading", name);
}

const char* GetShadingName(Shading shading) {
    return kShadingNames.GetName(shading);
}

// The GPU path's face normals: the incidence of the refined quads, as texel buffers.
struct FaceIncidence {
    GLuint buffers[4] = {}, textures[4] = {}; // positions, firstFaces, incidentFaces, quads

    void Create() {
        glGenBuffers(4, buffers);
        glGenTextures(4, textures);
    }
    void Destroy() {
        glDeleteTextures(4, textures);
        glDeleteBuffers(4, buffers);
    }
    void SetTexels(int i, GLenum format, GLuint buffer) {
        glBindTexture(GL_TEXTURE_BUFFER, textures[i]);
        glTexBuffer(GL_TEXTURE_BUFFER, format, buffer);
        glBindTexture(GL_TEXTURE_BUFFER, 0);
    }
    void SetIndices(int i, const std::vector<int>& values) {
        glBindBuffer(GL_TEXTURE_BUFFER, buffers[i]);
        glBufferData(GL_TEXTURE_BUFFER, GLsizeiptr(values.size() * sizeof(int)), values.data(),
                     GL_STATIC_DRAW);
        glBindBuffer(GL_TEXTURE_BUFFER, 0);
        SetTexels(i, GL_R32I, buffers[i]);
    }
    // Quads only (every refined level); faces in increasing order around each vertex, the
    // order in which the CPU accumulates them.
    void Set(const std::vector<int>& quadVertices, int numVertices) {
        std::vector<int> first(std::size_t(numVertices) + 1, 0), faces(quadVertices.size());
        for (int v : quadVertices) {
            ++first[std::size_t(v) + 1];
        }
        for (std::size_t v = 0; v < std::size_t(numVertices); ++v) {
            first[v + 1] += first[v];
        }
        std::vector<int> next(first.begin(), first.end() - 1);
        for (std::size_t k = 0; k < quadVertices.size(); ++k) {
            faces[std::size_t(next[std::size_t(quadVertices[k])]++)] = int(k / 4);
        }
        SetIndices(1, first);
        SetIndices(2, faces);
        SetIndices(3, quadVertices);
    }
};

struct Renderer::Impl {
    GLuint surfaceProgram = 0, lineProgram = 0;
    Geometry surface, wire, cage, scatter;
    GLsizei numCagePoints = 0, numScatterPoints = 0;
    int normalSource = 0;
    FaceIncidence incidence;
};

Renderer::Renderer()
    : _impl(std::make_unique<Impl>()) {
    _impl->surfaceProgram = LinkProgram(kSurfaceVertexShader, kSurfaceFragmentShader);
    _impl->lineProgram = LinkProgram(kLineVertexShader, kLineFragmentShader);
    _impl->surface.Create(true);
    // The wireframe shares the surface's positions; only its indices differ.
    glGenVertexArrays(1, &_impl->wire.vao);
    glGenBuffers(1, &_impl->wire.indices);
    glBindVertexArray(_impl->wire.vao);
    glBindBuffer(GL_ARRAY_BUFFER, _impl->surface.positions);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 0, nullptr);
    glEnableVertexAttribArray(0);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, _impl->wire.indices);
    glBindVertexArray(0);
    _impl->cage.Create(false);
    _impl->scatter.Create(false);
    _impl->incidence.Create();
}

Renderer::~Renderer() {
    _impl->surface.Destroy();
    glDeleteBuffers(1, &_impl->wire.indices);
    glDeleteVertexArrays(1, &_impl->wire.vao);
    _impl->cage.Destroy();
    _impl->scatter.Destroy();
    _impl->incidence.Destroy();
    glDeleteProgram(_impl->surfaceProgram);
    glDeleteProgram(_impl->lineProgram);
}

void Renderer::UploadTopology(const ViewerModel& model) {
    _impl->surface.SetIndices(model.GetTriangles());
    _impl->wire.SetIndices(model.GetEdges());
    _impl->cage.SetIndices(model.GetCageEdges());
}

void Renderer::UploadPositions(const ViewerModel& model) {
    BindPositions(_impl->surface.positions, 0, 0);
    Geometry::SetData(_impl->surface.positions, model.GetPositions());
    Geometry::SetData(_impl->surface.normals, model.GetNormals());
    UploadCage(model);
}

void Renderer::UploadCage(const ViewerModel& model) {
    Geometry::SetData(_impl->cage.positions, model.GetCagePositions());
    _impl->numCagePoints = GLsizei(model.GetCagePositions().size() / 3);
    Geometry::SetData(_impl->scatter.positions, model.GetScatterPositions());
    _impl->numScatterPoints = GLsizei(model.GetScatterPositions().size() / 3);
}

void Renderer::BindPositions(unsigned positions, unsigned du, unsigned dv) {
    for (GLuint vao : {_impl->surface.vao, _impl->wire.vao}) {
        glBindVertexArray(vao);
        glBindBuffer(GL_ARRAY_BUFFER, positions);
        glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 0, nullptr);
    }
    glBindVertexArray(_impl->surface.vao);
    for (GLuint i : {2u, 3u}) {
        const GLuint buffer = i == 2 ? du : dv;
        if (buffer) {
            glBindBuffer(GL_ARRAY_BUFFER, buffer);
            glVertexAttribPointer(i, 3, GL_FLOAT, GL_FALSE, 0, nullptr);
            glEnableVertexAttribArray(i);
        } else {
            glDisableVertexAttribArray(i);
        }
    }
    glBindBuffer(GL_ARRAY_BUFFER, 0);
    glBindVertexArray(0);
    _impl->normalSource = du && dv ? 1 : 0;
}

void Renderer::UseGpuBuffers(const ViewerModel& model, unsigned positions, unsigned du,
                             unsigned dv) {
    BindPositions(positions, du, dv);
    if (!du || !dv) {
        const int numVertices =
            int(model.GetFaceVertices().empty() ? 0
                                                : *std::max_element(model.GetFaceVertices().begin(),
                                                                    model.GetFaceVertices().end()) +
                                                      1);
        _impl->incidence.Set(model.GetFaceVertices(), numVertices);
        _impl->incidence.SetTexels(0, GL_R32F, positions);
        _impl->normalSource = 2;
    }
    UploadCage(model);
}

void Renderer::Draw(const Camera& camera, int width, int height, const RenderSettings& settings) {
    glViewport(0, 0, width, height);
    glClearColor(0.96f, 0.96f, 0.95f, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LEQUAL);
    glEnable(GL_PROGRAM_POINT_SIZE);

    const Eigen::Matrix4f view = camera.GetView();
    const Eigen::Matrix4f projection = camera.GetProjection(double(width) / double(height));
    auto setMatrices = [&](GLuint program) {
        glUseProgram(program);
        glUniformMatrix4fv(glGetUniformLocation(program, "view"), 1, GL_FALSE, view.data());
        glUniformMatrix4fv(glGetUniformLocation(program, "projection"), 1, GL_FALSE,
                           projection.data());
    };

    if (settings.shading != Shading::None) {
        setMatrices(_impl->surfaceProgram);
        glUniform1i(glGetUniformLocation(_impl->surfaceProgram, "isophotes"),
                    settings.shading == Shading::Isophote ? 1 : 0);
        glUniform1f(glGetUniformLocation(_impl->surfaceProgram, "stripes"),
                    float(settings.stripes));
        // A signed permutation: its inverse is its transpose, and it maps normals exactly.
        Eigen::Matrix3f toZUp;
        for (int i = 0; i < 3; ++i) {
            toZUp.row(i) = camera.ToWorld(Eigen::Vector3d::Unit(i)).cast<float>().transpose();
        }
        glUniformMatrix3fv(glGetUniformLocation(_impl->surfaceProgram, "toZUp"), 1, GL_FALSE,
                           toZUp.data());
        const GLuint program = _impl->surfaceProgram;
        glUniform1i(glGetUniformLocation(program, "normalSource"), _impl->normalSource);
        const char* const samplers[] = {"positionTexels", "firstFaces", "incidentFaces",
                                        "quadVertices"};
        for (int i = 0; i < 4; ++i) {
            glActiveTexture(GLenum(GL_TEXTURE0 + i));
            glBindTexture(GL_TEXTURE_BUFFER, _impl->incidence.textures[i]);
            glUniform1i(glGetUniformLocation(program, samplers[i]), i);
        }
        glActiveTexture(GL_TEXTURE0);
        // Push the surface back so that lines on it win the depth test.
        glEnable(GL_POLYGON_OFFSET_FILL);
        glPolygonOffset(1.0f, 1.0f);
        glBindVertexArray(_impl->surface.vao);
        glDrawElements(GL_TRIANGLES, _impl->surface.numIndices, GL_UNSIGNED_INT, nullptr);
        glDisable(GL_POLYGON_OFFSET_FILL);
    }
    setMatrices(_impl->lineProgram);
    const GLint colorLocation = glGetUniformLocation(_impl->lineProgram, "lineColor");
    const GLint pointSizeLocation = glGetUniformLocation(_impl->lineProgram, "pointSize");
    if (settings.wireframe) {
        glUniform4f(colorLocation, 0.15f, 0.18f, 0.25f, 1.0f);
        glBindVertexArray(_impl->wire.vao);
        glDrawElements(GL_LINES, _impl->wire.numIndices, GL_UNSIGNED_INT, nullptr);
    }
    if (_impl->numScatterPoints > 0) {
        // Points on the limit surface (limit stencils at locations), hidden where it is.
        glEnable(GL_DEPTH_TEST);
        glBindVertexArray(_impl->scatter.vao);
        glUniform1f(pointSizeLocation, 4.0f);
        glUniform4f(colorLocation, 0.05f, 0.65f, 0.25f, 1.0f);
        glDrawArrays(GL_POINTS, 0, _impl->numScatterPoints);
    }
    if (settings.cage) {
        // Hidden parts of the cage faint, visible parts strong: an interpolating surface
        // passes through the cage's points, so the cage weaves in and out of it.
        glBindVertexArray(_impl->cage.vao);
        glUniform1f(pointSizeLocation, 5.0f);
        for (int pass = 0; pass < 2; ++pass) {
            const bool visible = pass == 1;
            if (visible) {
                glEnable(GL_DEPTH_TEST);
            } else {
                glDisable(GL_DEPTH_TEST);
            }
            const float fade = visible ? 0.0f : 0.6f;
            glUniform4f(colorLocation, 0.85f + 0.15f * fade * 0.5f, 0.35f + 0.6f * fade,
                        0.05f + 0.85f * fade, 1.0f);
            glDrawElements(GL_LINES, _impl->cage.numIndices, GL_UNSIGNED_INT, nullptr);
            glUniform4f(colorLocation, 0.7f + 0.3f * fade, 0.1f + 0.75f * fade, 0.0f + 0.85f * fade,
                        1.0f);
            glDrawArrays(GL_POINTS, 0, _impl->numCagePoints);
        }
    }
    glBindVertexArray(0);
}

Image Renderer::ReadPixels(int width, int height) {
    Image image;
    image.width = width;
    image.height = height;
    image.rgba.resize(std::size_t(width) * std::size_t(height) * 4);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    std::vector<std::uint8_t> bottomUp(image.rgba.size());
    glReadPixels(0, 0, width, height, GL_RGBA, GL_UNSIGNED_BYTE, bottomUp.data());
    const std::size_t row = std::size_t(width) * 4;
    for (int y = 0; y < height; ++y) {
        std::copy_n(&bottomUp[std::size_t(height - 1 - y) * row], row, image.GetRow(y));
    }
    return image;
}

} // namespace viewer
} // namespace isubd
