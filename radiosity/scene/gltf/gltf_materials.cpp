#include <algorithm>
#include <array>
#include <cmath>
#include <compare>
#include <cstring>
#include <map>
#include <memory>
#include <set>

#include "radiosity/scene/gltf/gltf_reading.h"

namespace rad::gltf {

namespace {

double srgb_to_linear(double encoded) {
  return encoded <= 0.04045 ? encoded / 12.92 : std::pow((encoded + 0.055) / 1.055, 2.4);
}

WrapMode wrap_mode(int gltf_wrap) {
  switch (gltf_wrap) {
    case TINYGLTF_TEXTURE_WRAP_CLAMP_TO_EDGE:
      return WrapMode::ClampToEdge;
    case TINYGLTF_TEXTURE_WRAP_MIRRORED_REPEAT:
      return WrapMode::MirroredRepeat;
    default:
      return WrapMode::Repeat;
  }
}

std::string describe_material(const tinygltf::Material& material, std::size_t index) {
  return material.name.empty() ? "material " + std::to_string(index)
                               : "material \"" + material.name + "\"";
}

// Colour textures are stored sRGB-encoded (glTF requires it for base colour and emission); the
// solver works in linear light. Alpha is dropped: elements are opaque.
std::vector<glm::vec3> linear_texels(const GltfFile& file, const DecodedImage& image,
                                     const std::string& what) {
  const std::size_t bytes_per_channel = image.bits == 16 ? 2 : 1;
  const std::size_t channels = static_cast<std::size_t>(std::max(image.channels, 0));
  const std::size_t texel_count = static_cast<std::size_t>(image.width) * image.height;
  if ((image.bits != 8 && image.bits != 16) || channels == 0 || channels > 4 || !image.pixels) {
    file.refuse(what + " decoded to an unexpected pixel layout (" + std::to_string(image.bits) +
                " bits, " + std::to_string(channels) + " channels); save it as 8-bit RGB PNG");
  }
  static const std::array<float, 256> kByteToLinear = [] {
    std::array<float, 256> table{};
    for (int i = 0; i < 256; ++i) table[i] = static_cast<float>(srgb_to_linear(i / 255.0));
    return table;
  }();
  auto channel = [&](std::size_t texel, std::size_t c) {
    const unsigned char* at = image.pixels.get() + (texel * channels + c) * bytes_per_channel;
    if (bytes_per_channel == 1) return kByteToLinear[*at];
    std::uint16_t value;
    std::memcpy(&value, at, sizeof value);
    return static_cast<float>(srgb_to_linear(value / 65535.0));
  };
  std::vector<glm::vec3> texels(texel_count);
  for (std::size_t t = 0; t < texel_count; ++t) {
    // One or two channels are grey (with alpha); three or four are RGB (with alpha).
    texels[t] = channels >= 3 ? glm::vec3(channel(t, 0), channel(t, 1), channel(t, 2))
                              : glm::vec3(channel(t, 0));
  }
  return texels;
}

// A factor glTF bounds to [0, 1]; a reflectance above 1 would let bounces add energy.
glm::dvec3 unit_factor(const GltfFile& file, const std::vector<double>& values,
                       glm::dvec3 if_absent, const std::string& what) {
  if (values.empty()) return if_absent;
  if (values.size() < 3) {
    file.refuse(what + " has " + std::to_string(values.size()) + " numbers, fewer than RGB; " +
                "fix the material and re-export");
  }
  glm::dvec3 factor(values[0], values[1], values[2]);
  for (int c = 0; c < 3; ++c) {
    if (!std::isfinite(factor[c]) || factor[c] < 0.0 || factor[c] > 1.0 + 1e-6) {
      file.refuse(what + " has component " + std::to_string(factor[c]) +
                  " outside [0, 1]; fix the material and re-export");
    }
  }
  return glm::clamp(factor, 0.0, 1.0);
}

double emissive_strength(const GltfFile& file, const tinygltf::Material& material,
                         const std::string& what) {
  const auto extension = material.extensions.find("KHR_materials_emissive_strength");
  if (extension == material.extensions.end() || !extension->second.IsObject()) return 1.0;
  const tinygltf::Value& strength = extension->second.Get("emissiveStrength");
  if (!strength.IsNumber()) return 1.0;
  const double value = strength.GetNumberAsDouble();
  if (!std::isfinite(value) || value < 0.0) {
    file.refuse(what + " has emissiveStrength " + std::to_string(value) +
                ", which must be a finite number >= 0; fix the material and re-export");
  }
  return value;
}

// The material's KHR_materials_transmission object, or nullptr without the extension.
const tinygltf::Value* transmission_extension(const tinygltf::Material& material) {
  const auto extension = material.extensions.find("KHR_materials_transmission");
  if (extension == material.extensions.end() || !extension->second.IsObject()) return nullptr;
  return &extension->second;
}

// KHR_materials_transmission's transmissionFactor (0 without the extension).
double transmission_factor(const GltfFile& file, const tinygltf::Material& material,
                           const std::string& what) {
  const tinygltf::Value* extension = transmission_extension(material);
  if (!extension) return 0.0;
  const tinygltf::Value& factor = extension->Get("transmissionFactor");
  const double value = factor.IsNumber() ? factor.GetNumberAsDouble() : 0.0;
  if (!std::isfinite(value) || value < 0.0 || value > 1.0) {
    file.refuse(what + " has transmissionFactor " + std::to_string(value) +
                ", which must be a number in [0, 1]; fix the material and re-export");
  }
  return value;
}

// KHR_materials_transmission's transmissionTexture as the textureInfo tinygltf parses for core
// textures (it leaves extensions' objects as JSON values); index -1 where there is none.
tinygltf::TextureInfo transmission_texture_info(const GltfFile& file,
                                                const tinygltf::Material& material,
                                                const std::string& what) {
  tinygltf::TextureInfo info;
  const tinygltf::Value* extension = transmission_extension(material);
  if (!extension || !extension->Has("transmissionTexture")) return info;
  const tinygltf::Value& texture = extension->Get("transmissionTexture");
  const tinygltf::Value& index = texture.Get("index");
  const tinygltf::Value& set = texture.Get("texCoord");
  if (!texture.IsObject() || !index.IsInt() || (texture.Has("texCoord") && !set.IsInt())) {
    file.refuse(what + " has a transmissionTexture that is not a texture reference (an object " +
                "with an integer index); re-export the file");
  }
  info.index = index.GetNumberAsInt();
  if (texture.Has("texCoord")) info.texCoord = set.GetNumberAsInt();
  const tinygltf::Value& extensions = texture.Get("extensions");
  if (extensions.IsObject()) {
    for (const std::string& name : extensions.Keys()) info.extensions[name] = extensions.Get(name);
  }
  return info;
}

// The numbers of a JSON array of `length` numbers in an extension, or `if_absent` when missing.
std::vector<double> numbers(const GltfFile& file, const tinygltf::Value& object, const char* key,
                            std::vector<double> if_absent, const std::string& what) {
  if (!object.Has(key)) return if_absent;
  const tinygltf::Value& array = object.Get(key);
  if (!array.IsArray() || array.ArrayLen() != if_absent.size()) {
    file.refuse(what + " has a `" + key + "` that is not " + std::to_string(if_absent.size()) +
                " numbers; fix the texture transform and re-export");
  }
  std::vector<double> values;
  for (std::size_t i = 0; i < array.ArrayLen(); ++i) {
    const tinygltf::Value& number = array.Get(static_cast<int>(i));
    if (!number.IsNumber() || !std::isfinite(number.GetNumberAsDouble())) {
      file.refuse(what + " has a `" + key + "` that is not " + std::to_string(if_absent.size()) +
                  " finite numbers; fix the texture transform and re-export");
    }
    values.push_back(number.GetNumberAsDouble());
  }
  return values;
}

// The texture coordinates a texture reference reads: its texCoord set, with KHR_texture_transform
// (offset, rotation, scale and a texCoord override) applied as the extension defines it,
// T x R x S on (u, v, 1). The transform is affine, so transforming a triangle's corners
// transforms every point inside it: the texture mean over the element stays exact.
TextureCoordinates texture_coordinates(const GltfFile& file, const tinygltf::TextureInfo& info,
                                       const std::string& user) {
  TextureCoordinates coordinates;
  coordinates.set = info.texCoord;
  const auto extension = info.extensions.find("KHR_texture_transform");
  if (extension == info.extensions.end() || !extension->second.IsObject()) return coordinates;
  const tinygltf::Value& transform = extension->second;
  const std::string what = user + " KHR_texture_transform";
  const std::vector<double> offset = numbers(file, transform, "offset", {0.0, 0.0}, what);
  const std::vector<double> scale = numbers(file, transform, "scale", {1.0, 1.0}, what);
  double rotation = 0.0;
  if (transform.Has("rotation")) {
    const tinygltf::Value& angle = transform.Get("rotation");
    if (!angle.IsNumber() || !std::isfinite(angle.GetNumberAsDouble())) {
      file.refuse(what + " has a rotation that is not a finite number; re-export the file");
    }
    rotation = angle.GetNumberAsDouble();
  }
  if (transform.Has("texCoord")) {
    const tinygltf::Value& set = transform.Get("texCoord");
    if (!set.IsInt() || set.GetNumberAsInt() < 0) {
      file.refuse(what + " has a texCoord that is not an integer >= 0; re-export the file");
    }
    coordinates.set = set.GetNumberAsInt();
  }
  const double c = std::cos(rotation);
  const double s = std::sin(rotation);
  // Column-major, as glm stores it: columns are the images of u, v and the offset.
  coordinates.transform = glm::dmat3(c * scale[0], -s * scale[0], 0.0,  //
                                     s * scale[1], c * scale[1], 0.0,   //
                                     offset[0], offset[1], 1.0);
  return coordinates;
}

// Channel `channel` of an image as a grey texture of its stored values, without sRGB decoding
// (for data such as alpha or transmission, which glTF stores linearly). The layout has passed
// linear_texels' check.
std::vector<glm::vec3> channel_texels(const DecodedImage& image, std::size_t channel) {
  const std::size_t channels = static_cast<std::size_t>(std::max(image.channels, 0));
  const std::size_t bytes_per_channel = image.bits == 16 ? 2 : 1;
  const std::size_t texel_count = static_cast<std::size_t>(image.width) * image.height;
  std::vector<glm::vec3> texels(texel_count);
  for (std::size_t t = 0; t < texel_count; ++t) {
    const unsigned char* at = image.pixels.get() + (t * channels + channel) * bytes_per_channel;
    float value = *at / 255.0f;
    if (bytes_per_channel == 2) {
      std::uint16_t word;
      std::memcpy(&word, at, sizeof word);
      value = word / 65535.0f;
    }
    texels[t] = glm::vec3(value);
  }
  return texels;
}

// The alpha channel of an image as a grey texture, or an empty one when the image has no alpha.
std::vector<glm::vec3> alpha_texels(const DecodedImage& image) {
  const int channels = image.channels;
  if (channels != 2 && channels != 4) return {};
  return channel_texels(image, static_cast<std::size_t>(channels - 1));
}

// The names of the extensions texture `texture` carries, for messages ("MSFT_texture_dds").
std::string extension_names(const tinygltf::Texture& texture) {
  std::string names;
  for (const auto& [name, value] : texture.extensions) names += (names.empty() ? "" : ", ") + name;
  return names;
}

}  // namespace

// Converts each glTF texture on first use; textures with the same image and wrap modes (glTF
// textures differing only in filtering, or listed twice) share one entry in Scene::textures.
// Each image is decoded once: its pixels become linear texels (and, where a MASK or BLEND
// material needs them, alpha texels, and where a transmissionTexture reads it, red texels) at
// once, and the decoded pixels are let go before the next image.
class TextureTable {
 public:
  TextureTable(GltfFile& file, Scene& scene)
      : file_(file), scene_(scene), images_(file.model.images.size()) {
    // Which images a MASK or BLEND material reads alpha from, and which a transmissionTexture
    // reads red from, known before any is decoded.
    const auto& materials = file_.model.materials;
    for (std::size_t m = 0; m < materials.size(); ++m) {
      const tinygltf::Material& material = materials[m];
      if (material.alphaMode == "MASK" || material.alphaMode == "BLEND") {
        if (Image* image = image_of_texture(material.pbrMetallicRoughness.baseColorTexture.index)) {
          image->needs_alpha = true;
        }
      }
      const tinygltf::TextureInfo transmission =
          transmission_texture_info(file_, material, describe_material(material, m));
      if (Image* image = image_of_texture(transmission.index)) image->needs_red = true;
    }
  }

  // The scene texture `info` refers to, or -1 where its texture has no image this loader reads
  // (warned about once per texture).
  int scene_texture(const tinygltf::TextureInfo& info, const std::string& user) {
    const auto& textures = file_.model.textures;
    if (info.index < 0 || static_cast<std::size_t>(info.index) >= textures.size()) {
      file_.refuse(user + " refers to texture " + std::to_string(info.index) +
                   ", which does not exist; re-export the file");
    }
    if (info.texCoord < 0) {
      file_.refuse(user + " has texCoord " + std::to_string(info.texCoord) +
                   "; re-export the file");
    }
    const tinygltf::Texture& texture = textures[static_cast<std::size_t>(info.index)];
    const std::string what = "texture " + std::to_string(info.index) + " (used by " + user + ")";
    if (texture.source >= 0 &&
        static_cast<std::size_t>(texture.source) >= file_.model.images.size()) {
      file_.refuse(what + " refers to image " + std::to_string(texture.source) +
                   ", which does not exist; re-export the file");
    }
    if (texture.source < 0) {
      // Only an extension's image (DDS, WebP, Basis Universal), which glTF lets a loader
      // without the extension go without: the factor stands alone, as a loader must do.
      if (unreadable_.insert(info.index).second) {
        const std::string extensions = extension_names(texture);
        scene_.warnings.push_back(
            what + " has no PNG or JPEG image (no `source`" +
            (extensions.empty() ? ""
                                : "; only " + extensions + ", which this loader does not read") +
            "); the material's factor is used alone");
      }
      return -1;
    }
    tinygltf::Sampler sampler;
    if (texture.sampler >= 0) {
      if (static_cast<std::size_t>(texture.sampler) >= file_.model.samplers.size()) {
        file_.refuse(what + " refers to sampler " + std::to_string(texture.sampler) +
                     ", which does not exist; re-export the file");
      }
      sampler = file_.model.samplers[static_cast<std::size_t>(texture.sampler)];
    }
    const Key key{texture.source, wrap_mode(sampler.wrapS), wrap_mode(sampler.wrapT)};
    if (const auto known = known_.find(key); known != known_.end()) return known->second;

    const tinygltf::Image& image = file_.model.images[static_cast<std::size_t>(texture.source)];
    Image& cached = images_[static_cast<std::size_t>(texture.source)];
    Texture converted;
    converted.name = !image.name.empty()  ? image.name
                     : !image.uri.empty() ? image.uri.substr(0, 100)
                                          : "image " + std::to_string(texture.source);
    if (cached.first_texture >= 0) {
      // The same image under other wrap modes: its texels are already converted.
      const Texture& first = scene_.textures[static_cast<std::size_t>(cached.first_texture)];
      converted.width = first.width;
      converted.height = first.height;
      converted.texels = first.texels;
    } else {
      const DecodedImage decoded = decode_image(file_, texture.source);
      converted.width = decoded.width;
      converted.height = decoded.height;
      converted.texels = linear_texels(file_, decoded, what);
      if (cached.needs_alpha) cached.alpha = alpha_texels(decoded);
      if (cached.needs_red) cached.red = channel_texels(decoded, 0);
    }
    converted.wrap_s = key.wrap_s;
    converted.wrap_t = key.wrap_t;
    scene_.textures.push_back(std::move(converted));
    const int index = static_cast<int>(scene_.textures.size() - 1);
    if (cached.first_texture < 0) cached.first_texture = index;
    known_.emplace(key, index);
    image_of_.push_back(texture.source);
    return index;
  }

  // The alpha of scene texture `index` with its wrap modes, or an empty Texture without alpha.
  Texture alpha_of(int index) const {
    const Texture& colour = scene_.textures[static_cast<std::size_t>(index)];
    Texture alpha;
    alpha.name = colour.name + " (alpha)";
    alpha.texels =
        images_[static_cast<std::size_t>(image_of_[static_cast<std::size_t>(index)])].alpha;
    if (alpha.texels.empty()) return alpha;
    alpha.width = colour.width;
    alpha.height = colour.height;
    alpha.wrap_s = colour.wrap_s;
    alpha.wrap_t = colour.wrap_t;
    return alpha;
  }

  // The alpha of scene texture `index` as a scene texture of its own (a BLEND material's
  // coverage), or -1 where its image has no alpha.
  int add_alpha_texture(int index) {
    Texture alpha = alpha_of(index);
    if (alpha.texels.empty()) return -1;
    return add_texture(std::move(alpha), index);
  }

  // The red channel of scene texture `index`, undecoded, as a scene texture of its own with its
  // wrap modes (a transmissionTexture: glTF stores transmission linearly in red), one however
  // many materials read it. For a grey image red is its grey.
  int red_texture(int index) {
    if (const auto known = red_of_.find(index); known != red_of_.end()) return known->second;
    const Texture& colour = scene_.textures[static_cast<std::size_t>(index)];
    Texture red;
    red.name = colour.name + " (red)";
    red.width = colour.width;
    red.height = colour.height;
    red.wrap_s = colour.wrap_s;
    red.wrap_t = colour.wrap_t;
    red.texels = images_[static_cast<std::size_t>(image_of_[static_cast<std::size_t>(index)])].red;
    const int red_index = add_texture(std::move(red), index);
    red_of_.emplace(index, red_index);
    return red_index;
  }

 private:
  struct Key {
    int image;
    WrapMode wrap_s;
    WrapMode wrap_t;
    auto operator<=>(const Key&) const = default;
  };
  // What is kept of a glTF image once decoded.
  struct Image {
    bool needs_alpha = false;
    bool needs_red = false;
    int first_texture = -1;        // the scene texture first converted from it
    std::vector<glm::vec3> alpha;  // its alpha as grey texels, where needs_alpha
    std::vector<glm::vec3> red;    // its undecoded red as grey texels, where needs_red
  };

  // The image glTF texture `texture` shows, or nullptr where the index or its source is out of
  // range (refused with a message when a material uses it).
  Image* image_of_texture(int texture) {
    const auto& textures = file_.model.textures;
    if (texture < 0 || static_cast<std::size_t>(texture) >= textures.size()) return nullptr;
    const int image = textures[static_cast<std::size_t>(texture)].source;
    if (image < 0 || static_cast<std::size_t>(image) >= images_.size()) return nullptr;
    return &images_[static_cast<std::size_t>(image)];
  }

  // Adds a texture made from scene texture `from`'s image.
  int add_texture(Texture texture, int from) {
    scene_.textures.push_back(std::move(texture));
    image_of_.push_back(image_of_[static_cast<std::size_t>(from)]);
    return static_cast<int>(scene_.textures.size() - 1);
  }
  GltfFile& file_;
  Scene& scene_;
  std::vector<Image> images_;  // one per glTF image
  std::map<Key, int> known_;
  std::vector<int> image_of_;  // glTF image per scene texture
  std::set<int> unreadable_;   // glTF textures without an image this loader reads, warned about
  std::map<int, int> red_of_;  // red_texture's per scene texture
};

MaterialTable::MaterialTable(GltfFile& file, Scene& scene)
    : file_(file), scene_(scene), textures_(std::make_unique<TextureTable>(file, scene)) {
  const auto& materials = file.model.materials;
  for (std::size_t m = 0; m < materials.size(); ++m) {
    const tinygltf::Material& source = materials[m];
    const std::string what = describe_material(source, m);
    Material material;
    material.name = source.name.empty() ? "material " + std::to_string(m) : source.name;
    const tinygltf::PbrMetallicRoughness& pbr = source.pbrMetallicRoughness;
    material.base_color =
        unit_factor(file, pbr.baseColorFactor, glm::dvec3(1.0), what + " baseColorFactor");
    material.emission =
        unit_factor(file, source.emissiveFactor, glm::dvec3(0.0), what + " emissiveFactor") *
        emissive_strength(file, source, what);
    material.double_sided = source.doubleSided;
    MaterialReading reading;
    if (pbr.baseColorTexture.index >= 0) {
      reading.base_color =
          texture_coordinates(file, pbr.baseColorTexture, what + " as base colour");
    }
    if (source.emissiveTexture.index >= 0) {
      reading.emissive = texture_coordinates(file, source.emissiveTexture, what + " as emission");
    }
    material.transmission = transmission_factor(file, source, what);
    const tinygltf::TextureInfo transmission = transmission_texture_info(file, source, what);
    // A factor of 0 passes nothing whatever the texture says: its coordinates are not read.
    if (transmission.index >= 0 && material.transmission > 0.0) {
      reading.transmission = texture_coordinates(file, transmission, what + " as transmission");
    }
    // An unlit material shows its base colour as it is; for radiosity it is an ordinary diffuse
    // surface of that colour, which is how this program's own baked output loads back.
    reading.vertex_color_is_reflectance = source.extensions.count("KHR_materials_unlit") == 0;
    if (source.alphaMode == "MASK") {
      reading.mask = true;
      reading.alpha_cutoff = source.alphaCutoff;
      reading.alpha_factor = pbr.baseColorFactor.size() == 4 ? pbr.baseColorFactor[3] : 1.0;
      if (!std::isfinite(reading.alpha_cutoff) || reading.alpha_cutoff < 0.0) {
        file.refuse(what + " has alphaCutoff " + std::to_string(reading.alpha_cutoff) +
                    ", which must be a number >= 0; fix the material and re-export");
      }
    } else if (source.alphaMode == "BLEND") {
      // Alpha is coverage: the light passes the part of the surface that is not there.
      const double alpha = pbr.baseColorFactor.size() == 4 ? pbr.baseColorFactor[3] : 1.0;
      if (!std::isfinite(alpha) || alpha < 0.0 || alpha > 1.0 + 1e-6) {
        file.refuse(what + " has a baseColorFactor alpha of " + std::to_string(alpha) +
                    " outside [0, 1]; fix the material and re-export");
      }
      material.coverage = std::min(alpha, 1.0);
      reading.blend = true;
    }
    scene.materials.push_back(std::move(material));
    readings_.push_back(reading);
  }
  used_.assign(readings_.size(), false);
}

MaterialTable::~MaterialTable() = default;

const MaterialReading& MaterialTable::use(std::size_t index) {
  MaterialReading& reading = readings_[index];
  if (used_[index]) return reading;
  used_[index] = true;
  const tinygltf::Material& source = file_.model.materials[index];
  const std::string what = describe_material(source, index);
  Material& material = scene_.materials[index];
  if (source.pbrMetallicRoughness.baseColorTexture.index >= 0) {
    material.base_color_texture = textures_->scene_texture(
        source.pbrMetallicRoughness.baseColorTexture, what + " as base colour");
    if (material.base_color_texture < 0) reading.base_color = {};
  }
  if (source.emissiveTexture.index >= 0) {
    material.emissive_texture =
        textures_->scene_texture(source.emissiveTexture, what + " as emission");
    if (material.emissive_texture < 0) reading.emissive = {};
  }
  if (reading.transmission.set >= 0) {
    // The texture is looked up as a colour texture (which checks it and converts the image once,
    // for every use), then its red is taken undecoded.
    const int colour = textures_->scene_texture(transmission_texture_info(file_, source, what),
                                                what + " as transmission");
    if (colour >= 0) {
      material.transmission_texture = textures_->red_texture(colour);
    } else {
      reading.transmission = {};
    }
  }
  if (reading.blend && material.base_color_texture >= 0) {
    material.coverage_texture = textures_->add_alpha_texture(material.base_color_texture);
  }
  if (reading.mask && material.base_color_texture >= 0) {
    Texture alpha = textures_->alpha_of(material.base_color_texture);
    if (!alpha.texels.empty()) {
      alpha_textures_.push_back(std::move(alpha));
      reading.alpha_texture = static_cast<int>(alpha_textures_.size() - 1);
    }
  }
  return reading;
}

}  // namespace rad::gltf
