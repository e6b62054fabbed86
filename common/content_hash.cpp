#include "common/content_hash.h"

#include <fstream>
#include <sstream>
#include <stdexcept>

namespace gibench {

ContentHasher::ContentHasher() : state_(XXH3_createState()) {
  if (state_ == nullptr) throw std::bad_alloc();
  XXH3_64bits_reset(state_);
}

ContentHasher::~ContentHasher() {
  XXH3_freeState(state_);
}

void ContentHasher::add_bytes(const void* data, size_t size) {
  XXH3_64bits_update(state_, data, size);
}

void ContentHasher::add(std::string_view text) {
  add(static_cast<uint64_t>(text.size()));
  add_bytes(text.data(), text.size());
}

void ContentHasher::add(double value) {
  add_bytes(&value, sizeof value);
}
void ContentHasher::add(uint64_t value) {
  add_bytes(&value, sizeof value);
}
void ContentHasher::add(const vec3& v) {
  add_bytes(&v[0], 3 * sizeof(float));
}

std::string ContentHasher::hex() const {
  char text[17];
  std::snprintf(text, sizeof text, "%016llx",
                static_cast<unsigned long long>(XXH3_64bits_digest(state_)));
  return text;
}

std::string hash_bytes(std::string_view bytes) {
  ContentHasher hasher;
  hasher.add_bytes(bytes.data(), bytes.size());
  return hasher.hex();
}

std::string hash_file(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + file.string());
  ContentHasher hasher;
  char buffer[1 << 16];
  while (in) {
    in.read(buffer, sizeof buffer);
    hasher.add_bytes(buffer, static_cast<size_t>(in.gcount()));
  }
  return hasher.hex();
}

namespace {

void add_shapes(ContentHasher& h, const std::vector<Shape>& shapes) {
  h.add(static_cast<uint64_t>(shapes.size()));
  for (const Shape& s : shapes) {
    h.add(static_cast<uint64_t>(s.kind));
    h.add(static_cast<uint64_t>(s.material));
    h.add(s.emission);
    h.add(static_cast<uint64_t>(s.two_sided_emission));
    if (s.kind == ShapeKind::Sphere) {
      h.add(s.sphere.center);
      h.add(static_cast<double>(s.sphere.radius));
      continue;
    }
    if (s.kind == ShapeKind::Torus) {
      h.add(s.torus.center);
      h.add(static_cast<double>(s.torus.major_radius));
      h.add(static_cast<double>(s.torus.minor_radius));
      continue;
    }
    h.add(static_cast<uint64_t>(s.mesh.positions.size()));
    h.add_bytes(s.mesh.positions.data(), s.mesh.positions.size() * sizeof(vec3));
    h.add(static_cast<uint64_t>(s.mesh.normals.size()));
    h.add_bytes(s.mesh.normals.data(), s.mesh.normals.size() * sizeof(vec3));
    h.add(static_cast<uint64_t>(s.mesh.triangles.size()));
    h.add_bytes(s.mesh.triangles.data(), s.mesh.triangles.size() * sizeof(glm::uvec3));
  }
}

}  // namespace

std::string scene_content_hash(const Scene& scene) {
  ContentHasher h;
  h.add(std::string_view("gibench scene content v1"));
  // A scene rendered in a shifted frame hashes its origin too; with the world origin (every
  // scene near it) the hash is that of the file's own coordinates.
  if (scene.world_origin != dvec3(0.0)) {
    h.add(std::string_view("render frame origin"));
    h.add_bytes(&scene.world_origin[0], sizeof(dvec3));
  }
  const CameraDesc& c = scene.camera;
  h.add(c.position);
  h.add(c.direction);
  h.add(c.up);
  for (float v : {c.image_distance, c.left, c.right, c.top, c.bottom})
    h.add(static_cast<double>(v));
  h.add(static_cast<uint64_t>(c.width));
  h.add(static_cast<uint64_t>(c.height));
  h.add(static_cast<uint64_t>(scene.materials.size()));
  for (const Material& m : scene.materials) {
    h.add(static_cast<uint64_t>(m.kind));
    h.add(m.albedo);
    h.add(static_cast<double>(m.ior));
    // Only the rough kinds have a roughness: the other materials' hashes stay as they were.
    if (m.kind == MaterialKind::RoughConductor || m.kind == MaterialKind::RoughDielectric)
      h.add(static_cast<double>(m.roughness));
  }
  add_shapes(h, scene.shapes);
  h.add(static_cast<uint64_t>(scene.prototypes.size()));
  for (const Prototype& p : scene.prototypes) add_shapes(h, p.shapes);
  h.add(static_cast<uint64_t>(scene.instances.size()));
  for (const Instance& i : scene.instances) {
    h.add(static_cast<uint64_t>(i.prototype));
    h.add_bytes(&i.object_to_world[0][0], 16 * sizeof(float));
  }
  h.add(static_cast<uint64_t>(scene.point_lights.size()));
  for (const PointLight& l : scene.point_lights) {
    h.add(l.position);
    h.add(l.intensity);
  }
  h.add(static_cast<uint64_t>(scene.directional_lights.size()));
  for (const DirectionalLight& l : scene.directional_lights) {
    h.add(l.direction);
    h.add(l.irradiance);
  }
  h.add(scene.background);
  h.add(std::string_view(scene.metadata.reference_algorithm));
  return h.hex();
}

}  // namespace gibench
