// "obj_mesh": a triangle mesh from a Wavefront OBJ file (tinyobjloader) with its MTL materials.
// Each material becomes one surface; its `map_Kd` image (PNG or JPEG, converted to grey as
// OpenCV's imread did: io/texture_image_file.h) is the texture, repeated outside [0, 1]; a
// material without one gets a 1 x 1 texture of its Kd grey. Faces without texture coordinates
// sample the texture's centre. Polygons are triangulated.

#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "Eigen/Geometry"
#include "absl/strings/str_cat.h"
#include "base/status_macros.h"
#include "io/texture_image_file.h"
#include "plugins/registry.h"
#include "tiny_obj_loader.h"
#include "world/world.h"

namespace visim {
namespace {

// The files Load reads besides the .obj, found as it finds them (tinyobjloader's own `mtllib`
// rules, without building the mesh): each material library the .obj names and each of its
// materials' map_Kd image.
std::vector<std::string> MaterialFiles(const std::string& obj_file) {
  // Records what the loader asks for, and reads it as the loader would.
  class Recorder : public tinyobj::MaterialReader {
   public:
    explicit Recorder(std::string dir) : dir_(std::move(dir)), reader_(dir_) {}
    bool operator()(const std::string& name, std::vector<tinyobj::material_t>* materials,
                    std::map<std::string, int>* names, std::string* warning,
                    std::string* error) override {
      files.push_back(InDir(name));
      const size_t before = materials->size();
      const bool read = reader_(name, materials, names, warning, error);
      for (size_t m = before; m < materials->size(); ++m) {
        const std::string& texture = (*materials)[m].diffuse_texname;
        if (!texture.empty()) files.push_back(InDir(texture));
      }
      return read;
    }
    std::vector<std::string> files;

   private:
    std::string InDir(const std::string& name) const {
      return dir_.empty() ? name : dir_ + "/" + name;
    }
    std::string dir_;
    tinyobj::MaterialFileReader reader_;
  };
  std::ifstream obj(obj_file);
  if (!obj) return {};
  Recorder recorder(std::filesystem::path(obj_file).parent_path().string());
  std::string warning, error;
  tinyobj::LoadObjWithCallback(obj, tinyobj::callback_t(), nullptr, &recorder, &warning, &error);
  return recorder.files;
}

// A face's vertex (and texture coordinate, if it has one) must be among the file's: the message
// counts as the file does (1-based; `f` is after triangulation).
absl::Status CheckFaceIndex(const std::string& file, const std::string& shape, size_t f,
                            const tinyobj::index_t& index, const tinyobj::attrib_t& attrib) {
  const auto check = [&](int i, size_t count, const char* what, const char* lines) {
    if (i >= 0 && static_cast<size_t>(i) < count) return absl::OkStatus();
    return absl::InvalidArgumentError(
        absl::StrCat(file, ": shape \"", shape, "\" face ", f, " (after triangulation) uses ", what,
                     " ", static_cast<int64_t>(i) + 1, ", and the file has ", count, " ", lines));
  };
  VISIM_RETURN_IF_ERROR(
      check(index.vertex_index, attrib.vertices.size() / 3, "vertex", "vertices (v lines)"));
  if (index.texcoord_index < 0) return absl::OkStatus();  // none given
  return check(index.texcoord_index, attrib.texcoords.size() / 2, "texture coordinate",
               "texture coordinates (vt lines)");
}

struct ObjWorldParams {
  std::string file;
  Eigen::Matrix4d T_GM = Eigen::Matrix4d::Identity();
  double scale = 1.0;
  template <typename V>
  void Fields(V& v) {
    v("file", file,
      Field()
          .Required()
          .InputPathNaming(&MaterialFiles)
          .Doc("the .obj file, its .mtl and images beside it (relative: to the scene file's "
               "folder)"));
    v("T_GM", T_GM, Field().Doc("pose of the mesh frame M in G, 4x4 rows"));
    v("scale", scale, Field().Positive().Doc("mesh units to metres, applied before T_GM"));
  }
};

uint8_t GreyOf(const tinyobj::real_t rgb[3]) {
  const double grey = 0.299 * rgb[0] + 0.587 * rgb[1] + 0.114 * rgb[2];
  return static_cast<uint8_t>(std::clamp(grey, 0.0, 1.0) * 255.0 + 0.5);
}

class ObjWorld : public World {
 public:
  using Params = ObjWorldParams;
  static absl::StatusOr<std::unique_ptr<ObjWorld>> Create(const Params& params) {
    std::unique_ptr<ObjWorld> world(new ObjWorld());
    absl::Status status = world->Load(params);
    if (!status.ok()) return status;
    return world;
  }

 private:
  absl::Status Load(const Params& p) {
    tinyobj::ObjReaderConfig config;
    config.triangulate = true;
    config.vertex_color = false;
    config.mtl_search_path = std::filesystem::path(p.file).parent_path().string();
    tinyobj::ObjReader reader;
    if (!reader.ParseFromFile(p.file, config)) {
      return absl::InvalidArgumentError(
          absl::StrCat(p.file, ": cannot read the OBJ file: ", reader.Error()));
    }
    const tinyobj::attrib_t& attrib = reader.GetAttrib();
    const auto& materials = reader.GetMaterials();
    // One texture per material, plus a mid-grey one for faces without a material.
    for (size_t m = 0; m < materials.size(); ++m) {
      const tinyobj::material_t& mat = materials[m];
      if (mat.diffuse_texname.empty()) {
        textures_.emplace_back(1, 1, std::vector<uint8_t>{GreyOf(mat.diffuse)},
                               Texture::Wrap::kRepeat);
        continue;
      }
      const std::string image_file = config.mtl_search_path + "/" + mat.diffuse_texname;
      absl::StatusOr<GrayImage> image = ReadTextureImageAsGray(image_file);
      if (!image.ok()) {
        return absl::InvalidArgumentError(
            absl::StrCat(p.file, ": material \"", mat.name, "\": ", image.status().message()));
      }
      textures_.emplace_back(image->width, image->height, std::move(image->pixels),
                             Texture::Wrap::kRepeat);
    }
    const int untextured = static_cast<int>(textures_.size());
    textures_.emplace_back(1, 1, std::vector<uint8_t>{128}, Texture::Wrap::kRepeat);

    const Eigen::Matrix3d R = p.T_GM.topLeftCorner<3, 3>() * p.scale;
    const Eigen::Vector3d t = p.T_GM.topRightCorner<3, 1>();
    std::map<int, size_t> surface_of_material;
    for (const tinyobj::shape_t& shape : reader.GetShapes()) {
      const auto& mesh = shape.mesh;
      for (size_t f = 0; f < mesh.num_face_vertices.size(); ++f) {
        if (mesh.num_face_vertices[f] != 3) {
          return absl::InvalidArgumentError(
              absl::StrCat(p.file, ": shape \"", shape.name, "\" face ", f, " is not a triangle"));
        }
        const int material = mesh.material_ids[f];
        const int texture = material >= 0 ? material : untextured;
        auto [it, added] = surface_of_material.emplace(texture, surfaces_.size());
        if (added) {
          Surface s;
          s.name = material >= 0 ? materials[material].name : "untextured";
          s.texture = texture;
          surfaces_.push_back(std::move(s));
        }
        Surface& s = surfaces_[it->second];
        std::array<uint32_t, 3> tri;
        std::array<Eigen::Vector2f, 3> st;
        for (int k = 0; k < 3; ++k) {
          const tinyobj::index_t index = mesh.indices[3 * f + k];
          // tinyobjloader keeps an index past the file's lists as it is.
          VISIM_RETURN_IF_ERROR(CheckFaceIndex(p.file, shape.name, f, index, attrib));
          const Eigen::Vector3d v(attrib.vertices[3 * index.vertex_index],
                                  attrib.vertices[3 * index.vertex_index + 1],
                                  attrib.vertices[3 * index.vertex_index + 2]);
          tri[k] = static_cast<uint32_t>(s.vertices.size());
          s.vertices.push_back((R * v + t).cast<float>());
          st[k] = index.texcoord_index >= 0
                      ? Eigen::Vector2f(attrib.texcoords[2 * index.texcoord_index],
                                        1.0f - attrib.texcoords[2 * index.texcoord_index + 1])
                      : Eigen::Vector2f(0.5f, 0.5f);
        }
        s.triangles.push_back(tri);
        s.st.push_back(st);
      }
    }
    if (surfaces_.empty()) return absl::InvalidArgumentError(absl::StrCat(p.file, ": no faces"));
    Finish();
    return absl::OkStatus();
  }
};

}  // namespace
}  // namespace visim

VISIM_REGISTER_PLUGIN(visim::World, visim::ObjWorld, "obj_mesh",
                      "a triangle mesh from an OBJ file, textured by its MTL images");
