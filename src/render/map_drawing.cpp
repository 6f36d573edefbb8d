// The voxel map: upload (Renderer::setMap) and drawing (Renderer::Impl::drawMap) with chunk and
// direction culling, shader variants and the side faces' row colour table.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "gl_api.hpp"
#include "renderer_impl.hpp"
#include "voxbench/render/color.hpp"

namespace voxbench::render {
namespace {

// The six planes (a, b, c, d; inside when a x + b y + c z + d >= 0) of a view-projection's
// frustum (Gribb-Hartmann).
std::array<glm::dvec4, 6> frustumPlanes(const glm::mat4& viewProj) {
  const glm::dmat4 m(viewProj);
  auto row = [&](int r) { return glm::dvec4(m[0][r], m[1][r], m[2][r], m[3][r]); };
  return {row(3) + row(0), row(3) - row(0), row(3) + row(1),
          row(3) - row(1), row(3) + row(2), row(3) - row(2)};
}

// False when `box` lies entirely outside one of `planes` (conservative: true may still be out).
bool intersectsFrustum(const std::array<glm::dvec4, 6>& planes, const core::Aabb& box) {
  for (const glm::dvec4& p : planes) {
    const double x = p.x >= 0 ? box.max.x : box.min.x;
    const double y = p.y >= 0 ? box.max.y : box.min.y;
    const double z = p.z >= 0 ? box.max.z : box.min.z;
    if (p.x * x + p.y * y + p.z * z + p.w < 0) return false;
  }
  return true;
}

}  // namespace

core::Status Renderer::setMap(const VoxelMesh& mesh) {
  Impl& m = *impl_;
  GLint maxTexels = 0;
  gl::GetIntegerv(GL_MAX_TEXTURE_BUFFER_SIZE, &maxTexels);
  if (mesh.quadCount() > static_cast<std::size_t>(maxTexels)) {
    return core::Error{"the map mesh has " + std::to_string(mesh.quadCount()) +
                       " quads, more than the GL driver's texture buffer limit of " +
                       std::to_string(maxTexels) + "; use --cut-z or a coarser level of detail"};
  }
  m.mapQuads = Buffer::create();
  gl::BindBuffer(GL_TEXTURE_BUFFER, m.mapQuads.id());
  // An empty buffer store is not a valid texture buffer on every driver: keep one quad.
  const VoxelQuad none{0, 0, 0, 0};
  gl::BufferData(GL_TEXTURE_BUFFER,
                 static_cast<GLsizeiptr>(std::max<std::size_t>(1, mesh.quadCount()) * sizeof(VoxelQuad)),
                 mesh.empty() ? &none : mesh.quads.data(), GL_STATIC_DRAW);
  m.mapQuadTexture = Texture::create();
  gl::BindTexture(GL_TEXTURE_BUFFER, m.mapQuadTexture.id());
  gl::TexBuffer(GL_TEXTURE_BUFFER, GL_RGBA16UI, m.mapQuads.id());
  gl::BindTexture(GL_TEXTURE_BUFFER, 0);
  gl::BindBuffer(GL_TEXTURE_BUFFER, 0);
  m.mapChunks = mesh.chunks;
  m.mapQuadCount = mesh.quadCount();
  m.mapBounds = mesh.bounds;
  m.mapResolution = mesh.resolution > 0 ? mesh.resolution : 0.1;
  m.mapOrigin = mesh.origin;
  m.mapBytes = mesh.memoryBytes();
  m.stats.mapTriangles = mesh.triangleCount();
  m.stats.mapTrianglesDrawn = 0;
  return gl::checkError("uploading the map mesh");
}

// Draws the map direction by direction. Chunks outside the frustum are skipped, and so is
// every direction bucket whose faces all face away from the camera: a +x face at x = X is
// front-facing only when the eye's x > X (perspective) or the view looks along -x
// (orthographic). Both tests are exact or conservative, so the image is that of drawing
// everything with back-face culling. Visible chunks are drawn nearest first.
//
// Shader variants: top and bottom faces take their colour from the vertex shader, and chunks
// whose cells are provably at most kEdgeFreePixels on screen skip the cell-edge code, whose
// term is exactly 0 below 4 pixels (voxel.frag). The bound: a one-pixel step on screen moves at
// least 1 / M metres on a face, where M = focal * sqrt(1 + tx^2 + ty^2) / depth is the largest
// magnification at that depth (tx, ty: the frustum's half-angle tangents), so the in-plane
// cell coordinates change by at least 1 / (M * resolution) per pixel on x and on y together,
// and voxel.frag's cellPixels is at most M * resolution.
void Renderer::Impl::drawMap(const Scene& scene, const Camera& camera, const glm::mat4& viewProj,
                             const glm::vec3& lightDir) {
  constexpr double kEdgeFreePixels = 3.6;  // < 4, the margin covers finite differences
  std::array<float, 27> cmap{};
  for (std::size_t i = 0; i < kViridisPoints.size(); ++i) {
    cmap[i * 3] = kViridisPoints[i].r, cmap[i * 3 + 1] = kViridisPoints[i].g,
             cmap[i * 3 + 2] = kViridisPoints[i].b;
  }
  const double zMin = std::isnan(scene.style.colorMinZ) ? mapBounds.min.z : scene.style.colorMinZ;
  const double zMax = std::isnan(scene.style.colorMaxZ) ? mapBounds.max.z : scene.style.colorMaxZ;
  updateRowColors(zMin, zMax);
  auto setCommon = [&](ShaderProgram& p) {
    p.set("uViewProj", viewProj);
    gl::Uniform3fv(p.uniform("uColormap"), 9, cmap.data());
    p.set("uHeightRange", glm::vec2(static_cast<float>(zMin), static_cast<float>(zMax)));
    p.set("uLightDir", lightDir);
    p.set("uResolution", static_cast<float>(mapResolution));
    p.set("uOrigin", static_cast<float>(mapOrigin));
    p.set("uEdgeStrength", scene.style.edgeStrength);
    p.set("uPixelScale", static_cast<float>(scale));
    p.set("uQuads", 0);
    p.set("uRowColors", 1);
    p.set("uRowBase", rowBase);
    p.set("uRowCount", rowCount);
  };
  std::array<std::array<bool, 2>, 2> programReady{};
  gl::ActiveTexture(GL_TEXTURE1);
  gl::BindTexture(GL_TEXTURE_BUFFER, rowColorTexture.id());
  gl::ActiveTexture(GL_TEXTURE0);
  gl::BindTexture(GL_TEXTURE_BUFFER, mapQuadTexture.id());
  gl::BindVertexArray(mapVao.id());

  const bool perspective = camera.projection == Projection::kPerspective;
  const glm::dvec3 eye = camera.eye;
  const glm::dvec3 forward = glm::normalize(camera.target - camera.eye);
  const auto planes = frustumPlanes(viewProj);
  visibleChunks.clear();
  for (std::uint32_t c = 0; c < mapChunks.size(); ++c) {
    if (intersectsFrustum(planes, mapChunks[c].bounds)) visibleChunks.push_back(c);
  }
  // Per visible chunk: the sort key (distance of its centre, or depth when orthographic) and
  // whether its cells may be drawn larger than kEdgeFreePixels.
  const double aspect = static_cast<double>(frame.width) / frame.height;
  const double tanY = std::tan(glm::radians(camera.fovYDeg) / 2);
  const double focalPx = 0.5 * frame.height / tanY;
  const double spread = std::sqrt(1.0 + tanY * tanY * (1.0 + aspect * aspect));
  chunkKeys.resize(mapChunks.size());
  chunkEdges.resize(mapChunks.size());
  for (std::uint32_t c : visibleChunks) {
    const core::Aabb& b = mapChunks[c].bounds;
    const glm::dvec3 centre((b.min.x + b.max.x) / 2, (b.min.y + b.max.y) / 2, (b.min.z + b.max.z) / 2);
    chunkKeys[c] = perspective ? glm::dot(centre - eye, centre - eye) : glm::dot(centre - eye, forward);
    double cellPixels =
        static_cast<double>(frame.height) / std::max(camera.orthoHeight, 1e-9) * mapResolution;
    if (perspective) {
      double depth = std::numeric_limits<double>::infinity();
      for (int i = 0; i < 8; ++i) {
        const glm::dvec3 corner(i & 1 ? b.max.x : b.min.x, i & 2 ? b.max.y : b.min.y,
                                i & 4 ? b.max.z : b.min.z);
        depth = std::min(depth, glm::dot(corner - eye, forward));
      }
      cellPixels =
          depth > 1e-9 ? focalPx * spread * mapResolution / depth : std::numeric_limits<double>::infinity();
    }
    chunkEdges[c] = scene.style.edgeStrength > 0.0f && !(cellPixels <= kEdgeFreePixels);
  }
  std::sort(visibleChunks.begin(), visibleChunks.end(),
            [&](std::uint32_t a, std::uint32_t b) { return chunkKeys[a] < chunkKeys[b]; });

  // Directions most facing the camera first: their faces are the ones most often in front,
  // so fewer fragments behind them are shaded.
  std::array<int, kFaceDirections> directions{};
  std::array<double, kFaceDirections> facingKey{};
  for (int d = 0; d < kFaceDirections; ++d) {
    directions[d] = d;
    facingKey[d] = ((d & 1) == 0 ? 1.0 : -1.0) * forward[d >> 1];  // most negative: most facing
  }
  std::stable_sort(directions.begin(), directions.end(),
                   [&](int a, int b) { return facingKey[a] < facingKey[b]; });
  std::size_t drawn = 0;
  for (const int d : directions) {
    const int axis = d >> 1;
    const bool positive = (d & 1) == 0;
    for (auto& list : drawLists) list.clear();
    for (std::uint32_t c : visibleChunks) {
      const VoxelChunk& chunk = mapChunks[c];
      if (chunk.count[d] == 0) continue;
      // The faces' planes lie within the chunk's bounds along the axis.
      const double lo = axis == 0 ? chunk.bounds.min.x : axis == 1 ? chunk.bounds.min.y : chunk.bounds.min.z;
      const double hi = axis == 0 ? chunk.bounds.max.x : axis == 1 ? chunk.bounds.max.y : chunk.bounds.max.z;
      const bool facing = perspective ? (positive ? eye[axis] > lo : eye[axis] < hi)
                                      : (positive ? forward[axis] < 0 : forward[axis] > 0);
      if (!facing) continue;
      DrawList& list = drawLists[chunkEdges[c] ? 1 : 0];
      for (std::uint32_t q = chunk.first[d], end = chunk.first[d] + chunk.count[d]; q < end;
           q += kPatternQuads) {
        const std::uint32_t n = std::min(kPatternQuads, end - q);
        list.counts.push_back(static_cast<GLsizei>(6 * n));
        list.offsets.push_back(nullptr);
        list.baseVertices.push_back(static_cast<GLint>(4 * q));
        drawn += n;
      }
    }
    const int uAxis = faceUAxis(axis), vAxis = faceVAxis(axis);
    glm::vec3 normal(0.0f), plane(0.0f), axisU(0.0f), axisV(0.0f);
    normal[axis] = positive ? 1.0f : -1.0f;
    plane[axis] = positive ? 1.0f : 0.0f;
    axisU[uAxis] = 1.0f;
    axisV[vAxis] = 1.0f;
    const bool rightHanded = ((uAxis + 1) % 3) == vAxis;
    const int flat = axis == 2 ? 1 : 0;
    for (int edges = 0; edges < 2; ++edges) {
      const DrawList& list = drawLists[edges];
      if (list.counts.empty()) continue;
      ShaderProgram& p = voxelPrograms[flat][edges];
      p.use();
      if (!programReady[flat][edges]) setCommon(p), programReady[flat][edges] = true;
      p.set("uNormal", normal);
      // voxel.frag's hemisphere plus key light of this direction's faces.
      p.set("uLight",
            0.38f + 0.22f * (0.5f + 0.5f * normal.z) + 0.5f * std::max(glm::dot(normal, lightDir), 0.0f));
      p.set("uPlane", plane);
      p.set("uAxisU", axisU);
      p.set("uAxisV", axisV);
      p.set("uSwapUV", rightHanded != positive ? 1 : 0);
      gl::MultiDrawElementsBaseVertex(GL_TRIANGLES, list.counts.data(), GL_UNSIGNED_SHORT,
                                      list.offsets.data(), static_cast<GLsizei>(list.counts.size()),
                                      list.baseVertices.data());
    }
  }
  stats.mapTrianglesDrawn = 2 * drawn;
  gl::ActiveTexture(GL_TEXTURE1);
  gl::BindTexture(GL_TEXTURE_BUFFER, 0);
  gl::ActiveTexture(GL_TEXTURE0);
  gl::BindTexture(GL_TEXTURE_BUFFER, 0);
}

void Renderer::Impl::updateRowColors(double zMin, double zMax) {
  const std::array<double, 5> key{mapResolution, mapBounds.min.z, mapBounds.max.z, zMin, zMax};
  if (rowColorTexture && key == rowKey) return;
  rowKey = key;
  rowBase = static_cast<int>(std::floor(mapBounds.min.z / mapResolution + 0.5));
  rowCount = std::max(1, static_cast<int>(std::lround((mapBounds.max.z - mapBounds.min.z) / mapResolution)));
  const double span = std::max(zMax - zMin, 1e-6);
  std::vector<float> rgba(4 * static_cast<std::size_t>(rowCount));
  for (int r = 0; r < rowCount; ++r) {
    const Color c = viridis(((rowBase + r + 0.5) * mapResolution - zMin) / span);
    const auto i = 4 * static_cast<std::size_t>(r);
    rgba[i] = c.r, rgba[i + 1] = c.g, rgba[i + 2] = c.b, rgba[i + 3] = 1.0f;
  }
  if (!rowColors) rowColors = Buffer::create();
  gl::BindBuffer(GL_TEXTURE_BUFFER, rowColors.id());
  gl::BufferData(GL_TEXTURE_BUFFER, static_cast<GLsizeiptr>(rgba.size() * sizeof(float)), rgba.data(),
                 GL_DYNAMIC_DRAW);
  if (!rowColorTexture) rowColorTexture = Texture::create();
  gl::BindTexture(GL_TEXTURE_BUFFER, rowColorTexture.id());
  gl::TexBuffer(GL_TEXTURE_BUFFER, GL_RGBA32F, rowColors.id());
  gl::BindTexture(GL_TEXTURE_BUFFER, 0);
  gl::BindBuffer(GL_TEXTURE_BUFFER, 0);
}

}  // namespace voxbench::render
