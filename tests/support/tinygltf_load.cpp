// Loads a .glb or .gltf file with tinygltf, an independent C++ glTF loader,
// and prints one JSON line of counts so tests can compare them with what vrz
// wrote. Exits 1 with tinygltf's error text on stderr when loading fails,
// 2 on bad usage.
//
// Build: g++ -O1 -std=c++17 [-I/usr/include/stb] tinygltf_load.cpp
// Without stb headers, define VRZ_NO_STB: images are then checked for a
// known signature instead of being decoded.

#define TINYGLTF_IMPLEMENTATION
#ifdef VRZ_NO_STB
#define TINYGLTF_NO_STB_IMAGE
#define TINYGLTF_NO_STB_IMAGE_WRITE
#else
// Debian's libstb-dev ships headers only as declarations plus a shared
// library; compiling the implementations here avoids linking it.
#define STB_IMAGE_IMPLEMENTATION
#define STB_IMAGE_WRITE_IMPLEMENTATION
#endif
#include <tiny_gltf.h>

#include <nlohmann/json.hpp>

#include <cstdio>
#include <iostream>
#include <string>

namespace {

bool EndsWith(const std::string &text, const std::string &suffix) {
  return text.size() >= suffix.size() && text.compare(text.size() - suffix.size(), suffix.size(), suffix) == 0;
}

#ifdef VRZ_NO_STB
// Keeps image bytes undecoded; accepts only PNG and JPEG signatures so a
// corrupt embedded image still fails the load.
bool KeepImageBytes(tinygltf::Image *image, const int, std::string *err, std::string *, int, int,
                    const unsigned char *bytes, int size, void *) {
  const bool png = size >= 8 && bytes[0] == 0x89 && bytes[1] == 'P' && bytes[2] == 'N' && bytes[3] == 'G';
  const bool jpeg = size >= 3 && bytes[0] == 0xFF && bytes[1] == 0xD8 && bytes[2] == 0xFF;
  if (!png && !jpeg) {
    if (err) *err += "image is neither PNG nor JPEG\n";
    return false;
  }
  image->image.assign(bytes, bytes + size);
  image->as_is = true;
  return true;
}
#endif

bool IsWebp(const unsigned char *bytes, int size) {
  return size >= 12 && bytes[0] == 'R' && bytes[1] == 'I' && bytes[2] == 'F' && bytes[3] == 'F' && bytes[8] == 'W' &&
         bytes[9] == 'E' && bytes[10] == 'B' && bytes[11] == 'P';
}

// stb decodes PNG and JPEG but not WebP (EXT_texture_webp): WebP images are
// kept undecoded after their signature is checked; the rest go to the default.
bool LoadImageOrKeepWebp(tinygltf::Image *image, const int index, std::string *err, std::string *warn, int width,
                         int height, const unsigned char *bytes, int size, void *user) {
  if (IsWebp(bytes, size)) {
    image->image.assign(bytes, bytes + size);
    image->as_is = true;
    return true;
  }
#ifdef VRZ_NO_STB
  return KeepImageBytes(image, index, err, warn, width, height, bytes, size, user);
#else
  return tinygltf::LoadImageData(image, index, err, warn, width, height, bytes, size, user);
#endif
}

}  // namespace

int main(int argc, char **argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s <file.glb|file.gltf>\n", argv[0]);
    return 2;
  }
  const std::string path = argv[1];
  tinygltf::TinyGLTF loader;
  loader.SetImageLoader(LoadImageOrKeepWebp, nullptr);
  tinygltf::Model model;
  std::string err;
  std::string warn;
  const bool binary = EndsWith(path, ".glb") || EndsWith(path, ".vrm");
  const bool loaded = binary ? loader.LoadBinaryFromFile(&model, &err, &warn, path)
                             : loader.LoadASCIIFromFile(&model, &err, &warn, path);
  if (!loaded) {
    std::fprintf(stderr, "tinygltf failed to load %s: %s\n", path.c_str(), err.empty() ? "(no message)" : err.c_str());
    return 1;
  }

  nlohmann::json counts;
  counts["nodes"] = model.nodes.size();
  counts["meshes"] = model.meshes.size();
  counts["skins"] = model.skins.size();
  counts["animations"] = model.animations.size();
  counts["accessors"] = model.accessors.size();
  counts["buffer_views"] = model.bufferViews.size();
  counts["buffers"] = model.buffers.size();
  counts["images"] = model.images.size();
  counts["textures"] = model.textures.size();
  counts["materials"] = model.materials.size();

  size_t primitives = 0;
  size_t position_vertices = 0;
  nlohmann::json morph_targets = nlohmann::json::array();
  for (const auto &mesh : model.meshes) {
    for (const auto &primitive : mesh.primitives) {
      ++primitives;
      morph_targets.push_back(primitive.targets.size());
      const auto position = primitive.attributes.find("POSITION");
      if (position != primitive.attributes.end() && position->second >= 0 &&
          static_cast<size_t>(position->second) < model.accessors.size()) {
        position_vertices += model.accessors[position->second].count;
      }
    }
  }
  counts["primitives"] = primitives;
  counts["morph_targets"] = morph_targets;
  counts["vertex_count"] = position_vertices;

  nlohmann::json skin_joints = nlohmann::json::array();
  for (const auto &skin : model.skins) skin_joints.push_back(skin.joints.size());
  counts["skin_joint_counts"] = skin_joints;

  size_t channels = 0;
  size_t samplers = 0;
  for (const auto &animation : model.animations) {
    channels += animation.channels.size();
    samplers += animation.samplers.size();
  }
  counts["channels"] = channels;
  counts["samplers"] = samplers;

  nlohmann::json images = nlohmann::json::array();
  for (const auto &image : model.images) {
    images.push_back({{"width", image.width}, {"height", image.height}, {"component", image.component}, {"decoded", !image.as_is}});
  }
  counts["image_sizes"] = images;
  counts["warnings"] = warn;
  std::cout << counts.dump() << std::endl;
  return 0;
}
